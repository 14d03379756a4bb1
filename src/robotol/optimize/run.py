"""The whole optimisation: allocate on the first-order model, confirm by Monte Carlo, cross-check by Sobol.

1. The first-order mean-square model of the factors at the study's poses (:func:`mean_square_model`).
2. :func:`~robotol.optimize.allocation.allocate`: the cheapest tolerances meeting the target, the Pareto front.
3. Monte Carlo confirmation of the chosen tolerances with ``robotol.evaluate.montecarlo_estimate`` (the study's
   distribution, its own sample count and seed): the S/N aggregated over poses the same way as the target.
4. Optionally, Sobol indices of the pose error at the chosen tolerances, and their rank agreement (Kendall tau)
   with the ANOVA of the Taguchi S/N of the study's inner x outer experiment (main effects): the caller's ANOVA
   when it has one (``anova_importance=``, as :func:`robotol.study.run_study` passes its own), else computed here
   from ``inner`` and ``noise``.

Every kinematics evaluation stays within ``memory_bytes`` (:mod:`robotol.evaluate.budget`).

Public names: ``OptimizationSettings``, ``MonteCarloConfirmation``, ``OptimizationResult``,
``optimize_tolerances``.
"""

from __future__ import annotations

import concurrent.futures
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any, TypedDict

import numpy as np

from robotol.analysis.anova import anova
from robotol.analysis.sensitivity import RankAgreement, SobolIndices, anova_importance, rank_agreement, sobol_indices
from robotol.design.factors import ToleranceCases, ToleranceFactor
from robotol.design.inner import InnerDesign
from robotol.design.noise import NoisePlan
from robotol.display import Displayed, frame_from_columns, freeze_arrays
from robotol.errors import RobotolError
from robotol.evaluate.aggregate import aggregate_mean_square
from robotol.evaluate.budget import DEFAULT_MEMORY_BYTES
from robotol.evaluate.montecarlo import montecarlo_estimate
from robotol.evaluate.poses import NominalPoses
from robotol.evaluate.sn import sn_from_mean_square
from robotol.evaluate.taguchi import taguchi_estimate
from robotol.optimize.allocation import DEFAULT_MAX_COMBINATIONS, Allocation, allocate
from robotol.optimize.costs import FactorCost
from robotol.optimize.model import MeanSquareModel, Target
from robotol.optimize.propagation import mean_square_model
from robotol.optimize.yield_target import (
    YieldAllocation,
    YieldConfirmation,
    YieldTarget,
    allocate_for_yield,
    confirm_yield,
    first_order_yields,
)
from robotol.options import TargetAggregate


@dataclass(frozen=True)
class OptimizationSettings:
    """How to search, confirm and cross-check.

    Attributes
    ----------
    method : {"auto", "exhaustive", "continuous"}
    max_combinations : int
        Largest grid that ``"auto"`` searches exhaustively.
    starts, pareto_points, seed : int
        Continuous solver: starting points, Pareto sweep targets, seed of the random starts.
    response : {"position", "orientation"}
    orientation_metric : {"rpy", "geodesic"}
    distribution : {"normal", "uniform", "truncated-normal"}
    k : float
        sigma = tolerance / k (a study's first-order distribution, robotol.study.distribution).
    confirmation_samples : int
        Monte Carlo samples per pose of the confirmation (0: no confirmation).
    confirmation_seed : int
    sobol_samples : int
        Base sample count of the Sobol indices (a power of two; 0: no Sobol cross-check).
    sobol_seed : int
    """

    method: str = "auto"
    max_combinations: int = DEFAULT_MAX_COMBINATIONS
    starts: int = 8
    pareto_points: int = 25
    seed: int = 0
    response: str = "position"
    orientation_metric: str = "rpy"
    distribution: str = "normal"
    k: float = 1.0
    confirmation_samples: int = 100_000
    confirmation_seed: int = 0
    sobol_samples: int = 4096
    sobol_seed: int = 0


@dataclass(frozen=True, repr=False)
class MonteCarloConfirmation(Displayed):
    """The Monte Carlo S/N at the chosen tolerances.

    Attributes
    ----------
    sn_db : float
        Aggregate over poses as the target's (``"worst"``: the lowest pose S/N; ``"pooled"``: the pooled mean
        square).
    rms_error : float
        ``10^(-sn_db / 20)``, response unit.
    pose_sn_db, pose_sn_low, pose_sn_high : np.ndarray (P,)
        Per-pose S/N with its confidence interval.
    samples : int
        Samples per pose.
    evaluations : int
        Forward-kinematics evaluations (samples x poses).
    seed : int
    meets_target : bool
        Whether the Monte Carlo aggregate meets the target too.
    """

    sn_db: float
    rms_error: float
    pose_sn_db: np.ndarray
    pose_sn_low: np.ndarray
    pose_sn_high: np.ndarray
    samples: int
    evaluations: int
    seed: int
    meets_target: bool

    def __post_init__(self) -> None:
        freeze_arrays(self)

    def _summary_lines(self) -> list[str]:
        verdict = "meets" if self.meets_target else "misses"
        return [
            f"MonteCarloConfirmation: S/N {self.sn_db:.4g} dB, RMS error {self.rms_error:.4g} ({verdict} the target)",
            f"  {self.samples} samples per pose, seed {self.seed}, {self.evaluations} evaluations; to_frame() per pose",
        ]

    def to_frame(self) -> Any:
        """One row per pose: ``pose_index`` (0-based), ``sn``, ``sn_low``, ``sn_high`` (dB)."""
        return frame_from_columns(
            "MonteCarloConfirmation.to_frame",
            {
                "pose_index": np.arange(self.pose_sn_db.shape[0]),
                "sn": self.pose_sn_db,
                "sn_low": self.pose_sn_low,
                "sn_high": self.pose_sn_high,
            },
            {"sn": "dB", "sn_low": "dB", "sn_high": "dB"},
        )


@dataclass(frozen=True, repr=False)
class OptimizationResult(Displayed):
    """Allocation, confirmation and cross-check of one study.

    Attributes
    ----------
    factors : tuple of ToleranceFactor
        The F factors (parameter, display name, candidate tolerances).
    pose_names : tuple of str
        The P poses.
    length_unit : str
        The robot's length unit (of length tolerances).
    model : MeanSquareModel
    allocation : Allocation
    confirmation : MonteCarloConfirmation or None
    sobol : SobolIndices or None
    ranking : RankAgreement or None
        Sobol total index against the ANOVA of the Taguchi S/N (needs an inner design).
    settings : OptimizationSettings
    yield_allocation : YieldAllocation or None
        With a yield target: the search and the first-order yield of the answer (``allocation`` is the
        mean-square allocation it chose).
    yield_confirmation : YieldConfirmation or None
        With a yield target: the Monte Carlo yield at the answer, with its interval.
    """

    factors: tuple[ToleranceFactor, ...]
    pose_names: tuple[str, ...]
    length_unit: str
    model: MeanSquareModel
    allocation: Allocation
    confirmation: MonteCarloConfirmation | None
    sobol: SobolIndices | None
    ranking: RankAgreement | None
    settings: OptimizationSettings
    yield_allocation: YieldAllocation | None = None
    yield_confirmation: YieldConfirmation | None = None

    @property
    def feasible(self) -> bool:
        """Whether the answer meets the target (the yield target, when there is one)."""
        if self.yield_allocation is not None:
            return self.yield_allocation.feasible
        return self.allocation.feasible

    @property
    def user_tolerances(self) -> dict[str, float]:
        """The chosen tolerances by parameter name, in user units (degrees for angles)."""
        return self.in_user_units(self.allocation.tolerances)

    def in_user_units(self, tolerances: np.ndarray) -> dict[str, float]:
        """A tolerance set (F,) in API units, by parameter name in user units (degrees for angles)."""
        return {
            factor.parameter: float(np.degrees(value) if factor.is_angle else value)
            for factor, value in zip(self.factors, tolerances, strict=True)
        }

    @property
    def tolerance_units(self) -> dict[str, str]:
        """The user unit of each factor's tolerance: ``"deg"`` for angles, the robot's length unit otherwise."""
        return {factor.parameter: ("deg" if factor.is_angle else self.length_unit) for factor in self.factors}

    def _summary_lines(self) -> list[str]:
        allocation = self.allocation
        target = allocation.target
        lines = [
            f"OptimizationResult: {'feasible' if self.feasible else 'infeasible'}, cost {allocation.cost:.4g} "
            f"({allocation.method}, {allocation.evaluated} sets evaluated); target {target.kind} = "
            f"{target.value:g} ({target.aggregate} over {len(self.pose_names)} poses)"
        ]
        units = self.tolerance_units
        for factor, (parameter, value) in zip(self.factors, self.user_tolerances.items(), strict=True):
            lines.append(f"  {factor.name}: {value:.4g} {units[parameter]}")
        lines.append(
            f"  {allocation.response} S/N (first order) {allocation.sn_db:.4g} dB, RMS error "
            f"{allocation.rms_error:.4g} {allocation.unit}"
        )
        if self.confirmation is not None:
            lines.append(
                f"  Monte Carlo: {self.confirmation.sn_db:.4g} dB ({self.confirmation.samples} samples per pose)"
            )
        if self.yield_allocation is not None:
            lines.append(f"  first-order yield {100 * self.yield_allocation.first_order_yield:.3f} %")
        if self.ranking is not None:
            lines.append(f"  Sobol against ANOVA ranking: Kendall tau {self.ranking.tau:.3g}")
        lines.append("  .allocation (.pareto), .confirmation, .sobol; to_frame() per factor")
        return lines

    def to_frame(self) -> Any:
        """One row per factor: ``factor`` (display name), ``parameter``, ``tolerance`` and ``widening_limit`` (in
        the row's ``unit``: degrees for angles, the robot's length unit), ``contribution`` (fraction of the
        limiting or pooled mean square), ``widenable`` (bool) and, with Sobol indices, ``sobol_total``."""
        allocation = self.allocation
        units = self.tolerance_units
        columns: dict[str, Any] = {
            "factor": [factor.name for factor in self.factors],
            "parameter": [factor.parameter for factor in self.factors],
            "tolerance": list(self.user_tolerances.values()),
            "widening_limit": list(self.in_user_units(allocation.widening_limits).values()),
            "unit": [units[factor.parameter] for factor in self.factors],
            "contribution": allocation.contribution,
            "widenable": [factor.parameter in allocation.widenable for factor in self.factors],
        }
        if self.sobol is not None:
            columns["sobol_total"] = self.sobol.total_mean
        return frame_from_columns("OptimizationResult.to_frame", columns, {"contribution": "fraction"})


def confirm_by_montecarlo(
    robot,
    poses: NominalPoses,
    parameters: Sequence[str],
    tolerances: np.ndarray,
    target: Target,
    settings: OptimizationSettings,
    progress: Callable[[int, int], None] | None = None,
    executor: concurrent.futures.Executor | None = None,
    memory_bytes: int = DEFAULT_MEMORY_BYTES,
) -> MonteCarloConfirmation:
    """Monte Carlo S/N at ``tolerances`` (F,), aggregated over poses as ``target`` says."""
    estimate = montecarlo_estimate(
        robot,
        ToleranceCases(tuple(parameters), np.asarray(tolerances, dtype=float)[np.newaxis, :]),
        poses,
        samples=settings.confirmation_samples,
        distribution=settings.distribution,
        k=settings.k,
        seed=settings.confirmation_seed,
        response=settings.response,
        orientation_metric=settings.orientation_metric,
        memory_bytes=memory_bytes,
        progress=progress,
        executor=executor,
    )
    mean_square = float(aggregate_mean_square(estimate.mean_square[0], target.aggregate))
    return MonteCarloConfirmation(
        sn_db=float(sn_from_mean_square(mean_square)),
        rms_error=math.sqrt(mean_square),
        pose_sn_db=np.asarray(estimate.sn[0], dtype=float),
        pose_sn_low=np.asarray(estimate.sn_low[0], dtype=float),
        pose_sn_high=np.asarray(estimate.sn_high[0], dtype=float),
        samples=int(estimate.samples),
        evaluations=int(estimate.evaluations),
        seed=int(estimate.seed),
        meets_target=bool(mean_square <= target.max_mean_square),
    )


class _SearchSettings(TypedDict):
    """The allocation search's keywords of :func:`allocate` and :func:`allocate_for_yield`."""

    method: str
    max_combinations: int
    starts: int
    pareto_points: int
    seed: int


class _PropagationSettings(TypedDict):
    """The first-order propagation's keywords of :func:`first_order_yields` and :func:`confirm_yield`."""

    response: str
    orientation_metric: str
    distribution: str
    k: float


def taguchi_anova_importance(
    robot,
    poses: NominalPoses,
    inner: InnerDesign,
    noise: NoisePlan | None,
    aggregate: TargetAggregate,
    settings: OptimizationSettings,
    executor: concurrent.futures.Executor | None = None,
    memory_bytes: int = DEFAULT_MEMORY_BYTES,
) -> np.ndarray:
    """Main-effect SS (F,) of the ANOVA of the Taguchi S/N of ``inner`` x ``noise`` (aggregated over poses)."""
    estimate = taguchi_estimate(
        robot,
        inner,
        poses,
        noise=noise,
        response=settings.response,
        orientation_metric=settings.orientation_metric,
        memory_bytes=memory_bytes,
        executor=executor,
    )
    mean_square = aggregate_mean_square(estimate.mean_square, aggregate)
    names = tuple(inner.parameters)
    table = anova(inner.levels, sn_from_mean_square(mean_square), names)
    return anova_importance(table, names)


def optimize_tolerances(
    robot,
    poses: NominalPoses,
    factors: Sequence[ToleranceFactor],
    costs: Sequence[FactorCost],
    target: Target,
    settings: OptimizationSettings | None = None,
    *,
    inner: InnerDesign | None = None,
    noise: NoisePlan | None = None,
    progress: Callable[[int, int], None] | None = None,
    yield_target: YieldTarget | None = None,
    executor: concurrent.futures.Executor | None = None,
    anova_importance: np.ndarray | None = None,
    memory_bytes: int = DEFAULT_MEMORY_BYTES,
) -> OptimizationResult:
    """Allocate the cheapest tolerances meeting ``target``; confirm by Monte Carlo; cross-check by Sobol.

    Parameters
    ----------
    robot : Robot
    poses : NominalPoses
        P nominal poses.
    factors : sequence of ToleranceFactor, length F
    costs : sequence of FactorCost, length F
        One per factor, same order (API units).
    target : Target
    settings : OptimizationSettings, optional
    inner, noise : InnerDesign, NoisePlan, optional
        The study's Taguchi experiment; with ``inner`` (and Sobol enabled) the result ranks the factors by both
        methods and compares the rankings (unused when ``anova_importance`` is given).
    progress : callable, optional
        ``progress(done, total)`` of the Monte Carlo confirmation.
    yield_target : YieldTarget, optional
        Allocate for a first-order yield instead (``target`` is then unused): see
        :mod:`robotol.optimize.yield_target`; the Monte Carlo confirmation also counts the yield.
    executor : concurrent.futures.Executor, optional
        Runs the Monte Carlo, Taguchi and Sobol tasks (:mod:`robotol.evaluate.engine`); same results as serial.
    anova_importance : ndarray (F,), optional
        The main-effect SS of the factors in the caller's ANOVA of the Taguchi S/N, aggregated over poses as the
        target (:func:`robotol.analysis.sensitivity.anova_importance`): ranked against the Sobol indices instead
        of running the Taguchi estimate and the ANOVA again.
    memory_bytes : int
        Working-memory budget of every kinematics evaluation and of a chunk of the exhaustive grid.
    """
    settings = settings or OptimizationSettings()
    factors = tuple(factors)
    parameters = tuple(factor.parameter for factor in factors)
    if tuple(cost.name for cost in costs) != parameters:
        raise RobotolError(f"cost models {[cost.name for cost in costs]} do not match the factors {list(parameters)}")
    model = mean_square_model(
        robot,
        poses,
        parameters,
        response=settings.response,
        orientation_metric=settings.orientation_metric,
        distribution=settings.distribution,
        k=settings.k,
    )
    search: _SearchSettings = {
        "method": settings.method,
        "max_combinations": settings.max_combinations,
        "starts": settings.starts,
        "pareto_points": settings.pareto_points,
        "seed": settings.seed,
    }
    yield_allocation = yield_confirmation = None
    if anova_importance is not None and np.shape(anova_importance) != (len(parameters),):
        raise RobotolError(f"anova_importance has shape {np.shape(anova_importance)}; expected ({len(parameters)},)")
    if yield_target is None:
        allocation = allocate(model, costs, target, **search, executor=executor, memory_bytes=memory_bytes)
    else:
        propagation: _PropagationSettings = {
            "response": settings.response,
            "orientation_metric": settings.orientation_metric,
            "distribution": settings.distribution,
            "k": settings.k,
        }
        yield_allocation = allocate_for_yield(
            model,
            costs,
            yield_target,
            first_order_yields(robot, poses, parameters, yield_target.limit, **propagation),
            **search,
            memory_bytes=memory_bytes,
        )
        allocation = yield_allocation.allocation
        target = allocation.target
    confirmation = None
    if settings.confirmation_samples > 0:
        confirmation = confirm_by_montecarlo(
            robot,
            poses,
            parameters,
            allocation.tolerances,
            target,
            settings,
            progress=progress,
            executor=executor,
            memory_bytes=memory_bytes,
        )
        if yield_target is not None:
            yield_confirmation = confirm_yield(
                robot,
                poses,
                parameters,
                allocation.tolerances,
                yield_target,
                samples=settings.confirmation_samples,
                seed=settings.confirmation_seed,
                executor=executor,
                memory_bytes=memory_bytes,
                **propagation,
            )
    sobol = ranking = None
    if settings.sobol_samples > 0:
        sobol = sobol_indices(
            robot,
            poses,
            parameters,
            allocation.tolerances,
            response=settings.response,
            orientation_metric=settings.orientation_metric,
            distribution=settings.distribution,
            k=settings.k,
            samples=settings.sobol_samples,
            seed=settings.sobol_seed,
            memory_bytes=memory_bytes,
            executor=executor,
        )
        importance = None if anova_importance is None else np.asarray(anova_importance, dtype=float)
        if importance is None and inner is not None:
            if tuple(inner.parameters) != parameters:
                raise RobotolError(f"inner design factors {list(inner.parameters)} differ from {list(parameters)}")
            importance = taguchi_anova_importance(
                robot, poses, inner, noise, target.aggregate, settings, executor=executor, memory_bytes=memory_bytes
            )
        if importance is not None:
            ranking = rank_agreement(parameters, sobol.total_mean, importance)
    return OptimizationResult(
        factors=factors,
        pose_names=tuple(poses.names),
        length_unit=robot.length_unit,
        model=model,
        allocation=allocation,
        confirmation=confirmation,
        sobol=sobol,
        ranking=ranking,
        settings=settings,
        yield_allocation=yield_allocation,
        yield_confirmation=yield_confirmation,
    )
