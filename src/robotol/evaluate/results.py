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
``EstimatorName``, ``ESTIMATOR_NAMES`` (``robotol.options.ESTIMATORS``).

Every estimate has a short ``repr``, an HTML view, and ``to_frame()``: one row per case and pose with columns
``case`` (1-based), ``pose`` (name), one column per toleranced parameter (the case's tolerance, radians or the
length unit), ``sn`` (dB), ``rms_error`` (the response's unit) and, for Monte Carlo, ``sn_low``, ``sn_high`` (dB);
the units are in ``frame.attrs["units"]``. Its arrays are read-only.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from robotol.display import Displayed, frame_from_columns, freeze_arrays
from robotol.evaluate.aggregate import aggregate_sn
from robotol.evaluate.population import PopulationStatistics
from robotol.kinematics.robot import parameter_is_angle
from robotol.options import ESTIMATORS, PoseAggregate

ESTIMATOR_NAMES = ESTIMATORS


@dataclass(frozen=True, eq=False, repr=False)
class Estimate(Displayed):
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

    def __post_init__(self) -> None:
        freeze_arrays(self)

    def _settings(self) -> str:
        return ""

    def _summary_lines(self) -> list[str]:
        response = self.response if self.orientation_metric is None else f"{self.response} ({self.orientation_metric})"
        mean = self.sn_mean
        best, worst = int(np.argmax(mean)), int(np.argmin(mean))
        lines = [
            f"{type(self).__name__} of {response}: {self.cases} cases x {self.poses} "
            f"pose{'s' if self.poses != 1 else ''}, "
            f"{self.evaluations} {self.evaluation_kind} evaluations",
            f"  parameters: {', '.join(self.parameters)}",
        ]
        if self._settings():
            lines.append(f"  {self._settings()}")
        lines.append(
            f"  S/N mean over poses: best case {best + 1} {mean[best]:.4f} dB, worst case {worst + 1} "
            f"{mean[worst]:.4f} dB (RMS {10 ** (-mean[worst] / 20):.4g} {self.unit})"
        )
        lines.append("  .sn, .mean_square (cases x poses), .sn_mean, .sn_worst, .sn_pooled; to_frame() for a table")
        return lines

    def _frame_columns(self) -> tuple[dict[str, Any], dict[str, str]]:
        cases, poses = self.sn.shape
        columns: dict[str, Any] = {
            "case": np.repeat(np.arange(1, cases + 1), poses),
            "pose": [name for _ in range(cases) for name in self.pose_names],
        }
        units: dict[str, str] = {}
        # A position error is in the robot's length unit; an orientation estimate does not record that unit.
        length_unit = self.unit if self.response == "position" else "the robot's length unit"
        for index, parameter in enumerate(self.parameters):
            columns[parameter] = np.repeat(self.tolerances[:, index], poses)
            units[parameter] = "rad" if parameter_is_angle(parameter) else length_unit
        columns["sn"] = self.sn.ravel()
        columns["rms_error"] = np.sqrt(self.mean_square).ravel()
        units.update({"sn": "dB", "rms_error": self.unit})
        return columns, units

    def to_frame(self) -> Any:
        """One row per case and pose (the module docstring lists the columns)."""
        columns, units = self._frame_columns()
        return frame_from_columns(f"{type(self).__name__}.to_frame", columns, units)


@dataclass(frozen=True, eq=False, repr=False)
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

    def _settings(self) -> str:
        columns = ", ".join(str(column + 1) for column in self.noise_columns)
        return f"outer array {self.noise_array}, columns {columns}, {self.noise_levels} levels, {self.outer_runs} runs"


@dataclass(frozen=True, eq=False, repr=False)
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

    def _settings(self) -> str:
        spread = "" if self.distribution == "uniform" else f", sigma = t/{self.k:g}"
        return (
            f"{self.samples} samples per case, {self.distribution}{spread}, seed {self.seed}, "
            f"{self.confidence:.0%} intervals"
        )

    def to_frame(self) -> Any:
        """One row per case and pose, with the interval ``sn_low``, ``sn_high`` (dB) beside ``sn``."""
        columns, units = self._frame_columns()
        columns["sn_low"] = self.sn_low.ravel()
        columns["sn_high"] = self.sn_high.ravel()
        units.update({"sn_low": "dB", "sn_high": "dB"})
        return frame_from_columns("MonteCarloEstimate.to_frame", columns, units)


@dataclass(frozen=True, eq=False, repr=False)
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

    def _settings(self) -> str:
        spread = "" if self.distribution == "uniform" else f", sigma = t/{self.k:g}"
        correlated = "" if np.allclose(self.correlation, np.eye(self.correlation.shape[0])) else ", correlated"
        return f"first order, {self.distribution}{spread}{correlated}"
