"""Reading a study file: bytes -> text -> TOML -> validated :class:`StudyConfig`, every failure one line.

Public names: ``StudyFile`` (frozen: ``origin``, ``path``, ``base_directory``, ``text``, ``sha256``, ``config``),
``read_study(path) -> StudyFile``, ``study_from_config(config, *, base_directory=None) -> StudyFile``,
``study_from_text(text, *, origin, base_directory) -> StudyFile``, ``validation_message(error, mapping)``.
"""

from __future__ import annotations

import dataclasses
import hashlib
import os
import re
import tomllib
import types
import typing
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ValidationError
from pydantic_core import ErrorDetails

from robotol.errors import StudyFileError
from robotol.locate import line_of
from robotol.study.config.checks import check_config
from robotol.study.config.problems import StudyProblem, format_value, located_error
from robotol.study.config.reading import read_study_bytes
from robotol.study.config.schema import StudyConfig
from robotol.toml_text import parse_toml

_TOML_LINE = re.compile(r"\(at line (\d+), column (\d+)\)")
_TOML_TYPE_NAMES = {
    bool: "a boolean",
    int: "an integer",
    float: "a float",
    str: "a string",
    tuple: "an array",
    list: "an array",
    dict: "a table",
}
_EXPECTED = {
    "float_type": "a number",
    "int_type": "an integer",
    "int_from_float": "an integer",
    "string_type": "a string",
    "bool_type": "true or false",
    "tuple_type": "an array",
    "list_type": "an array",
    "dict_type": "a table",
    "model_type": "a table",
    "model_attributes_type": "a table",
}


@dataclasses.dataclass(frozen=True)
class StudyFile:
    """A validated study and where it came from.

    Attributes
    ----------
    origin : str
        How error messages name it (the path as given, or ``"<config>"``).
    path : Path or None
        The file, if the study came from one.
    base_directory : Path
        Relative paths in the study (``robot.file``) are relative to this directory.
    text : str or None
        The file's text (for locating keys in error messages).
    sha256 : str or None
        SHA-256 of the file's bytes, hex.
    config : StudyConfig
    """

    origin: str
    path: Path | None
    base_directory: Path
    text: str | None
    sha256: str | None
    config: StudyConfig

    def with_montecarlo_seed(self, seed: int) -> StudyFile:
        """This study with ``[estimators.montecarlo] seed`` replaced (``robotol run --seed``); the results record it.

        Raises :class:`StudyFileError` when the study runs no Monte Carlo estimator or the seed is out of range.
        """
        montecarlo = self.config.estimators.montecarlo
        if montecarlo is None:
            raise StudyFileError(
                f"{self.origin}: a Monte Carlo seed ({seed}) is given, but the study runs no Monte Carlo estimator"
            )
        if isinstance(seed, bool) or not isinstance(seed, int) or not 0 <= seed < 2**63:
            raise StudyFileError(f"{self.origin}: Monte Carlo seed {seed!r}: expected a whole number in 0 .. 2**63 - 1")
        replaced = montecarlo.model_copy(update={"seed": seed})
        estimators = self.config.estimators.model_copy(update={"montecarlo": replaced})
        return dataclasses.replace(self, config=self.config.model_copy(update={"estimators": estimators}))

    def error(self, path: typing.Sequence[str | int], message: str) -> StudyFileError:
        """A located one-line error about the key at ``path``."""
        return located_error(self.origin, self.text, path, message)


def read_study(path: str | os.PathLike[str]) -> StudyFile:
    """Read and validate a study file.

    Raises
    ------
    StudyFileError
        Missing or unreadable file, not UTF-8 text, empty, malformed TOML, or any schema violation; the one-line
        message names the file, the line and key where known, the bad value and what is allowed.
    """
    file = Path(path)
    origin = str(path)
    data, text = read_study_bytes(file)
    study = study_from_text(text, origin=origin, base_directory=file.resolve().parent)
    return StudyFile(
        origin=origin,
        path=file,
        base_directory=study.base_directory,
        text=text,
        sha256=hashlib.sha256(data).hexdigest(),
        config=study.config,
    )


def study_from_text(text: str, *, origin: str, base_directory: str | os.PathLike[str]) -> StudyFile:
    """Parse and validate study-file text (see :func:`read_study`)."""
    if not text.strip() or all(line.strip().startswith("#") or not line.strip() for line in text.splitlines()):
        raise StudyFileError(
            f"{origin}: is empty; a study needs schema_version, [study], [robot], [[poses]] and [[factors]] "
            "(robotol init --out study.toml writes a starter file)"
        )
    if text.startswith("\ufeff"):
        text = text[1:]
    try:
        mapping = parse_toml(text)
    except tomllib.TOMLDecodeError as error:
        message = str(error)
        match = _TOML_LINE.search(message)
        reason = _TOML_LINE.sub("", message).strip().rstrip(".")
        if match:
            raise StudyFileError(
                f"{origin}:{match.group(1)}: malformed TOML: {reason} (column {match.group(2)})"
            ) from None
        raise StudyFileError(f"{origin}: malformed TOML: {reason}") from None
    config = _validate(mapping, origin=origin, text=text)
    encoded = text.encode("utf-8")
    return StudyFile(
        origin=origin,
        path=None,
        base_directory=Path(base_directory),
        text=text,
        sha256=hashlib.sha256(encoded).hexdigest(),
        config=config,
    )


def study_from_config(
    config: StudyConfig, *, base_directory: str | os.PathLike[str] | None = None, origin: str = "<config>"
) -> StudyFile:
    """Wrap a :class:`StudyConfig` built in Python (relative robot files resolve against ``base_directory``,
    default the working directory); runs the same cross-field checks as a file."""
    if not isinstance(config, StudyConfig):
        raise StudyFileError(f"{origin}: expected a StudyConfig or a path, got {type(config).__name__}")
    try:
        check_config(config)
    except StudyProblem as problem:
        raise located_error(origin, None, problem.path, problem.message) from None
    return StudyFile(
        origin=origin,
        path=None,
        base_directory=Path(base_directory) if base_directory is not None else Path.cwd(),
        text=None,
        sha256=None,
        config=config,
    )


def _validate(mapping: dict[str, Any], *, origin: str, text: str | None) -> StudyConfig:
    try:
        config = StudyConfig.from_mapping(mapping)
    except ValidationError as error:
        path, message = validation_message(error, mapping, text=text)
        raise located_error(origin, text, path, message) from None
    try:
        check_config(config)
    except StudyProblem as problem:
        raise located_error(origin, text, problem.path, problem.message) from None
    return config


def validation_message(
    error: ValidationError, mapping: dict[str, Any], *, text: str | None = None
) -> tuple[tuple[str | int, ...], str]:
    """The key path and one-line message of the first problem (in file order) of a pydantic error.

    The message says what is wrong with the value and what is allowed; when there are several problems it
    says how many more there are. A wrong ``schema_version`` comes first: the rest may be another version's.
    """
    problems = error.errors(include_url=False)
    # pydantic also reports a container as too short when one of its items failed: drop that echo.
    locations = [tuple(problem["loc"]) for problem in problems]
    problems = [
        problem
        for problem in problems
        if not (
            problem["type"] in ("too_short", "too_long")
            and any(
                len(other) > len(problem["loc"]) and other[: len(problem["loc"])] == tuple(problem["loc"])
                for other in locations
            )
        )
    ]
    described = []
    for problem in problems:
        path = _clean_path(problem["loc"], mapping)
        described.append((path, _describe(problem, path)))

    # Report the problem that comes first in the file, so fixing errors top to bottom works.
    def order(item: tuple[tuple[str | int, ...], str]) -> tuple[int, int]:
        path = item[0]
        if path[:1] == ("schema_version",):
            return (0, 0)
        line = line_of(text, path) if text is not None else None
        return (1, line if line is not None else 10**9)

    described.sort(key=order)
    first_path, first_message = described[0]
    others = len(described) - 1
    if others > 0:
        first_message += f" (and {others} more problem{'s' if others > 1 else ''})"
    return first_path, first_message


def _clean_path(location: tuple[Any, ...], mapping: Any) -> tuple[str | int, ...]:
    """Drop the union tags pydantic inserts into locations (they are not keys of the input)."""
    path: list[str | int] = []
    current = mapping
    for part in location:
        if isinstance(current, dict):
            if part in current:
                path.append(part)
                current = current[part]
                continue
            if isinstance(part, str) and ("[" in part or "-" in part or part.startswith("function-")):
                continue
            path.append(part)
            current = None
        elif isinstance(current, list | tuple) and isinstance(part, int) and 0 <= part < len(current):
            path.append(part)
            current = current[part]
        elif current is None or isinstance(part, int):
            path.append(part)
            current = None
        # Any other string after a scalar value is a union tag: skip it.
    return tuple(path)


def _describe(problem: ErrorDetails, path: tuple[str | int, ...]) -> str:
    kind = problem["type"]
    value = problem.get("input")
    context = problem.get("ctx") or {}
    shown = format_value(value)
    if kind == "missing":
        return "missing required key"
    if kind == "extra_forbidden":
        allowed = _allowed_keys(path[:-1])
        listing = f"; allowed keys here: {', '.join(allowed) or 'none'}"
        return f"unknown key{listing}"
    if kind == "literal_error":
        return f"got {shown}; allowed: {context.get('expected', '')}"
    if kind in ("greater_than", "greater_than_equal", "less_than", "less_than_equal"):
        symbol = {"greater_than": ">", "greater_than_equal": ">=", "less_than": "<", "less_than_equal": "<="}[kind]
        bound = next(iter(context.values())) if context else "?"
        return f"got {shown}; must be {symbol} {bound}{_bound_hint(path)}"
    if kind == "finite_number":
        return f"got {shown}; must be a finite number (not nan or inf)"
    if kind in _EXPECTED:
        got = _TOML_TYPE_NAMES.get(type(value), type(value).__name__)
        return f"got {shown} ({got}); expected {_EXPECTED[kind]}"
    if kind in ("too_short", "too_long"):
        actual = context.get("actual_length")
        wanted = context.get("min_length") if kind == "too_short" else context.get("max_length")
        relation = "at least" if kind == "too_short" else "at most"
        if path and path[-1] in ("position", "rpy_deg"):
            return f"has {actual} values; expected exactly 3"
        if path and path[-1] in ("poses", "factors"):
            return f"has {actual} entries; expected {relation} {wanted}"
        return f"has {actual} items; expected {relation} {wanted}"
    if kind == "string_pattern_mismatch":
        if path and path[-1] == "parameter":
            return f"got {shown}; expected theta<i>, d<i>, a<i> or alpha<i> with link i = 1, 2, ..."
        return f"got {shown}; a name starts with a letter and has only letters, digits and _ . + -"
    if kind == "string_too_short":
        return "must not be empty"
    if kind == "string_too_long":
        return f"is too long (at most {context.get('max_length')} characters)"
    if kind == "value_error":
        message = str(context.get("error", problem["msg"]))
        return message.removeprefix("Value error, ")
    if kind.startswith("union_tag"):
        return f"{problem['msg']}"
    return f"got {shown}; {problem['msg'].lower()}"


def _bound_hint(path: tuple[str | int, ...]) -> str:
    names = [part for part in path if isinstance(part, str)]
    if names and names[-1] in ("tolerances", "tolerances_deg"):
        return " (a tolerance is a positive, finite number)"
    if names and names[-1] == "samples":
        return " (Monte Carlo samples per case and pose)"
    return ""


def _allowed_keys(path: tuple[str | int, ...]) -> tuple[str, ...]:
    """The keys the model at ``path`` accepts (for 'unknown key' messages)."""
    annotation: Any = StudyConfig
    for part in path:
        annotation = _unwrap(annotation)
        if isinstance(part, int):
            arguments = typing.get_args(annotation)
            annotation = arguments[0] if arguments else None
            continue
        if isinstance(annotation, type) and issubclass(annotation, BaseModel) and part in annotation.model_fields:
            annotation = annotation.model_fields[part].annotation
        elif typing.get_origin(annotation) is dict:
            annotation = typing.get_args(annotation)[1]
        else:
            return ()
    annotation = _unwrap(annotation)
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return tuple(annotation.model_fields)
    return ()


def _unwrap(annotation: Any) -> Any:
    """Strip Optional[...] and Annotated[...] to the underlying type."""
    while True:
        origin = typing.get_origin(annotation)
        if origin is typing.Annotated:
            annotation = typing.get_args(annotation)[0]
            continue
        if origin in (typing.Union, types.UnionType):
            members = [member for member in typing.get_args(annotation) if member is not type(None)]
            if len(members) == 1:
                annotation = members[0]
                continue
        return annotation
