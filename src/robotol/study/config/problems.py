"""Located problems: an error at a key path of a study file, turned into one line naming file, line and key.

Checks raise :class:`StudyProblem` with the key path (as in the parsed TOML: strings and 0-based indices) and a
message; :func:`located_error` adds the file name and the line found in the text and returns the
:class:`robotol.errors.StudyFileError` the caller raises. Key paths are shown dotted with 1-based indices
(``factors[2].tolerances_deg[1]`` is the first tolerance of the second ``[[factors]]`` entry), as entries appear
in the file.

Public names: ``StudyProblem``, ``KeyPath``, ``format_key_path``, ``format_value``, ``located_error``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

from robotol.errors import StudyFileError
from robotol.locate import KeyPath, format_key_path, line_of

_MAX_VALUE_LENGTH = 60


class StudyProblem(Exception):  # noqa: N818 (internal signal, converted to StudyFileError at the boundary)
    """A problem at ``path`` of the study; not a RobotolError until :func:`located_error` places it."""

    def __init__(self, path: Sequence[str | int], message: str) -> None:
        super().__init__(message)
        self.path: KeyPath = tuple(path)
        self.message = message


def format_value(value: Any) -> str:
    """A value as it would be written in TOML (strings quoted, ``nan``/``inf`` bare), shortened if long."""
    text = _toml_text(value)
    if len(text) > _MAX_VALUE_LENGTH:
        text = text[: _MAX_VALUE_LENGTH - 3] + "..."
    return text


def _toml_text(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        escaped = value.replace("\\", "\\\\").replace('"', '\\"')
        return '"' + "".join(character if character.isprintable() else "?" for character in escaped) + '"'
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, int):
        return str(value)
    if isinstance(value, list | tuple):
        return "[" + ", ".join(_toml_text(item) for item in value) + "]"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{key} = {_toml_text(item)}" for key, item in value.items()) + "}"
    return type(value).__name__


def located_error(origin: str, text: str | None, path: Sequence[str | int], message: str) -> StudyFileError:
    """A one-line :class:`StudyFileError`: ``origin:line: key.path: message`` (line and key when known)."""
    line = line_of(text, path) if text is not None and path else None
    where = f"{origin}:{line}" if line is not None else origin
    key = format_key_path(path)
    prefix = f"{where}: {key}: " if key else f"{where}: "
    return StudyFileError(" ".join((prefix + message).split()))
