"""The one check of the whole numbers a design takes: level counts, factor pairs and column indices.

Every entry point of ``robotol.design`` (choosing an array, placing factors on one, full factorials, inner and outer
arrays, column selections) reads its level counts and indices through these functions, so a count of 2.5 or a
column ``"3"`` is refused the same way everywhere instead of being truncated by ``int()`` in one place.

Accepted: Python and numpy integers and integral floats (``2.0``). Refused: bools, text, NaN, infinities and
fractions.

Public names: ``whole_number``, ``level_counts``, ``factor_pairs``, ``column_indices``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from robotol.errors import DesignError


def whole_number(value: object) -> int | None:
    """``value`` as an int when it is a whole number (ints, integral floats, numpy scalars), else ``None``."""
    if isinstance(value, bool | np.bool_ | str | bytes):
        return None
    try:
        number = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        return None
    if not math.isfinite(number) or not number.is_integer():
        return None
    return int(number)


def _is_list(value: object) -> bool:
    return not isinstance(value, str | bytes) and isinstance(value, Sequence | np.ndarray)


def level_counts(levels: Sequence[int], *, what: str = "factor levels") -> tuple[int, ...]:
    """The level counts as Python ints; anything but one or more whole numbers >= 2 raises ``DesignError``.

    ``what`` names the argument in the message (e.g. ``"full factorial levels"``).
    """
    if not _is_list(levels):
        raise DesignError(f"{what} must be one or more counts >= 2, got {levels!r}")
    counts = tuple(whole_number(level) for level in levels)
    if not counts or any(level is None or level < 2 for level in counts):
        raise DesignError(f"{what} must be one or more counts >= 2, got {list(levels)}")
    return counts  # type: ignore[return-value]


def factor_pairs(interactions: Sequence[Sequence[int]], factors: int) -> tuple[tuple[int, int], ...]:
    """Distinct 0-based factor pairs ``(low, high)`` among ``factors``, in first-seen order; bad pairs raise."""
    if not _is_list(interactions):
        raise DesignError(f"interactions must be a list of factor pairs, got {interactions!r}")
    pairs: list[tuple[int, int]] = []
    for pair in interactions:
        members = tuple(whole_number(value) for value in pair) if _is_list(pair) else None
        if members is None or len(members) != 2 or None in members:
            raise DesignError(f"interaction {pair!r}: expected a pair of 0-based factor numbers")
        first, second = members
        assert first is not None and second is not None
        if first == second or not (0 <= first < factors and 0 <= second < factors):
            raise DesignError(
                f"interaction {first + 1}x{second + 1} must join two different factors among 1 .. {factors}"
            )
        ordered = (min(first, second), max(first, second))
        if ordered not in pairs:
            pairs.append(ordered)
    return tuple(pairs)


def column_indices(columns: Sequence[int], *, what: str = "columns") -> tuple[int, ...]:
    """0-based column indices as Python ints; a non-list or an entry that is no whole number raises ``DesignError``.

    Range and distinctness are the caller's to check: each names its own array in the message.
    """
    if not _is_list(columns):
        raise DesignError(f"{what} must be a list of 0-based column numbers, got {columns!r}")
    indices = tuple(whole_number(column) for column in columns)
    if any(index is None for index in indices):
        raise DesignError(f"{what} must be whole 0-based column numbers, got {list(columns)}")
    return indices  # type: ignore[return-value]
