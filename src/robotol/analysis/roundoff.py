"""The one round-off rule: values that differ by less than a billionth of the largest magnitude are equal.

Simulated S/N carry exact symmetries (two links that enter the error alike, a joint that cannot move the tool
point) which floating point turns into differences of 1e-14 dB or sums of squares of 1e-28 dB^2. Read as data,
they break ties arbitrarily, list factors with no effect among the largest, or zero Lenth's pseudo standard error.
Every ranking, listing and display of the analysis applies this rule.

Public names: ``ROUND_OFF``, ``at_round_off(values, scale)``, ``snap_ties(values)``.
"""

from __future__ import annotations

import itertools

import numpy as np

ROUND_OFF = 1e-9
"""Relative size below which a value, or a difference of two values, is round-off."""


def at_round_off(values: np.ndarray | float, scale: float) -> np.ndarray:
    """Whether each of ``values`` (any shape) is zero to round-off next to ``scale`` (for example the total SS or
    the largest effect): ``|value| <= ROUND_OFF * |scale|``. NaN values are not at round-off."""
    magnitudes = np.abs(np.asarray(values, dtype=float))
    return magnitudes <= ROUND_OFF * abs(float(scale))


def snap_ties(values: np.ndarray) -> np.ndarray:
    """A copy of ``values`` (n,) where values within round-off of each other (next to the largest magnitude)
    are equal: each run of such values takes its smallest, so ranks computed from them tie."""
    values = np.asarray(values, dtype=float)
    scale = float(np.max(np.abs(values))) if values.size else 0.0
    if scale == 0.0:
        return values.copy()
    order = np.argsort(values, kind="stable")
    snapped = values.copy()
    for previous, current in itertools.pairwise(order):
        if snapped[current] - snapped[previous] <= ROUND_OFF * scale:
            snapped[current] = snapped[previous]
    return snapped
