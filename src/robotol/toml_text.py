"""Parsing TOML text with a bound on nesting, so that no input ends in a ``RecursionError``."""

from __future__ import annotations

import tomllib
from typing import Any

MAX_NESTING = 64
"""Deepest nesting of tables and arrays accepted; robotol's files need fewer than ten levels."""


def parse_toml(text: str) -> dict[str, Any]:
    """Parse ``text`` like :func:`tomllib.loads`, refusing nesting deeper than :data:`MAX_NESTING` levels.

    ``tomllib`` recurses once per level of nested arrays and inline tables, and code that walks the parsed
    mapping recurses once per level of (dotted) tables; either would overflow the interpreter's stack on a file
    nested hundreds of levels deep. Both are reported as :class:`tomllib.TOMLDecodeError`, the error callers
    already turn into their one-line message.
    """
    try:
        mapping = tomllib.loads(text)
    except RecursionError:
        raise tomllib.TOMLDecodeError(_too_deep_message()) from None
    # Measured without recursion: a stack of (value, depth) pairs.
    pending: list[tuple[Any, int]] = [(mapping, 1)]
    while pending:
        value, depth = pending.pop()
        if depth > MAX_NESTING:
            raise tomllib.TOMLDecodeError(_too_deep_message())
        if isinstance(value, dict):
            pending.extend((item, depth + 1) for item in value.values())
        elif isinstance(value, list):
            pending.extend((item, depth + 1) for item in value)
    return mapping


def _too_deep_message() -> str:
    return f"tables or arrays nested more than {MAX_NESTING} levels deep"
