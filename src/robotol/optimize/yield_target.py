"""Allocation for a yield target: the cheapest tolerances whose first-order yield meets ``min_yield``.

The constraint is the first-order yield per pose (:mod:`robotol.evaluate.analytic_yield`): the error vector at
pose p is Gaussian with covariance ``S_p(t) = sum_i m t_i^2 J_pi J_pi^T``, and P(|e_p| <= limit) is its exact
quadratic-form probability. Two readings of "meets":

- ``"worst-pose"``: every spec pose on its own, min_p P(|e_p| <= limit) >= min_yield;
- ``"every-pose"``: all spec poses at once, bounded from below by 1 - sum_p P(|e_p| > limit) >= min_yield
  (Bonferroni: conservative, since the robot is the same at every pose).

Search. The yield falls as any tolerance widens (a larger covariance in the Loewner order), so the feasible set is
closed downwards, like an RMS ceiling's. The search walks the first-order RMS ceilings: for a ceiling r the
mean-square allocation (:func:`robotol.optimize.allocation.allocate`, worst pose) gives the cheapest set with RMS
error <= r at every pose; a bisection on log r finds the loosest ceiling whose set meets the yield target, and
the cheapest set that met it is the answer. This is the cheapest set on the mean-square optimal path, not over
every set of equal yield (the yield depends on the covariance's shape as well as its trace); the output says so.

Confirmation: a Monte Carlo run with the limit (:func:`robotol.evaluate.montecarlo.montecarlo_estimate`), its
yield with a Clopper-Pearson interval; ``"confirmed"`` (the interval lies at or above the target),
``"consistent"`` (it contains the target) or ``"missed"`` (it lies below).

Public names: ``YieldTarget``, ``YieldAllocation``, ``YieldConfirmation``, ``first_order_yields``,
``allocate_for_yield``, ``confirm_yield``, ``YIELD_READINGS``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from robotol.design.factors import ToleranceCases, parameter_flat_indices
from robotol.display import Displayed, frame_from_columns, freeze_arrays
from robotol.errors import RobotolError
from robotol.evaluate.analytic import response_jacobian
from robotol.evaluate.analytic_yield import quadratic_form_out_of_spec
from robotol.evaluate.budget import DEFAULT_MEMORY_BYTES
from robotol.evaluate.distributions import second_moment
from robotol.evaluate.montecarlo import montecarlo_estimate
from robotol.evaluate.poses import NominalPoses
from robotol.evaluate.responses import check_response
from robotol.optimize.allocation import Allocation, allocate, search_range
from robotol.optimize.model import MeanSquareModel, Target
from robotol.options import YIELD_READINGS as YIELD_READINGS
from robotol.options import YieldReading as YieldReading
from robotol.options import checked_choice

BISECTION_STEPS = 40


@dataclass(frozen=True, eq=False)
class YieldTarget:
    """A yield goal against an upper limit on the error.

    Attributes
    ----------
    min_yield : float
        In (0, 1).
    limit : float
        The upper limit on the error, response unit.
    spec_poses : ndarray (P,) bool
        Where it applies.
    reading : {"worst-pose", "every-pose"}
    shown_limit, shown_unit : float, str
        The limit as the spec writes it (for messages).
    """

    min_yield: float
    limit: float
    spec_poses: np.ndarray
    reading: str = "worst-pose"
    shown_limit: float = math.nan
    shown_unit: str = ""

    def __post_init__(self) -> None:
        if not 0.0 < float(self.min_yield) < 1.0:
            raise RobotolError(f"min_yield must be in (0, 1); got {self.min_yield!r}")
        if not (math.isfinite(self.limit) and self.limit > 0.0):
            raise RobotolError(f"the yield limit must be finite and > 0; got {self.limit!r}")
        checked_choice("yield reading", self.reading, YIELD_READINGS)
        freeze_arrays(self)

    def criterion(self, out_of_spec: np.ndarray) -> np.ndarray:
        """The first-order yield the target is judged on, from per-pose out-of-spec probabilities (..., P)."""
        spec = out_of_spec[..., self.spec_poses]
        if self.reading == "worst-pose":
            return 1.0 - np.max(spec, axis=-1)
        return 1.0 - np.sum(spec, axis=-1)


def first_order_yields(
    robot,
    poses: NominalPoses,
    parameters: tuple[str, ...],
    limit: float,
    *,
    response: str,
    orientation_metric: str,
    distribution: str,
    k: float,
):
    """The first-order model: a function of tolerance sets (..., F), API units, giving the per-pose out-of-spec
    probabilities (..., P). The Jacobians are computed once, here."""
    response, metric = check_response(response, orientation_metric)
    indices = parameter_flat_indices(robot, parameters)
    jacobian = response_jacobian(robot, poses, response, metric)[..., indices]  # (P, 3, F)
    moment = second_moment(distribution, k)

    def out_of_spec(tolerances: np.ndarray) -> np.ndarray:
        variances = moment * np.square(np.asarray(tolerances, dtype=float))  # (..., F)
        covariance = np.einsum("pif,...f,pjf->...pij", jacobian, variances, jacobian)
        return quadratic_form_out_of_spec(covariance, limit)

    return out_of_spec


@dataclass(frozen=True, eq=False, repr=False)
class YieldAllocation(Displayed):
    """The result of :func:`allocate_for_yield`.

    Attributes
    ----------
    target : YieldTarget
    allocation : Allocation
        The mean-square allocation at the chosen RMS ceiling (its tolerances are the answer).
    feasible : bool
        Whether any searched set meets the target (the tightest allowed set is the last resort).
    first_order_yield : float
        The criterion at the answer (the worst pose's yield, or the every-pose lower bound).
    pose_yield : ndarray (P,)
        First-order yield per pose at the answer.
    best_yield : float
        The criterion with every tolerance at its tightest.
    rms_ceiling : float
        The RMS ceiling whose allocation is the answer, response unit.
    allocations : int
        Mean-square allocations solved by the search.
    """

    target: YieldTarget
    allocation: Allocation
    feasible: bool
    first_order_yield: float
    pose_yield: np.ndarray
    best_yield: float
    rms_ceiling: float
    allocations: int

    def __post_init__(self) -> None:
        freeze_arrays(self)

    def _summary_lines(self) -> list[str]:
        target = self.target
        verdict = "meets" if self.feasible else "cannot meet"
        return [
            f"YieldAllocation: {verdict} yield >= {100 * target.min_yield:g} % within {target.limit:g} "
            f"({target.reading}) at cost {self.allocation.cost:.4g}",
            f"  first-order yield {100 * self.first_order_yield:.3f} % (best achievable {100 * self.best_yield:.3f} "
            f"%), RMS ceiling {self.rms_ceiling:.4g} {self.allocation.unit}, {self.allocations} allocations solved",
            "  .allocation for the tolerances; to_frame() per pose",
        ]

    def to_frame(self) -> Any:
        """One row per pose: ``pose_index`` (0-based), ``spec_pose`` (bool: the target applies there),
        ``first_order_yield`` (fraction)."""
        return frame_from_columns(
            "YieldAllocation.to_frame",
            {
                "pose_index": np.arange(self.pose_yield.shape[0]),
                "spec_pose": self.target.spec_poses,
                "first_order_yield": self.pose_yield,
            },
            {"first_order_yield": "fraction"},
        )


def allocate_for_yield(
    model: MeanSquareModel,
    costs,
    target: YieldTarget,
    yields,
    *,
    method: str = "auto",
    max_combinations: int,
    starts: int,
    pareto_points: int,
    seed: int,
    memory_bytes: int = DEFAULT_MEMORY_BYTES,
) -> YieldAllocation:
    """The cheapest tolerances (on the mean-square optimal path) whose first-order yield meets ``target``.

    ``yields(tolerances (F,)) -> out-of-spec probabilities (P,)`` evaluates the first-order model.
    """
    costs = tuple(costs)

    def solve(ceiling: float) -> Allocation:
        return allocate(
            model,
            costs,
            Target("max_rms_error", ceiling, "worst"),
            method=method,
            max_combinations=max_combinations,
            starts=starts,
            pareto_points=pareto_points,
            seed=seed,
            memory_bytes=memory_bytes,
        )

    _, tightest, loosest = search_range(method, costs, max_combinations)
    best = float(target.criterion(yields(tightest)))
    low = math.sqrt(float(np.max(model.mean_square(tightest))))
    high = math.sqrt(float(np.max(model.mean_square(loosest))))
    solved = 0
    chosen: tuple[Allocation, float, float] | None = None
    if float(target.criterion(yields(loosest))) >= target.min_yield:
        allocation = solve(high * (1.0 + 1e-9))
        solved += 1
        value = float(target.criterion(yields(np.asarray(allocation.tolerances))))
        if value >= target.min_yield:
            chosen = (allocation, high, value)
    if chosen is None and best >= target.min_yield:
        low_log, high_log = math.log(low * (1.0 + 1e-9)), math.log(high)
        for _ in range(BISECTION_STEPS):
            middle = 0.5 * (low_log + high_log)
            allocation = solve(math.exp(middle))
            solved += 1
            value = float(target.criterion(yields(np.asarray(allocation.tolerances))))
            if allocation.feasible and value >= target.min_yield:
                if chosen is None or allocation.cost < chosen[0].cost:
                    chosen = (allocation, math.exp(middle), value)
                low_log = middle
            else:
                high_log = middle
            if high_log - low_log < 1e-6:
                break
        if chosen is None:
            allocation = solve(low * (1.0 + 1e-9))
            solved += 1
            value = float(target.criterion(yields(np.asarray(allocation.tolerances))))
            chosen = (allocation, low, value)
    feasible = chosen is not None and chosen[2] >= target.min_yield
    if chosen is None:
        allocation = solve(low * (1.0 + 1e-9))
        solved += 1
        chosen = (allocation, low, float(target.criterion(yields(np.asarray(allocation.tolerances)))))
    allocation, ceiling, value = chosen
    pose_yield = 1.0 - yields(np.asarray(allocation.tolerances))
    return YieldAllocation(
        target=target,
        allocation=allocation,
        feasible=bool(feasible),
        first_order_yield=value,
        pose_yield=pose_yield,
        best_yield=best,
        rms_ceiling=ceiling,
        allocations=solved,
    )


@dataclass(frozen=True, eq=False, repr=False)
class YieldConfirmation(Displayed):
    """The Monte Carlo yield at the chosen tolerances.

    Attributes
    ----------
    yield_fraction, yield_low, yield_high : float
        The judged yield (the worst spec pose's, or every spec pose at once) and its Clopper-Pearson interval.
    pose_yield : ndarray (P,)
    every_pose_yield : float
        Robots within the limit at all spec poses at once.
    samples : int
    confidence : float
    status : {"confirmed", "consistent", "missed"}
        The interval lies at or above the target, contains it, or lies below it.
    """

    yield_fraction: float
    yield_low: float
    yield_high: float
    pose_yield: np.ndarray
    every_pose_yield: float
    samples: int
    confidence: float
    status: str

    def __post_init__(self) -> None:
        freeze_arrays(self)

    def _summary_lines(self) -> list[str]:
        return [
            f"YieldConfirmation ({self.status}): Monte Carlo yield {100 * self.yield_fraction:.3f} %, "
            f"{self.confidence:.0%} interval {100 * self.yield_low:.3f} .. {100 * self.yield_high:.3f} % "
            f"({self.samples} robots)",
            f"  within the limit at every spec pose at once: {100 * self.every_pose_yield:.3f} %",
        ]

    def to_frame(self) -> Any:
        """One row per pose: ``pose_index`` (0-based), ``yield`` (fraction of the robots within the limit)."""
        return frame_from_columns(
            "YieldConfirmation.to_frame",
            {"pose_index": np.arange(self.pose_yield.shape[0]), "yield": self.pose_yield},
            {"yield": "fraction"},
        )


def confirm_yield(
    robot,
    poses: NominalPoses,
    parameters: tuple[str, ...],
    tolerances: np.ndarray,
    target: YieldTarget,
    *,
    samples: int,
    seed: int,
    response: str,
    orientation_metric: str,
    distribution: str,
    k: float,
    progress=None,
    executor=None,
    memory_bytes: int = DEFAULT_MEMORY_BYTES,
) -> YieldConfirmation:
    """Monte Carlo yield at ``tolerances`` (F,), judged as ``target`` reads it."""
    estimate = montecarlo_estimate(
        robot,
        ToleranceCases(tuple(parameters), np.asarray(tolerances, dtype=float)[np.newaxis, :]),
        poses,
        samples=samples,
        distribution=distribution,
        k=k,
        seed=seed,
        response=response,
        orientation_metric=orientation_metric,
        limit=target.limit,
        spec_poses=target.spec_poses,
        memory_bytes=memory_bytes,
        progress=progress,
        executor=executor,
    )
    population = estimate.population
    assert population is not None  # a Monte Carlo run given a limit counts its population
    if target.reading == "worst-pose":
        spec = np.flatnonzero(target.spec_poses)
        worst = spec[int(np.argmin(population.yield_pose[0, spec]))]
        value = float(population.yield_pose[0, worst])
        low, high = float(population.yield_pose_low[0, worst]), float(population.yield_pose_high[0, worst])
    else:
        value = float(population.yield_all[0])
        low, high = float(population.yield_all_low[0]), float(population.yield_all_high[0])
    status = "confirmed" if low >= target.min_yield else "missed" if high < target.min_yield else "consistent"
    return YieldConfirmation(
        yield_fraction=value,
        yield_low=low,
        yield_high=high,
        pose_yield=np.asarray(population.yield_pose[0]),
        every_pose_yield=float(population.yield_all[0]),
        samples=int(samples),
        confidence=float(population.confidence),
        status=status,
    )
