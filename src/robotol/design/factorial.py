"""Full factorial designs for any mix of level counts."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from robotol.design.arrays import OrthogonalArray, format_name
from robotol.design.validation import level_counts
from robotol.errors import DesignError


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
    counts = level_counts(levels, what="full factorial levels")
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
