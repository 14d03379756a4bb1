"""Robot description files (TOML) and the built-in robots shipped as such files.

The schema is documented in ``docs/robot-files.md``. Angles are in degrees (the key says ``_deg``), lengths in the
file's ``length_unit``. Every problem raises :class:`RobotFileError` with a one-line message naming the file (or
``origin``), the line when the text is known, and the key (links counted from 1, as in study files). Magnitudes are
bounded as in study files: lengths by :data:`MAX_LENGTH`, fixed angles by :data:`MAX_FIXED_ANGLE_DEG`, joint
limits by :data:`MAX_JOINT_LIMIT_DEG`. A UTF-8 byte-order mark is ignored.
"""

from __future__ import annotations

import math
import tomllib
from collections.abc import Mapping
from importlib import resources
from pathlib import Path
from typing import Any, Literal, TypeVar

import numpy as np

from robotol.errors import KinematicsError, RobotFileError, UnknownNameError
from robotol.files import decode_text, read_bounded
from robotol.kinematics.metrics import rotation_from_rpy
from robotol.kinematics.robot import JOINT_TYPES, Robot
from robotol.kinematics.urdf import load_urdf
from robotol.locate import KeyPath, format_key_path, line_of
from robotol.options import LENGTH_UNITS as LENGTH_UNITS
from robotol.toml_text import parse_toml

TOP_LEVEL_KEYS = ("name", "description", "source", "convention", "length_unit", "base", "tool", "links")
LINK_KEYS = ("joint", "theta_offset_deg", "d", "a", "alpha_deg", "limits_deg", "limits")
TRANSFORM_KEYS = ("xyz", "rpy_deg")
DH_CONVENTIONS: tuple[Literal["standard", "modified"], ...] = ("standard", "modified")
"""Conventions of a robot TOML file (a URDF robot comes from a URDF file)."""
DEFAULT_REVOLUTE_LIMITS_DEG = (-180.0, 180.0)
MAX_ROBOT_FILE_BYTES = 16 * 2**20
"""Largest robot file read, bytes (a robot of a thousand links takes about 100 kB)."""


def _robots_directory():
    # A data directory (no __init__.py) inside the package, shipped by the package-data glob.
    return resources.files("robotol.kinematics").joinpath("robots")


MAX_LENGTH = 1e100
"""Largest magnitude of a length (``d``, ``a``, prismatic limits, base/tool ``xyz``), in the file's length unit:
beyond it positions and their squares overflow (the bound of study files)."""
MAX_FIXED_ANGLE_DEG = 360.0
"""Largest magnitude of a fixed angle (``theta_offset_deg``, ``alpha_deg``, ``rpy_deg``): a full turn."""
MAX_JOINT_LIMIT_DEG = 3600.0
"""Largest magnitude of a revolute joint limit (``limits_deg``): ten turns, for multi-turn joints."""


class _Problem(Exception):  # noqa: N818 (internal signal, converted to RobotFileError by robot_from_mapping)
    def __init__(self, path: KeyPath, message: str) -> None:
        super().__init__(message)
        self.path = path
        self.message = message


def _check_keys(path: KeyPath, table: Mapping[str, Any], allowed: tuple[str, ...]) -> None:
    for key in table:
        if key not in allowed:
            raise _Problem((*path, key), f"unknown key; valid keys are {', '.join(allowed)}")


def _string(path: KeyPath, value: Any, *, required: bool = True) -> str:
    if value is None:
        if required:
            raise _Problem(path, "is required")
        return ""
    if not isinstance(value, str):
        raise _Problem(path, f"expected a string, got {value!r}")
    return value


_WHAT = {MAX_LENGTH: "a robot length", MAX_FIXED_ANGLE_DEG: "a fixed angle", MAX_JOINT_LIMIT_DEG: "a joint limit"}


def _number(path: KeyPath, value: Any, bound: float, unit: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise _Problem(path, f"expected a number, got {value!r}")
    try:
        number = float(value)
    except OverflowError:
        # TOML integers have no size limit in tomllib; one beyond float range is not a usable length or angle.
        raise _Problem(path, f"expected a finite number, got an integer of {len(str(abs(value)))} digits") from None
    if not math.isfinite(number):
        raise _Problem(path, f"expected a finite number, got {value!r}")
    if abs(number) > bound:
        raise _Problem(path, f"got {number:g}; {_WHAT[bound]} is at most {bound:g} in magnitude ({unit})")
    return number


def _numbers(path: KeyPath, value: Any, count: int, bound: float, unit: str) -> list[float]:
    if not isinstance(value, list) or len(value) != count:
        raise _Problem(path, f"expected a list of {count} numbers, got {value!r}")
    return [_number((*path, index), item, bound, unit) for index, item in enumerate(value)]


_Choice = TypeVar("_Choice", bound=str)


def _choice(path: KeyPath, value: Any, choices: tuple[_Choice, ...]) -> _Choice:
    if value not in choices:
        raise _Problem(path, f"{value!r} is not one of {', '.join(choices)}")
    return value


def _transform(path: KeyPath, value: Any, unit: str) -> np.ndarray:
    if value is None:
        return np.eye(4)
    if not isinstance(value, Mapping):
        raise _Problem(path, f"expected a table with keys {', '.join(TRANSFORM_KEYS)}, got {value!r}")
    _check_keys(path, value, TRANSFORM_KEYS)
    xyz = _numbers((*path, "xyz"), value.get("xyz", [0.0, 0.0, 0.0]), 3, MAX_LENGTH, unit)
    rpy = _numbers((*path, "rpy_deg"), value.get("rpy_deg", [0.0, 0.0, 0.0]), 3, MAX_FIXED_ANGLE_DEG, "deg")
    transform = np.eye(4)
    transform[:3, :3] = rotation_from_rpy(*np.radians(rpy))
    transform[:3, 3] = xyz
    return transform


def _link(index: int, table: Any, unit: str) -> tuple[str, list[float], list[float]]:
    where: KeyPath = ("links", index)
    if not isinstance(table, Mapping):
        raise _Problem(where, f"expected a table, got {table!r}")
    _check_keys(where, table, LINK_KEYS)
    joint = _choice((*where, "joint"), table.get("joint"), JOINT_TYPES)
    for key in ("d", "a", "alpha_deg"):
        if key not in table:
            raise _Problem((*where, key), "is required")
    offset = _number((*where, "theta_offset_deg"), table.get("theta_offset_deg", 0.0), MAX_FIXED_ANGLE_DEG, "deg")
    d = _number((*where, "d"), table["d"], MAX_LENGTH, unit)
    a = _number((*where, "a"), table["a"], MAX_LENGTH, unit)
    alpha = math.radians(_number((*where, "alpha_deg"), table["alpha_deg"], MAX_FIXED_ANGLE_DEG, "deg"))
    if joint == "revolute":
        if "limits" in table:
            raise _Problem((*where, "limits"), "a revolute joint takes limits_deg (degrees)")
        limit_key = "limits_deg"
        raw_limits = _numbers(
            (*where, "limits_deg"),
            table.get("limits_deg", list(DEFAULT_REVOLUTE_LIMITS_DEG)),
            2,
            MAX_JOINT_LIMIT_DEG,
            "deg",
        )
        limits = [math.radians(value) for value in raw_limits]
    else:
        if "limits_deg" in table:
            raise _Problem((*where, "limits_deg"), "a prismatic joint takes limits (length unit)")
        if "limits" not in table:
            raise _Problem((*where, "limits"), "is required for a prismatic joint (length unit)")
        limit_key = "limits"
        raw_limits = _numbers((*where, "limits"), table["limits"], 2, MAX_LENGTH, unit)
        limits = raw_limits
    if raw_limits[0] > raw_limits[1]:
        raise _Problem((*where, limit_key), f"lower limit {raw_limits[0]} exceeds upper limit {raw_limits[1]}")
    return joint, [math.radians(offset), d, a, alpha], limits


def robot_from_mapping(mapping: Mapping[str, Any], *, origin: str, text: str | None = None) -> Robot:
    """Build a :class:`Robot` from a parsed robot table (a TOML file's content or an inline table).

    Parameters
    ----------
    mapping : Mapping
        The table, in the schema of ``docs/robot-files.md``.
    origin : str
        Where the table came from (a file path, or ``"study.toml: robot"``); every error message starts with it.
    text : str, optional
        The TOML text of ``mapping``: messages then give the line, as ``origin:line: links[2].a: ...``.

    Raises
    ------
    RobotFileError
        With ``key_path`` (the offending key, 0-based indices) and ``reason`` (the message after the key) when the
        problem is at a key.
    """
    try:
        return _robot(mapping, origin)
    except _Problem as problem:
        line = line_of(text, problem.path) if text is not None else None
        where = f"{origin}:{line}" if line is not None else origin
        error = RobotFileError(f"{where}: {format_key_path(problem.path)}: {problem.message}")
        # For a caller that locates the table inside a larger file (a study's robot.inline).
        error.key_path = problem.path
        error.reason = problem.message
        raise error from None


def _robot(mapping: Mapping[str, Any], origin: str) -> Robot:
    if not isinstance(mapping, Mapping):
        raise RobotFileError(f"{origin}: expected a table, got {type(mapping).__name__}")
    _check_keys((), mapping, TOP_LEVEL_KEYS)
    name = _string(("name",), mapping.get("name"))
    if not name.strip():
        raise _Problem(("name",), "must not be empty")
    convention = _choice(("convention",), mapping.get("convention"), DH_CONVENTIONS)
    length_unit = _choice(("length_unit",), mapping.get("length_unit"), LENGTH_UNITS)
    links = mapping.get("links")
    if not isinstance(links, list) or not links:
        raise _Problem(("links",), "expected a non-empty array of tables ([[links]])")
    parsed = [_link(index, table, length_unit) for index, table in enumerate(links)]
    base = _transform(("base",), mapping.get("base"), length_unit)
    tool = _transform(("tool",), mapping.get("tool"), length_unit)
    source = _string(("source",), mapping.get("source"), required=False)
    description = _string(("description",), mapping.get("description"), required=False)
    try:
        return Robot(
            name=name,
            convention=convention,
            joint_types=tuple(joint for joint, _, _ in parsed),
            dh=np.array([row for _, row, _ in parsed]),
            joint_limits=np.array([limits for _, _, limits in parsed]),
            base=base,
            tool=tool,
            length_unit=length_unit,
            source=source,
            description=description,
        )
    except KinematicsError as error:
        raise RobotFileError(f"{origin}: {error}") from error


def builtin_robot_names() -> tuple[str, ...]:
    """Names of the robots shipped with robotol, sorted."""
    directory = _robots_directory()
    return tuple(sorted(entry.name[: -len(".toml")] for entry in directory.iterdir() if entry.name.endswith(".toml")))


def _parse_toml(text: str, origin: str) -> dict[str, Any]:
    try:
        return parse_toml(text)
    except tomllib.TOMLDecodeError as error:
        raise RobotFileError(f"{origin}: invalid TOML: {error}") from error


def is_urdf_path(name_or_path: str | Path) -> bool:
    """True for a path ending in ``.urdf`` or ``.xacro`` (read by :func:`robotol.kinematics.urdf.load_urdf`)."""
    return str(name_or_path).lower().endswith((".urdf", ".xacro"))


def load_robot(name_or_path: str | Path, *, base_link: str | None = None, tip_link: str | None = None) -> Robot:
    """Load a built-in robot by name, a robot TOML file, or a URDF file (``.urdf``) by path.

    A string is taken as a path when it ends in ``.toml`` or ``.urdf`` or contains a path separator; otherwise it
    must be one of :func:`builtin_robot_names` (else :class:`UnknownNameError` listing them). ``base_link`` and
    ``tip_link`` choose a URDF file's chain (see :func:`robotol.kinematics.urdf.robot_from_urdf`).
    """
    if is_urdf_path(name_or_path):
        return load_urdf(name_or_path, base_link=base_link, tip_link=tip_link)
    if base_link is not None or tip_link is not None:
        raise RobotFileError(f"{name_or_path}: base_link and tip_link apply to URDF files only")
    text_form = str(name_or_path)
    is_path = isinstance(name_or_path, Path) or text_form.endswith(".toml") or "/" in text_form or "\\" in text_form
    if not is_path:
        names = builtin_robot_names()
        if text_form not in names:
            raise UnknownNameError(
                f"unknown robot {text_form!r}; built-in robots are {', '.join(names)} (or give a path to a .toml file)"
            )
        entry = _robots_directory().joinpath(f"{text_form}.toml")
        origin = f"built-in robot {text_form}"
        text = entry.read_text(encoding="utf-8")
        return robot_from_mapping(_parse_toml(text, origin), origin=origin, text=text)
    path = Path(name_or_path)
    shown = str(path) if str(path).isprintable() else repr(str(path))
    try:
        content = read_bounded(path, MAX_ROBOT_FILE_BYTES)
    except (OSError, ValueError) as error:
        # ValueError: a path with an embedded NUL character (from a study file's string).
        reason = error.strerror if isinstance(error, OSError) and error.strerror else str(error)
        raise RobotFileError(f"{shown}: cannot read robot file: {reason}") from error
    if content is None:
        raise RobotFileError(
            f"{shown}: cannot read robot file: larger than {MAX_ROBOT_FILE_BYTES // 2**20} MiB, not a robot description"
        )
    try:
        text = decode_text(content, "a TOML robot file")
    except ValueError as error:
        raise RobotFileError(f"{shown}: cannot read robot file: {error}") from None
    return robot_from_mapping(_parse_toml(text, str(path)), origin=str(path), text=text)
