"""Typed results of the three estimators of the per-case, per-pose smaller-the-better S/N.

Every estimator returns a frozen result with the same core fields, so the later stages can treat them alike:

- ``mean_square`` (cases, poses): the estimate of E[y^2], y the position error (length unit) or the orientation
  error (degrees); ``sn`` (cases, poses) = -10 log10(mean_square) in dB;
- aggregates over poses: ``sn_mean`` (cases,) the mean of the per-pose S/N, ``sn_worst`` (cases,) the minimum
  (the worst pose), ``sn_pooled`` (cases,) = -10 log10 of the mean square averaged over poses;
- ``evaluations`` (int) with ``evaluation_kind``: forward-kinematics evaluations (Taguchi, Monte Carlo: cases x
  runs or samples x poses) or parameter-Jacobian evaluations (analytic: one per pose).

Public names
------------
``Estimate`` (the common fields), ``TaguchiEstimate``, ``MonteCarloEstimate``, ``AnalyticEstimate``;
``ESTIMATOR_NAMES`` (``robotol.options.ESTIMATORS``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from robotol.evaluate.aggregate import aggregate_sn
from robotol.evaluate.population import PopulationStatistics
from robotol.options import ESTIMATORS, PoseAggregate

ESTIMATOR_NAMES = ESTIMATORS


@dataclass(frozen=True, eq=False)
class Estimate:
    """Per-case, per-pose smaller-the-better S/N estimated by one method.

    Attributes
    ----------
    method : {"taguchi", "montecarlo", "analytic"}
    response : {"position", "orientation"}
    orientation_metric : {"rpy", "geodesic"} or None
        ``None`` for position responses.
    unit : str
        Unit of the response y: the robot's length unit, or ``"deg"``.
    parameters : tuple of str
        The F toleranced parameters.
    tolerances : ndarray (cases, F)
        The tolerance cases evaluated, internal units (radians / length unit).
    pose_names : tuple of str
        The P nominal poses.
    mean_square : ndarray (cases, poses)
        Estimated mean of y^2 (unit squared).
    sn : ndarray (cases, poses)
        -10 log10(mean_square), dB.
    evaluations : int
        Kinematics evaluations used.
    evaluation_kind : str
        ``"forward kinematics"`` or ``"parameter jacobian"``.
    """

    method: str
    response: str
    orientation_metric: str | None
    unit: str
    parameters: tuple[str, ...]
    tolerances: np.ndarray
    pose_names: tuple[str, ...]
    mean_square: np.ndarray
    sn: np.ndarray
    evaluations: int
    evaluation_kind: str

    @property
    def cases(self) -> int:
        """Number of tolerance cases."""
        return int(self.sn.shape[0])

    @property
    def poses(self) -> int:
        """Number of nominal poses."""
        return int(self.sn.shape[1])

    @property
    def sn_mean(self) -> np.ndarray:
        """(cases,) mean over poses of the per-pose S/N, dB."""
        return aggregate_sn(self.sn, self.mean_square, "mean")

    @property
    def sn_worst(self) -> np.ndarray:
        """(cases,) the worst (lowest) per-pose S/N, dB."""
        return aggregate_sn(self.sn, self.mean_square, "worst")

    @property
    def sn_pooled(self) -> np.ndarray:
        """(cases,) -10 log10 of the mean square averaged over poses, dB."""
        return aggregate_sn(self.sn, self.mean_square, "pooled")

    def aggregate(self, name: PoseAggregate) -> np.ndarray:
        """(cases,) the S/N aggregated over poses as ``name`` says (``"mean"``, ``"worst"`` or ``"pooled"``), dB."""
        return aggregate_sn(self.sn, self.mean_square, name)


@dataclass(frozen=True, eq=False)
class TaguchiEstimate(Estimate):
    """The outer-array (Taguchi) estimate.

    Attributes (beyond :class:`Estimate`)
    -------------------------------------
    noise_array : str
        Full name of the outer array, e.g. ``"L8(2^7)"``.
    noise_columns : tuple of int
        0-based outer-array columns, one per toleranced parameter.
    noise_levels : int
        2 (-t, +t) or 3 (-t, 0, +t).
    outer_runs : int
        Outer runs per case.
    mean_error : ndarray (cases, poses)
        Mean of y over the outer runs (not used by the S/N).
    """

    noise_array: str
    noise_columns: tuple[int, ...]
    noise_levels: int
    outer_runs: int
    mean_error: np.ndarray


@dataclass(frozen=True, eq=False)
class MonteCarloEstimate(Estimate):
    """The sampled (Monte Carlo) estimate, with a confidence interval on each S/N.

    Attributes (beyond :class:`Estimate`)
    -------------------------------------
    distribution : {"normal", "uniform", "truncated-normal"}
    k : float
        Normal and truncated normal: sigma = tolerance / k (truncation at +-tolerance); ignored by uniform.
    samples : int
        Samples per case.
    seed : int
    common_random_numbers : bool
        True: every case scales the same standard draws by its own tolerances.
    confidence : float
        Level of the interval, e.g. 0.95.
    mean_square_standard_error : ndarray (cases, poses)
        Standard error of the mean of y^2 (from the sample variance of y^2).
    sn_low, sn_high : ndarray (cases, poses)
        Confidence interval on ``sn`` (delta method: half-width z * 10 / ln 10 * se / mean_square), dB.
    mean_error : ndarray (cases, poses)
        Sample mean of y (not used by the S/N).
    population : PopulationStatistics or None
        Yield, quantiles and capability against the ``limit`` given to the estimator (``None`` without one).
    """

    distribution: str
    k: float
    samples: int
    seed: int
    common_random_numbers: bool
    confidence: float
    mean_square_standard_error: np.ndarray
    sn_low: np.ndarray
    sn_high: np.ndarray
    mean_error: np.ndarray
    population: PopulationStatistics | None = None


@dataclass(frozen=True, eq=False)
class AnalyticEstimate(Estimate):
    """The first-order (Jacobian) estimate E[y^2] = trace(J Sigma J^T).

    Attributes (beyond :class:`Estimate`)
    -------------------------------------
    distribution : {"normal", "uniform", "truncated-normal"}
    k : float
    variances : ndarray (cases, F)
        The deviations' second moments (internal units squared): (t/k)^2, t^2/3, or the truncated normal's.
    correlation : ndarray (F, F)
        Correlation matrix of the deviations (the identity unless given).
    """

    distribution: str
    k: float
    variances: np.ndarray
    correlation: np.ndarray
