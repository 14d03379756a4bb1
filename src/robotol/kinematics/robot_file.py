"""Robot description files (TOML) and the built-in robots shipped as such files.

The schema is documented in ``docs/robot-files.md``. Angles are in degrees (the key says ``_deg``), lengths in the
file's ``length_unit``. Every problem raises :class:`RobotFileError` with a one-line message naming the file (or
``origin``) and the key.
"""

from __future__ import annotations

import math
import tomllib
from collections.abc import Mapping
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from robotol.errors import KinematicsError, RobotFileError, UnknownNameError
from robotol.files import read_bounded
from robotol.kinematics.metrics import rotation_from_rpy
from robotol.kinematics.robot import JOINT_TYPES, Robot
from robotol.kinematics.urdf import load_urdf

LENGTH_UNITS = ("m", "cm", "mm", "in", "ft")
TOP_LEVEL_KEYS = ("name", "description", "source", "convention", "length_unit", "base", "tool", "links")
LINK_KEYS = ("joint", "theta_offset_deg", "d", "a", "alpha_deg", "limits_deg", "limits")
TRANSFORM_KEYS = ("xyz", "rpy_deg")
DH_CONVENTIONS = ("standard", "modified")
"""Conventions of a robot TOML file (a URDF robot comes from a URDF file)."""
DEFAULT_REVOLUTE_LIMITS_DEG = (-180.0, 180.0)
MAX_ROBOT_FILE_BYTES = 16 * 2**20
"""Largest robot file read, bytes (a robot of a thousand links takes about 100 kB)."""


def _robots_directory():
    # A data directory (no __init__.py) inside the package, shipped by the package-data glob.
    return resources.files("robotol.kinematics").joinpath("robots")


def _fail(origin: str, key: str, message: str) -> RobotFileError:
    return RobotFileError(f"{origin}: {key}: {message}")


def _check_keys(origin: str, where: str, table: Mapping[str, Any], allowed: tuple[str, ...]) -> None:
    for key in table:
        if key not in allowed:
            label = f"{where}.{key}" if where else key
            raise _fail(origin, label, f"unknown key; valid keys are {', '.join(allowed)}")


def _string(origin: str, key: str, value: Any, *, required: bool = True) -> str:
    if value is None:
        if required:
            raise _fail(origin, key, "is required")
        return ""
    if not isinstance(value, str):
        raise _fail(origin, key, f"expected a string, got {value!r}")
    return value


def _number(origin: str, key: str, value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise _fail(origin, key, f"expected a number, got {value!r}")
    try:
        number = float(value)
    except OverflowError:
        # TOML integers have no size limit in tomllib; one beyond float range is not a usable length or angle.
        raise _fail(origin, key, f"expected a finite number, got an integer of {len(str(abs(value)))} digits") from None
    if not math.isfinite(number):
        raise _fail(origin, key, f"expected a finite number, got {value!r}")
    return number


def _numbers(origin: str, key: str, value: Any, count: int) -> list[float]:
    if not isinstance(value, list) or len(value) != count:
        raise _fail(origin, key, f"expected a list of {count} numbers, got {value!r}")
    return [_number(origin, f"{key}[{index}]", item) for index, item in enumerate(value)]


def _choice(origin: str, key: str, value: Any, choices: tuple[str, ...]) -> str:
    if value not in choices:
        raise _fail(origin, key, f"{value!r} is not one of {', '.join(choices)}")
    return value


def _transform(origin: str, key: str, value: Any) -> np.ndarray:
    if value is None:
        return np.eye(4)
    if not isinstance(value, Mapping):
        raise _fail(origin, key, f"expected a table with keys {', '.join(TRANSFORM_KEYS)}, got {value!r}")
    _check_keys(origin, key, value, TRANSFORM_KEYS)
    xyz = _numbers(origin, f"{key}.xyz", value.get("xyz", [0.0, 0.0, 0.0]), 3)
    rpy = _numbers(origin, f"{key}.rpy_deg", value.get("rpy_deg", [0.0, 0.0, 0.0]), 3)
    transform = np.eye(4)
    transform[:3, :3] = rotation_from_rpy(*np.radians(rpy))
    transform[:3, 3] = xyz
    return transform


def _link(origin: str, index: int, table: Any) -> tuple[str, list[float], list[float]]:
    where = f"links[{index}]"
    if not isinstance(table, Mapping):
        raise _fail(origin, where, f"expected a table, got {table!r}")
    _check_keys(origin, where, table, LINK_KEYS)
    joint = _choice(origin, f"{where}.joint", table.get("joint"), JOINT_TYPES)
    for key in ("d", "a", "alpha_deg"):
        if key not in table:
            raise _fail(origin, f"{where}.{key}", "is required")
    theta = math.radians(_number(origin, f"{where}.theta_offset_deg", table.get("theta_offset_deg", 0.0)))
    d = _number(origin, f"{where}.d", table["d"])
    a = _number(origin, f"{where}.a", table["a"])
    alpha = math.radians(_number(origin, f"{where}.alpha_deg", table["alpha_deg"]))
    if joint == "revolute":
        if "limits" in table:
            raise _fail(origin, f"{where}.limits", "a revolute joint takes limits_deg (degrees)")
        limit_key = "limits_deg"
        raw_limits = _numbers(
            origin, f"{where}.limits_deg", table.get("limits_deg", list(DEFAULT_REVOLUTE_LIMITS_DEG)), 2
        )
        limits = [math.radians(value) for value in raw_limits]
    else:
        if "limits_deg" in table:
            raise _fail(origin, f"{where}.limits_deg", "a prismatic joint takes limits (length unit)")
        if "limits" not in table:
            raise _fail(origin, f"{where}.limits", "is required for a prismatic joint (length unit)")
        limit_key = "limits"
        raw_limits = _numbers(origin, f"{where}.limits", table["limits"], 2)
        limits = raw_limits
    if raw_limits[0] > raw_limits[1]:
        raise _fail(origin, f"{where}.{limit_key}", f"lower limit {raw_limits[0]} exceeds upper limit {raw_limits[1]}")
    return joint, [theta, d, a, alpha], limits


def robot_from_mapping(mapping: Mapping[str, Any], *, origin: str) -> Robot:
    """Build a :class:`Robot` from a parsed robot table (a TOML file's content or an inline table).

    Parameters
    ----------
    mapping : Mapping
        The table, in the schema of ``docs/robot-files.md``.
    origin : str
        Where the table came from (a file path, or ``"study.toml: robot"``); every error message starts with it.
    """
    if not isinstance(mapping, Mapping):
        raise RobotFileError(f"{origin}: expected a table, got {type(mapping).__name__}")
    _check_keys(origin, "", mapping, TOP_LEVEL_KEYS)
    name = _string(origin, "name", mapping.get("name"))
    if not name.strip():
        raise _fail(origin, "name", "must not be empty")
    convention = _choice(origin, "convention", mapping.get("convention"), DH_CONVENTIONS)
    length_unit = _choice(origin, "length_unit", mapping.get("length_unit"), LENGTH_UNITS)
    links = mapping.get("links")
    if not isinstance(links, list) or not links:
        raise _fail(origin, "links", "expected a non-empty array of tables ([[links]])")
    parsed = [_link(origin, index, table) for index, table in enumerate(links)]
    try:
        return Robot(
            name=name,
            convention=convention,
            joint_types=tuple(joint for joint, _, _ in parsed),
            dh=np.array([row for _, row, _ in parsed]),
            joint_limits=np.array([limits for _, _, limits in parsed]),
            base=_transform(origin, "base", mapping.get("base")),
            tool=_transform(origin, "tool", mapping.get("tool")),
            length_unit=length_unit,
            source=_string(origin, "source", mapping.get("source"), required=False),
            description=_string(origin, "description", mapping.get("description"), required=False),
        )
    except KinematicsError as error:
        raise RobotFileError(f"{origin}: {error}") from error


def builtin_robot_names() -> tuple[str, ...]:
    """Names of the robots shipped with robotol, sorted."""
    directory = _robots_directory()
    return tuple(sorted(entry.name[: -len(".toml")] for entry in directory.iterdir() if entry.name.endswith(".toml")))


def _parse_toml(text: str, origin: str) -> dict[str, Any]:
    try:
        return tomllib.loads(text)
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
        return robot_from_mapping(_parse_toml(entry.read_text(encoding="utf-8"), origin), origin=origin)
    path = Path(name_or_path)
    try:
        content = read_bounded(path, MAX_ROBOT_FILE_BYTES)
        if content is None:
            raise ValueError(f"larger than {MAX_ROBOT_FILE_BYTES // 2**20} MiB, not a robot description")
        text = content.decode("utf-8")
    except (OSError, ValueError) as error:
        # ValueError: UnicodeDecodeError, or a path with an embedded NUL character (from a study file's string).
        reason = error.strerror if isinstance(error, OSError) and error.strerror else str(error)
        shown = str(path) if str(path).isprintable() else repr(str(path))
        raise RobotFileError(f"{shown}: cannot read robot file: {reason}") from error
    return robot_from_mapping(_parse_toml(text, str(path)), origin=str(path))
