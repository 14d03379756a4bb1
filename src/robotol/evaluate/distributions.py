"""Deviation distributions of a toleranced parameter, as unit-free multipliers of its tolerance t.

- ``"normal"``: sigma = t / k (the paper's Monte Carlo numbers need k = 1; its "3 sigma" wording would be k = 3);
- ``"uniform"``: uniform on [-t, +t] (k is not used);
- ``"truncated-normal"``: normal with sigma = t / k, truncated at +-t (that is, at +-k sigma).

A deviation is ``multiplier * t``. :func:`second_moment` gives E[multiplier^2], so a deviation's variance is
``second_moment * t^2``: 1 / k^2, 1 / 3, and (1 - 2 k phi(k) / (2 Phi(k) - 1)) / k^2.

Public names
------------
``Distribution``, ``DISTRIBUTIONS``, ``check_distribution(distribution, k) -> (distribution, k)``,
``standard_multipliers(distribution, k, rng, shape) -> ndarray``, ``second_moment(distribution, k) -> float``.
"""

from __future__ import annotations

import math

import numpy as np
from scipy import special

from robotol.errors import RobotolError
from robotol.options import DISTRIBUTIONS as DISTRIBUTIONS
from robotol.options import Distribution as Distribution
from robotol.options import checked_choice


def check_distribution(distribution: str, k: float) -> tuple[str, float]:
    """Validate a distribution name and its k (finite, > 0).

    Raises
    ------
    UnknownNameError
        For an unknown distribution (the message lists the valid ones).
    RobotolError
        For a bad k.
    """
    checked_choice("distribution", distribution, DISTRIBUTIONS)
    value = float(k)
    if not math.isfinite(value) or value <= 0.0:
        raise RobotolError(f"k (sigma = tolerance / k) must be finite and > 0; got {k!r}")
    return distribution, value


def standard_multipliers(distribution: str, k: float, rng: np.random.Generator, shape: tuple[int, ...]) -> np.ndarray:
    """Draw multipliers of the tolerance, shape ``shape``, from ``rng``.

    The truncated normal uses the inverse CDF on uniform draws, written with erf so that it stays exact in the
    tails: ``z = sqrt(2) erfinv(w erf(k / sqrt(2)))`` with ``w`` uniform on [-1, 1).
    """
    distribution, k = check_distribution(distribution, k)
    if distribution == "normal":
        return rng.standard_normal(shape) / k
    if distribution == "uniform":
        return 2.0 * rng.random(shape) - 1.0
    w = 2.0 * rng.random(shape) - 1.0
    return math.sqrt(2.0) * special.erfinv(w * math.erf(k / math.sqrt(2.0))) / k


def second_moment(distribution: str, k: float) -> float:
    """E[multiplier^2]: the deviation variance divided by t^2."""
    distribution, k = check_distribution(distribution, k)
    if distribution == "normal":
        return 1.0 / k**2
    if distribution == "uniform":
        return 1.0 / 3.0
    density = math.exp(-0.5 * k * k) / math.sqrt(2.0 * math.pi)
    mass = math.erf(k / math.sqrt(2.0))
    return (1.0 - 2.0 * k * density / mass) / k**2
