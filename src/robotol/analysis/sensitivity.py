"""Variance-based sensitivity: Sobol indices of the pose error, and their rank agreement with the ANOVA.

The output is the (nonlinear) pose error ``y_p`` at each nominal pose p -- the position error (length unit) or the
orientation error (degrees) -- as a function of the F toleranced parameters' deviations, which are independent and
distributed as in the study's Monte Carlo estimator at the given tolerances ``t``:

- ``"normal"``: normal, mean 0, sigma = t / k;
- ``"uniform"``: uniform on [-t, +t];
- ``"truncated-normal"``: normal with sigma = t / k truncated at +-t.

First-order (``S_i``) and total (``S_Ti``) indices come from :func:`scipy.stats.sobol_indices` (Saltelli 2010
sampling with Jansen's total-effect estimator): ``n (F + 2)`` error evaluations per pose, batched through forward
kinematics in chunks. A parameter with no effect on the error gets exactly zero (both indices); sampling noise can
make other indices slightly negative or above one, and they are reported as computed.

The cross-check :func:`rank_agreement` compares the ranking of the factors by total index (mean over poses) with
their ranking by the ANOVA of the Taguchi S/N (main-effect sums of squares), by Kendall's tau-b
(:func:`scipy.stats.kendalltau`), and says whether the most significant factor is the same.

Public names: ``SobolIndices``, ``sobol_indices``, ``RankAgreement``, ``rank_agreement``, ``anova_importance``,
``SOBOL_DISTRIBUTIONS``.
"""

from __future__ import annotations

import concurrent.futures
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from robotol.analysis.response import descending_ranks
from robotol.analysis.roundoff import snap_ties
from robotol.compat import generator_keyword
from robotol.design.experiment import scaled_deviations
from robotol.design.factors import parameter_flat_indices
from robotol.display import Displayed, frame_from_columns, freeze_arrays, readonly
from robotol.errors import RobotolError
from robotol.evaluate.batch import evaluate_deviations
from robotol.evaluate.budget import DEFAULT_MEMORY_BYTES, evaluations_within
from robotol.evaluate.engine import run_tasks
from robotol.evaluate.poses import NominalPoses
from robotol.evaluate.responses import check_response, response_unit
from robotol.options import DISTRIBUTIONS, checked_choice

SOBOL_DISTRIBUTIONS = DISTRIBUTIONS


@dataclass(frozen=True, repr=False)
class SobolIndices(Displayed):
    """Sobol indices of the pose error with respect to each factor's deviation.

    Attributes
    ----------
    parameters : tuple of str
        The F factors.
    pose_names : tuple of str
        The P poses.
    first_order : np.ndarray (P, F)
        First-order indices ``S_i`` per pose.
    total : np.ndarray (P, F)
        Total indices ``S_Ti`` per pose.
    first_order_mean, total_mean : np.ndarray (F,)
        Means over the poses (the ranking uses ``total_mean``).
    tolerances : np.ndarray (F,)
        The tolerances the deviations were drawn at (API units).
    distribution : str
    k : float
    response, unit : str
    samples : int
        The base sample count ``n``.
    evaluations : int
        Forward-kinematics evaluations: ``n (F + 2) P`` (0 for a single factor, whose indices are 1).
    """

    parameters: tuple[str, ...]
    pose_names: tuple[str, ...]
    first_order: np.ndarray
    total: np.ndarray
    first_order_mean: np.ndarray
    total_mean: np.ndarray
    tolerances: np.ndarray
    distribution: str
    k: float
    response: str
    unit: str
    samples: int
    evaluations: int

    def __post_init__(self) -> None:
        freeze_arrays(self)

    def _summary_lines(self) -> list[str]:
        order = np.argsort(-self.total_mean, kind="stable")
        lines = [
            f"SobolIndices of the {self.response} error: {len(self.parameters)} factors x {len(self.pose_names)} "
            f"poses, {self.samples} base samples ({self.distribution}), {self.evaluations} evaluations"
        ]
        for index in order[:12]:
            lines.append(
                f"  {self.parameters[index]}: total {self.total_mean[index]:.3f}, first order "
                f"{self.first_order_mean[index]:.3f} (mean over poses)"
            )
        if len(order) > 12:
            lines.append(f"  ... {len(order) - 12} more factors; to_frame() lists every factor and pose")
        return lines

    def to_frame(self) -> Any:
        """One row per pose and factor: ``pose``, ``parameter``, ``first_order``, ``total`` (unit-free indices)
        and ``tolerance`` (the deviation scale, radians or the length unit)."""
        poses, factors = self.first_order.shape
        return frame_from_columns(
            "SobolIndices.to_frame",
            {
                "pose": np.repeat(np.asarray(self.pose_names, dtype=object), factors),
                "parameter": list(self.parameters) * poses,
                "first_order": self.first_order.ravel(),
                "total": self.total.ravel(),
                "tolerance": np.tile(self.tolerances, poses),
            },
            {},
        )


def _distributions(tolerances: np.ndarray, distribution: str, k: float) -> list:
    from scipy import stats

    checked_choice("distribution", distribution, DISTRIBUTIONS)
    if not (np.isfinite(k) and k > 0.0):
        raise RobotolError(f"k = {k!r} must be finite and > 0")
    if distribution == "normal":
        return [stats.norm(loc=0.0, scale=t / k) for t in tolerances]
    if distribution == "uniform":
        return [stats.uniform(loc=-t, scale=2.0 * t) for t in tolerances]
    return [stats.truncnorm(-k, k, loc=0.0, scale=t / k) for t in tolerances]


def _sobol_task(robot, indices, deviations: np.ndarray, poses: NominalPoses, response: str, metric: str) -> np.ndarray:
    """Errors (m, P) of the (m, F) factor deviations at every pose."""
    return evaluate_deviations(
        robot, poses, scaled_deviations(robot, indices, deviations, np.ones(deviations.shape[1])), response, metric
    )


def sobol_indices(
    robot,
    poses: NominalPoses,
    parameters: Sequence[str],
    tolerances: np.ndarray,
    *,
    response: str = "position",
    orientation_metric: str = "rpy",
    distribution: str = "normal",
    k: float = 1.0,
    samples: int = 4096,
    seed: int = 0,
    memory_bytes: int = DEFAULT_MEMORY_BYTES,
    executor: concurrent.futures.Executor | None = None,
) -> SobolIndices:
    """First-order and total Sobol indices of the pose error at every pose.

    Parameters
    ----------
    robot : Robot
    poses : NominalPoses
        P nominal poses.
    parameters : sequence of str, length F
        Toleranced parameters (``theta1``, ``a2``, ...).
    tolerances : array (F,)
        Tolerances in API units (radians / length unit), > 0.
    response : {"position", "orientation"}
    orientation_metric : {"rpy", "geodesic"}
    distribution : {"normal", "uniform", "truncated-normal"}
    k : float
        sigma = tolerance / k for the normal forms.
    samples : int
        Base sample count ``n``, a power of two >= 64 (scipy's Sobol' sequence).
    seed : int
        Seed of the sampling (the same seed gives identical indices).
    memory_bytes : int
        Working-memory budget of one task of deviation sets (:mod:`robotol.evaluate.budget`).
    executor : concurrent.futures.Executor, optional
        Runs the tasks; each error is computed on its own, so the indices do not depend on it.
    """
    response, metric = check_response(response, orientation_metric)
    names = tuple(parameters)
    values = np.asarray(tolerances, dtype=float).reshape(-1)
    if values.shape != (len(names),) or not np.all(np.isfinite(values)) or np.any(values <= 0.0):
        raise RobotolError(f"tolerances must be {len(names)} finite values > 0, one per parameter; got {values}")
    if not isinstance(samples, int | np.integer) or samples < 64 or samples & (samples - 1):
        raise RobotolError(f"samples = {samples!r} must be a power of two >= 64")
    indices = parameter_flat_indices(robot, names)

    def error_of(deviation_matrix: np.ndarray) -> np.ndarray:
        # scipy passes (F, m) deviations and wants (outputs, m): one output per pose.
        columns = deviation_matrix.shape[1]
        result = np.empty((poses.count, columns))
        chunk = max(1, evaluations_within(memory_bytes, robot.n_joints, len(robot.parameter_kinds)) // poses.count)
        starts = range(0, columns, chunk)
        tasks = [
            (robot, indices, deviation_matrix[:, start : start + chunk].T, poses, response, metric or "rpy")
            for start in starts
        ]

        def place(index: int, errors: np.ndarray) -> None:
            result[:, starts[index] : starts[index] + chunk] = errors.T

        run_tasks(_sobol_task, tasks, place, executor=executor)
        return result

    dists = _distributions(values, distribution, float(k))
    if len(names) == 1:
        # One factor explains all the variance by definition (and scipy cannot index a single input).
        first = total = np.ones((poses.count, 1))
        evaluations = 0
    else:
        from scipy import stats  # imported here: scipy.stats alone takes about 0.35 s to import

        generator = {generator_keyword(stats.sobol_indices): np.random.default_rng(seed)}
        outcome = stats.sobol_indices(func=error_of, n=int(samples), dists=dists, **generator)
        first = np.asarray(outcome.first_order, dtype=float).reshape(poses.count, len(names))
        total = np.asarray(outcome.total_order, dtype=float).reshape(poses.count, len(names))
        evaluations = int(samples) * (len(names) + 2) * poses.count
    return SobolIndices(
        parameters=names,
        pose_names=tuple(poses.names),
        first_order=readonly(first),
        total=readonly(total),
        first_order_mean=readonly(first.mean(axis=0)),
        total_mean=readonly(total.mean(axis=0)),
        tolerances=readonly(values),
        distribution=distribution,
        k=float(k),
        response=response,
        unit=response_unit(robot, response),
        samples=int(samples),
        evaluations=evaluations,
    )


@dataclass(frozen=True, repr=False)
class RankAgreement(Displayed):
    """How well two importance rankings of the same factors agree.

    Attributes
    ----------
    parameters : tuple of str
    sobol_total : np.ndarray (F,)
        Importance by Sobol total index.
    anova : np.ndarray (F,)
        Importance by the ANOVA (main-effect sum of squares of the S/N).
    sobol_rank, anova_rank : np.ndarray (F,) int
        1 = most important; tied values (equal to 1e-9 of the largest) share the better rank.
    tau : float
        Kendall's tau-b between the two importances (NaN if either is constant).
    p_value : float
        Two-sided p-value of tau (NaN if tau is).
    most_significant_sobol, most_significant_anova : str
        The top factor of each ranking (the first in factor order among ties).
    agree_on_most_significant : bool
    """

    parameters: tuple[str, ...]
    sobol_total: np.ndarray
    anova: np.ndarray
    sobol_rank: np.ndarray
    anova_rank: np.ndarray
    tau: float
    p_value: float
    most_significant_sobol: str
    most_significant_anova: str
    agree_on_most_significant: bool

    def __post_init__(self) -> None:
        freeze_arrays(self)

    def _summary_lines(self) -> list[str]:
        verdict = "agree" if self.agree_on_most_significant else "differ"
        return [
            f"RankAgreement: Kendall tau {self.tau:.3g} (p = {self.p_value:.3g}) over {len(self.parameters)} factors",
            f"  most important: {self.most_significant_sobol} (Sobol), {self.most_significant_anova} (ANOVA): "
            f"they {verdict}",
        ]

    def to_frame(self) -> Any:
        """One row per factor: ``parameter``, ``sobol_total``, ``anova`` (importances), ``sobol_rank``,
        ``anova_rank`` (1 = most important)."""
        return frame_from_columns(
            "RankAgreement.to_frame",
            {
                "parameter": self.parameters,
                "sobol_total": self.sobol_total,
                "anova": self.anova,
                "sobol_rank": self.sobol_rank,
                "anova_rank": self.anova_rank,
            },
            {},
        )


def _ranks(importance: np.ndarray) -> np.ndarray:
    ranks = descending_ranks(importance)
    ranks.setflags(write=False)
    return ranks


def rank_agreement(parameters: Sequence[str], sobol_total: np.ndarray, anova: np.ndarray) -> RankAgreement:
    """Kendall's tau-b between the Sobol-total and the ANOVA importance of the factors.

    Parameters
    ----------
    parameters : sequence of str, length F
    sobol_total : array (F,)
        For example ``SobolIndices.total_mean``.
    anova : array (F,)
        For example :func:`anova_importance` of an ANOVA of the Taguchi S/N.
    """
    names = tuple(parameters)
    sobol = np.asarray(sobol_total, dtype=float).reshape(-1)
    variance = np.asarray(anova, dtype=float).reshape(-1)
    if sobol.shape != (len(names),) or variance.shape != (len(names),):
        raise RobotolError(
            f"importances must have one value per factor ({len(names)}); got {sobol.shape}, {variance.shape}"
        )
    if not (np.all(np.isfinite(sobol)) and np.all(np.isfinite(variance))):
        raise RobotolError("importances must be finite")
    # Values equal to round-off (the planar arm's two links enter the S/N symmetrically) are ties, not a ranking.
    sobol, variance = snap_ties(sobol), snap_ties(variance)
    if len(names) >= 2 and np.ptp(sobol) > 0.0 and np.ptp(variance) > 0.0:
        from scipy import stats

        outcome = stats.kendalltau(sobol, variance)
        tau, p_value = float(outcome.statistic), float(outcome.pvalue)
    else:
        tau = p_value = float("nan")
    top_sobol = names[int(np.argmax(sobol))]
    top_anova = names[int(np.argmax(variance))]
    return RankAgreement(
        parameters=names,
        sobol_total=readonly(sobol),
        anova=readonly(variance),
        sobol_rank=_ranks(sobol),
        anova_rank=_ranks(variance),
        tau=tau,
        p_value=p_value,
        most_significant_sobol=top_sobol,
        most_significant_anova=top_anova,
        agree_on_most_significant=top_sobol == top_anova,
    )


def anova_importance(anova_result, factor_names: Sequence[str]) -> np.ndarray:
    """Main-effect sum of squares (F,) of each factor in an :class:`robotol.analysis.anova.AnovaResult`.

    The SS (not the percent contribution, which subtracts the error and can go below zero) measures how much of
    the S/N's variation each factor's tolerance explains; pooling does not change it.
    """
    # A factor's main effect is looked up as the one-factor term, never by matching a row's display name.
    return np.array([anova_result.row([name]).ss for name in factor_names], dtype=float)
