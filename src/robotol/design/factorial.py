"""Full factorial designs for any mix of level counts."""

from __future__ import annotations

import math
import numbers
from collections.abc import Sequence

import numpy as np

from robotol.design.arrays import OrthogonalArray, format_name
from robotol.errors import DesignError


def _level_counts(levels: Sequence[int]) -> tuple[int, ...]:
    """The level counts as Python ints; anything but a sequence of whole numbers >= 2 raises DesignError."""
    if isinstance(levels, str | bytes) or not isinstance(levels, Sequence | np.ndarray):
        raise DesignError(f"full factorial levels must be one or more counts >= 2, got {levels!r}")
    message = f"full factorial levels must be one or more counts >= 2, got {list(levels)}"
    counts: list[int] = []
    for level in levels:
        # bool is an Integral but no level count; 2.0 is accepted, 2.5 and NaN are not silently truncated.
        if isinstance(level, bool | np.bool_) or not isinstance(level, numbers.Real):
            raise DesignError(message)
        if not (math.isfinite(level) and level == int(level) and level >= 2):
            raise DesignError(message)
        counts.append(int(level))
    if not counts:
        raise DesignError(message)
    return tuple(counts)


def full_factorial(levels: Sequence[int]) -> OrthogonalArray:
    """Every combination of the factors' levels, first factor slowest, level 0 first (the paper's case order).

    Parameters
    ----------
    levels : sequence of int
        Level count of each factor (each at least 2).

    Returns
    -------
    OrthogonalArray
        ``prod(levels)`` runs, one column per factor, named e.g. ``L16(2^4)``; its strength is ``len(levels)``.
    """
    counts = _level_counts(levels)
    # Python integers: numpy's int64 product wraps around for 64 two-level factors and passes the size check.
    runs = math.prod(counts)
    if runs > 10_000_000:
        raise DesignError(f"full factorial of levels {list(counts)} has {runs} runs, more than 10000000")
    grids = np.meshgrid(*[np.arange(count) for count in counts], indexing="ij")
    table = np.stack([grid.reshape(-1) for grid in grids], axis=1)
    return OrthogonalArray(
        name=format_name(runs, counts),
        table=table,
        levels=counts,
        provenance="full factorial, first factor slowest",
    )
