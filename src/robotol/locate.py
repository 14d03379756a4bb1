"""Find the line of a key in TOML text, so that validation errors can point at it.

``tomllib`` returns plain dictionaries without positions. This module scans the text itself, tracking table
headers (``[a.b]``, ``[[a]]`` with their array indices) and ``key = value`` lines (dotted keys included), and maps
every key path it sees to the 1-based line where it starts. It is deliberately forgiving: it runs only on text that
``tomllib`` has already parsed, and a path it cannot place falls back to its nearest placed ancestor. Study files
and robot files both use it.

Public names: ``KeyPath``, ``key_lines``, ``line_of``, ``format_key_path``.
"""

from __future__ import annotations

import re
from collections.abc import Sequence

KeyPath = tuple[str | int, ...]

_BARE_KEY = re.compile(r"[A-Za-z0-9_-]+")


def _parse_key(text: str, position: int) -> tuple[list[str], int] | None:
    """Parse a (possibly dotted, possibly quoted) key starting at ``position``; return its parts and the end."""
    parts: list[str] = []
    index = position
    length = len(text)
    while True:
        while index < length and text[index] in " \t":
            index += 1
        if index >= length:
            return None
        character = text[index]
        if character in "\"'":
            end = text.find(character, index + 1)
            while character == '"' and end > 0 and text[end - 1] == "\\":
                end = text.find(character, end + 1)
            if end < 0:
                return None
            parts.append(text[index + 1 : end])
            index = end + 1
        else:
            match = _BARE_KEY.match(text, index)
            if match is None:
                return None
            parts.append(match.group(0))
            index = match.end()
        while index < length and text[index] in " \t":
            index += 1
        if index < length and text[index] == ".":
            index += 1
            continue
        return parts, index


def _strip_strings_and_comment(line: str) -> str:
    """Return ``line`` with string contents blanked and any comment removed (for bracket counting)."""
    result = []
    quote = ""
    index = 0
    while index < len(line):
        character = line[index]
        if quote:
            if character == "\\" and quote == '"':
                index += 2
                continue
            if character == quote:
                quote = ""
            index += 1
            continue
        if character in "\"'":
            quote = character
        elif character == "#":
            break
        else:
            result.append(character)
        index += 1
    return "".join(result)


def key_lines(text: str) -> dict[KeyPath, int]:
    """Map each key path found in ``text`` (tables, array-of-table entries, keys) to its 1-based line."""
    lines: dict[KeyPath, int] = {}
    array_counts: dict[KeyPath, int] = {}
    table: KeyPath = ()
    depth = 0  # open brackets/braces of a value that spans several lines
    open_string = ""  # the delimiter of a multi-line string still open
    for number, raw in enumerate(text.splitlines(), start=1):
        stripped = raw.strip()
        if open_string:
            if raw.count(open_string) % 2 == 1:
                open_string = ""
            continue
        if depth > 0:
            code = _strip_strings_and_comment(raw)
            depth += code.count("[") + code.count("{") - code.count("]") - code.count("}")
            continue
        if not stripped or stripped.startswith("#"):
            continue
        if stripped.startswith("[["):
            parsed = _parse_key(stripped, 2)
            if parsed is None:
                continue
            base = (*_resolve(tuple(parsed[0][:-1]), array_counts), parsed[0][-1])
            index = array_counts.get(base, -1) + 1
            # Sub-arrays of an earlier entry are forgotten when a new entry of the array starts.
            for key in [key for key in array_counts if key[: len(base)] == base and len(key) > len(base)]:
                del array_counts[key]
            array_counts[base] = index
            table = (*base, index)
            lines.setdefault(base, number)
            lines[table] = number
            continue
        if stripped.startswith("["):
            parsed = _parse_key(stripped, 1)
            if parsed is None:
                continue
            table = _resolve(tuple(parsed[0]), array_counts)
            lines.setdefault(table, number)
            continue
        parsed = _parse_key(raw, 0)
        if parsed is None:
            continue
        parts, end = parsed
        if end >= len(raw) or raw[end] != "=":
            continue
        path = table
        for part in parts:
            path = (*path, part)
            lines.setdefault(path, number)
        rest = raw[end + 1 :].strip()
        for delimiter in ('"""', "'''"):
            if rest.startswith(delimiter) and rest.count(delimiter) == 1:
                open_string = delimiter
        if open_string:
            continue
        value = _strip_strings_and_comment(rest)
        depth = value.count("[") + value.count("{") - value.count("]") - value.count("}")
    return lines


def _resolve(path: tuple[str, ...], array_counts: dict[KeyPath, int]) -> KeyPath:
    """Insert the current index of every array of tables that ``path`` passes through."""
    resolved: KeyPath = ()
    for part in path:
        resolved = (*resolved, part)
        if resolved in array_counts:
            resolved = (*resolved, array_counts[resolved])
    return resolved


def line_of(text: str, path: Sequence[str | int]) -> int | None:
    """Return the 1-based line of ``path`` in ``text``, or of its nearest ancestor found; ``None`` if none is."""
    found = key_lines(text)
    candidate = tuple(path)
    while candidate:
        if candidate in found:
            return found[candidate]
        candidate = candidate[:-1]
    return None


def format_key_path(path: Sequence[str | int]) -> str:
    """``("factors", 1, "tolerances_deg", 0)`` -> ``"factors[2].tolerances_deg[1]"`` (1-based indices)."""
    text = ""
    for part in path:
        if isinstance(part, int):
            text += f"[{part + 1}]"
        else:
            text += f".{part}" if text else str(part)
    return text
