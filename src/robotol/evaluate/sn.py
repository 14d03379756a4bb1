"""Signal-to-noise ratios (Taguchi), in decibels, reduced along one axis of repeated measurements.

Every function takes an array ``y`` whose ``axis`` (default the last) holds the repeated measurements (the outer
array runs, Monte Carlo draws or replicates) and returns the S/N with that axis removed. Degenerate data give the
mathematical limit instead of raising: a smaller-the-better S/N of all-zero errors is ``+inf``, a larger-the-better
S/N with a zero response is ``-inf``, a nominal-the-best S/N of constant data is ``+inf``.

Public names: ``SN_KINDS``, ``SNKind``, ``sn_smaller_the_better``, ``sn_larger_the_better``,
``sn_nominal_the_best``, ``sn_nominal_the_best_variance``, ``sn_from_mean_square``, ``signal_to_noise``.
"""

from __future__ import annotations

from typing import cast

import numpy as np

from robotol.errors import DesignError, UnknownNameError
from robotol.options import SN_KINDS as SN_KINDS
from robotol.options import SNKind as SNKind


def sn_from_mean_square(mean_square: np.ndarray | float) -> np.ndarray:
    """Return ``-10 log10(mean_square)`` (dB): the smaller-the-better S/N of data with that mean square.

    Parameters
    ----------
    mean_square : array_like, any shape
        Mean of the squared responses (non-negative).
    """
    with np.errstate(divide="ignore"):
        return -10.0 * np.log10(np.asarray(mean_square, dtype=float))


def sn_smaller_the_better(y: np.ndarray, axis: int = -1) -> np.ndarray:
    """Smaller-the-better S/N: ``-10 log10(mean(y^2))`` over ``axis`` (dB).

    Parameters
    ----------
    y : array_like (..., n, ...)
        Responses; ``axis`` holds the ``n`` repeated measurements.
    axis : int
        The axis of repeated measurements.
    """
    values = np.asarray(y, dtype=float)
    return sn_from_mean_square(np.mean(values * values, axis=axis))


def sn_larger_the_better(y: np.ndarray, axis: int = -1) -> np.ndarray:
    """Larger-the-better S/N: ``-10 log10(mean(1 / y^2))`` over ``axis`` (dB); a zero response gives ``-inf``."""
    values = np.asarray(y, dtype=float)
    with np.errstate(divide="ignore"):
        inverse_square = 1.0 / (values * values)
    with np.errstate(divide="ignore", invalid="ignore"):
        return 10.0 * np.log10(1.0 / np.mean(inverse_square, axis=axis))


def _sample_variance(values: np.ndarray, axis: int) -> np.ndarray:
    # ddof=1: Taguchi's nominal-the-best ratios use the unbiased sample variance of the repetitions.
    return np.var(values, axis=axis, ddof=1)


def sn_nominal_the_best(y: np.ndarray, axis: int = -1) -> np.ndarray:
    """Nominal-the-best S/N: ``10 log10(mean^2 / s^2)`` over ``axis`` (dB), ``s^2`` the sample variance (ddof 1).

    Needs at least two measurements along ``axis`` (otherwise the result is NaN).
    """
    values = np.asarray(y, dtype=float)
    mean = np.mean(values, axis=axis)
    with np.errstate(divide="ignore", invalid="ignore"):
        variance = _sample_variance(values, axis)
        return 10.0 * np.log10(mean * mean / variance)


def sn_nominal_the_best_variance(y: np.ndarray, axis: int = -1) -> np.ndarray:
    """Nominal-the-best S/N of the variance only: ``-10 log10(s^2)`` over ``axis`` (dB), ``s^2`` with ddof 1."""
    values = np.asarray(y, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        return -10.0 * np.log10(_sample_variance(values, axis))


_FUNCTIONS = {
    "smaller": sn_smaller_the_better,
    "larger": sn_larger_the_better,
    "nominal": sn_nominal_the_best,
    "nominal-variance": sn_nominal_the_best_variance,
}


def validate_sn_kind(kind: str) -> SNKind:
    """Return ``kind`` if it names an S/N ratio; raise ``UnknownNameError`` listing the valid kinds otherwise."""
    if kind not in _FUNCTIONS:
        raise UnknownNameError(f"unknown S/N kind {kind!r}; valid kinds: {', '.join(SN_KINDS)}")
    return cast("SNKind", kind)  # one of the vocabulary's values, checked above


def signal_to_noise(y: np.ndarray, kind: SNKind | str, axis: int = -1) -> np.ndarray:
    """S/N of ``kind`` (one of ``SN_KINDS``) over ``axis`` of ``y`` (dB).

    Raises
    ------
    UnknownNameError
        If ``kind`` is not one of "smaller", "larger", "nominal", "nominal-variance".
    """
    function = _FUNCTIONS[validate_sn_kind(kind)]
    try:
        values = np.asarray(y, dtype=float)
    except (TypeError, ValueError):
        raise DesignError(f"S/N {kind!r}: the responses must be real numbers; got {type(y).__name__}") from None
    return function(values, axis=axis)
