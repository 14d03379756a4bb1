"""Tolerance allocation: the cheapest tolerance set whose first-order error meets a target.

Two searches over a :class:`~robotol.optimize.model.MeanSquareModel`:

- ``"exhaustive"``: every combination of the factors' discrete grades, evaluated in chunks of one matrix product
  each (``t^2 @ coefficients.T``); exact on the grid. Ties in cost go to the larger S/N, then the first in grid
  order (first factor slowest, tightest grade first).
- ``"continuous"``: SLSQP on ``x = log t`` inside the bounds, with the constraints in mean-square form
  ``1 - c_r . t^2 / ms_max >= 0`` (one row per pose for ``"worst"``). With reciprocal or exponential costs the
  problem is convex in ``u = t^2`` (convex costs, linear constraints), so the optimum is unique; several starts
  (one feasible by construction, one at the lower bounds, the others seeded at random) guard the solver anyway.
- ``"auto"``: exhaustive when every factor has grades and the grid has at most ``max_combinations`` sets,
  continuous otherwise.

The result reports the Pareto front of cost against aggregate S/N (the non-dominated grid points, or a sweep of
targets between the loosest and the tightest design), which tolerances can be widened to their loosest grade or
bound without losing feasibility, the limit each factor could be widened to alone, and the limiting pose.

Public names: ``allocate``, ``Allocation``, ``ParetoFront``, ``METHODS``, ``DEFAULT_MAX_COMBINATIONS``.
"""

from __future__ import annotations

import concurrent.futures
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from robotol.display import Displayed, frame_from_columns, freeze_arrays, readonly
from robotol.errors import DesignError, RobotolError
from robotol.evaluate.budget import DEFAULT_MEMORY_BYTES, rows_within
from robotol.evaluate.engine import run_tasks
from robotol.evaluate.sn import sn_from_mean_square
from robotol.kinematics.robot import parameter_is_angle
from robotol.optimize.costs import ExponentialCost, FactorCost, GradeTable, ReciprocalCost
from robotol.optimize.model import MeanSquareModel, Target
from robotol.options import ALLOCATION_METHODS, checked_choice

METHODS = ALLOCATION_METHODS
DEFAULT_MAX_COMBINATIONS = 100_000
HARD_MAX_COMBINATIONS = 10_000_000
_CHUNK = 65_536
# The tightest design may exceed the ceiling by this relative amount and still count as meeting it (round-off).
_FEASIBILITY_RTOL = 1e-12


@dataclass(frozen=True, repr=False)
class ParetoFront(Displayed):
    """Non-dominated designs: no other design is at most as costly with at least the S/N (one strictly).

    Attributes
    ----------
    cost : np.ndarray (K,)
        Increasing.
    sn_db : np.ndarray (K,)
        Aggregate S/N of each design, increasing with cost.
    tolerances : np.ndarray (K, F)
        The designs, API units.
    """

    cost: np.ndarray
    sn_db: np.ndarray
    tolerances: np.ndarray

    @property
    def points(self) -> int:
        """Number of designs K on the front."""
        return int(self.cost.shape[0])

    def __post_init__(self) -> None:
        freeze_arrays(self)

    def _summary_lines(self) -> list[str]:
        if self.points == 0:
            return ["ParetoFront: no designs"]
        return [
            f"ParetoFront: {self.points} designs from cost {self.cost[0]:.4g} ({self.sn_db[0]:.4g} dB) to "
            f"{self.cost[-1]:.4g} ({self.sn_db[-1]:.4g} dB)",
            "  .cost, .sn_db (K,), .tolerances (K, F); to_frame() for a table",
        ]

    def to_frame(self) -> Any:
        """One row per design, cheapest first: ``cost``, ``sn`` (dB), ``tolerance1`` ... ``toleranceF`` (the
        factors in the allocation's order, radians or the length unit)."""
        columns: dict[str, Any] = {"cost": self.cost, "sn": self.sn_db}
        for index in range(self.tolerances.shape[1] if self.tolerances.ndim == 2 else 0):
            columns[f"tolerance{index + 1}"] = self.tolerances[:, index]
        return frame_from_columns("ParetoFront.to_frame", columns, {"sn": "dB"})


@dataclass(frozen=True, repr=False)
class Allocation(Displayed):
    """The cheapest tolerance set meeting a target (or, if none does, the tightest one and ``feasible=False``).

    Attributes
    ----------
    parameters : tuple of str
        The F factors, in order.
    tolerances : np.ndarray (F,)
        The chosen tolerances, API units (radians / length unit).
    cost : float
        Total cost of ``tolerances``.
    feasible : bool
        Whether the target is met (by the first-order model).
    method : {"exhaustive", "continuous"}
        The search that produced the result.
    target : Target
    response, unit : str
        The response (``"position"``/``"orientation"``) and the unit of its error.
    pose_mean_square : np.ndarray (P,)
        First-order mean square error per pose at ``tolerances``.
    mean_square : float
        Aggregate of ``pose_mean_square`` (largest or mean, per ``target.aggregate``).
    sn_db, rms_error : float
        ``-10 log10(mean_square)`` dB and ``sqrt(mean_square)``.
    pose_sn_db : np.ndarray (P,)
    margin_db : np.ndarray (P,)
        ``pose_sn_db - target.sn_db`` (negative: that pose misses the target).
    limiting_pose : int
        0-based pose with the largest mean square (the binding one for ``"worst"``).
    constraint_active : bool
        Whether the target binds (the aggregate is within 1e-6 relative of the ceiling, or on the grid, no
        cheaper grade change stays feasible).
    best_sn_db : float
        The best aggregate S/N achievable (every factor at its tightest grade or lower bound).
    widening_limits : np.ndarray (F,)
        Largest tolerance each factor could take alone, the others fixed, with the target still met (API units);
        ``inf`` for a factor with no first-order effect, ``nan`` when infeasible.
    widenable : tuple of str
        Factors whose loosest allowed tolerance (largest grade, or upper bound) is within their widening limit:
        they can be set to it at no loss of feasibility (the paper's saving on insignificant factors). Factors with
        no first-order effect are not among them (see ``no_effect``).
    no_effect : tuple of str
        Factors with no first-order effect at any pose: their tolerance does not matter, which is no advice to
        widen them (their widening limit is ``inf``).
    contribution : np.ndarray (F,)
        Share of the limiting pose's mean square (for ``"worst"``) or of the pooled mean square (``"pooled"``), per
        factor.
    pareto : ParetoFront
    evaluated : int
        Tolerance sets evaluated (grid size, or the solver's function evaluations).
    converged : bool
        False when no start of the continuous solver converged to the chosen design: it meets the target but is
        not shown to be the cheapest (never reported as the optimum; ``robotol optimize`` refuses it). Always True
        for the exhaustive search.
    solver_message : str
        The solver's own words on its best start when it did not converge, else ``""``.
    """

    parameters: tuple[str, ...]
    tolerances: np.ndarray
    cost: float
    feasible: bool
    method: str
    target: Target
    response: str
    unit: str
    pose_mean_square: np.ndarray
    mean_square: float
    sn_db: float
    rms_error: float
    pose_sn_db: np.ndarray
    margin_db: np.ndarray
    limiting_pose: int
    constraint_active: bool
    best_sn_db: float
    widening_limits: np.ndarray
    widenable: tuple[str, ...]
    contribution: np.ndarray
    pareto: ParetoFront
    evaluated: int
    converged: bool = True
    solver_message: str = ""
    no_effect: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        freeze_arrays(self)

    def _summary_lines(self) -> list[str]:
        verdict = "meets" if self.feasible else "cannot meet"
        lines = [
            f"Allocation ({self.method}): {verdict} {self.target.kind} = {self.target.value:g} "
            f"({self.target.aggregate} over {self.pose_sn_db.shape[0]} poses) at cost {self.cost:.4g}",
            f"  {self.response} S/N {self.sn_db:.4g} dB, RMS error {self.rms_error:.4g} {self.unit}; limiting pose "
            f"{self.limiting_pose + 1}; best achievable {self.best_sn_db:.4g} dB",
        ]
        for name, value, share in zip(self.parameters, self.tolerances, self.contribution, strict=True):
            lines.append(f"  {name}: {value:.4g} {self._tolerance_unit(name)} ({100 * share:.1f} % of the error)")
        if self.widenable:
            lines.append(f"  widenable at no loss: {', '.join(self.widenable)}")
        if not self.converged:
            lines.append(f"  not converged: {self.solver_message}")
        return lines

    def _tolerance_unit(self, parameter: str) -> str:
        # A position error is in the robot's length unit; an orientation allocation does not record that unit.
        if parameter_is_angle(parameter):
            return "rad"
        return self.unit if self.response == "position" else "length unit"

    def to_frame(self) -> Any:
        """One row per factor: ``parameter``, ``tolerance`` and ``widening_limit`` (in the row's ``unit``:
        radians or the length unit), ``contribution`` (fraction of the limiting or pooled mean square),
        ``widenable``, ``no_effect`` (bools)."""
        return frame_from_columns(
            "Allocation.to_frame",
            {
                "parameter": self.parameters,
                "tolerance": self.tolerances,
                "widening_limit": self.widening_limits,
                "unit": [self._tolerance_unit(name) for name in self.parameters],
                "contribution": self.contribution,
                "widenable": [name in self.widenable for name in self.parameters],
                "no_effect": [name in self.no_effect for name in self.parameters],
            },
            {"contribution": "fraction"},
        )


def _total_cost(costs: Sequence[FactorCost], tolerances: np.ndarray) -> np.ndarray:
    """Total cost (...) of tolerance sets (..., F) for continuous models."""
    return sum(
        (np.asarray(cost.model.cost(tolerances[..., index])) for index, cost in enumerate(costs)),
        np.zeros(tolerances.shape[:-1]),
    )


def _bounds(cost: FactorCost) -> tuple[float, float]:
    """The bounds of a factor searched continuously (the continuous search is chosen only when all have them)."""
    assert cost.bounds is not None
    return cost.bounds


def _continuous_model(cost: FactorCost) -> ReciprocalCost | ExponentialCost:
    """The cost model of a factor searched continuously (never a grade table, as for :func:`_bounds`)."""
    assert not isinstance(cost.model, GradeTable)
    return cost.model


def _pareto(cost: np.ndarray, sn_db: np.ndarray, tolerances: np.ndarray) -> ParetoFront:
    order = np.lexsort((-sn_db, cost))
    cost, sn_db, tolerances = cost[order], sn_db[order], tolerances[order]
    running_best = np.maximum.accumulate(sn_db)
    keep = np.ones(cost.shape[0], dtype=bool)
    # A later (costlier) design must improve the S/N by more than round-off to be non-dominated.
    keep[1:] = sn_db[1:] > running_best[:-1] + 1e-9
    return ParetoFront(cost=readonly(cost[keep]), sn_db=readonly(sn_db[keep]), tolerances=readonly(tolerances[keep]))


def _check_inputs(model: MeanSquareModel, costs: Sequence[FactorCost]) -> None:
    names = tuple(cost.name for cost in costs)
    if names != model.parameters:
        raise RobotolError(f"cost models are for {list(names)} but the model's factors are {list(model.parameters)}")


def _grid_size(costs: Sequence[FactorCost]) -> int:
    return math.prod(int(cost.grades.size) for cost in costs)


def search_range(method: str, costs: Sequence[FactorCost], max_combinations: int) -> tuple[str, np.ndarray, np.ndarray]:
    """The search ``allocate`` makes: its method, and the tightest and loosest allowed tolerances (F,), API units."""
    chosen = _choose_method(method, costs, max_combinations)
    if chosen == "exhaustive":
        return chosen, np.array([cost.grades[0] for cost in costs]), np.array([cost.grades[-1] for cost in costs])
    return chosen, np.array([_bounds(cost)[0] for cost in costs]), np.array([_bounds(cost)[1] for cost in costs])


def _choose_method(method: str, costs: Sequence[FactorCost], max_combinations: int) -> str:
    checked_choice("optimisation method", method, METHODS)
    no_grades = [cost.name for cost in costs if cost.grades.size == 0]
    not_continuous = [
        (cost.name, "a grade table" if not cost.model.continuous else "no bounds")
        for cost in costs
        if not cost.model.continuous or cost.bounds is None
    ]
    size = _grid_size(costs)
    if method == "exhaustive":
        if no_grades:
            raise DesignError(f"exhaustive search needs grades for every factor; {no_grades[0]} has none")
        if size > HARD_MAX_COMBINATIONS:
            raise DesignError(
                f"exhaustive search over {size} combinations exceeds the limit {HARD_MAX_COMBINATIONS}; "
                "use method 'continuous' or fewer grades"
            )
        return "exhaustive"
    if method == "continuous" or no_grades or size > max_combinations:
        if not_continuous:
            reason = "method 'continuous'" if method == "continuous" else f"a grid of {size} combinations"
            name, why = not_continuous[0]
            raise DesignError(f"{reason} needs a continuous cost model with bounds for every factor; {name} has {why}")
        return "continuous"
    return "exhaustive"


def _grid_chunk(model: MeanSquareModel, costs: Sequence[FactorCost], target: Target, start: int, stop: int):
    """One chunk of the exhaustive grid: its Pareto front, and its cheapest feasible set as (cost, sn, index)."""
    shape = tuple(int(cost.grades.size) for cost in costs)
    ceiling = target.max_mean_square * (1.0 + 1e-12)
    index = np.arange(start, stop)
    digits = np.unravel_index(index, shape)
    tolerances = np.column_stack([costs[f].grades[digits[f]] for f in range(len(costs))])
    cost = np.sum([factor.grade_costs[digits[f]] for f, factor in enumerate(costs)], axis=0)
    aggregate = model.aggregate_mean_square(tolerances, target.aggregate)
    sn_db = sn_from_mean_square(aggregate)
    front = _pareto(cost, sn_db, tolerances)
    entry = None
    feasible = aggregate <= ceiling
    if np.any(feasible):
        candidates = np.flatnonzero(feasible)
        order = np.lexsort((-sn_db[candidates], cost[candidates]))
        chosen = candidates[order[0]]
        entry = (float(cost[chosen]), float(sn_db[chosen]), int(index[chosen]))
    return (front.cost, front.sn_db, front.tolerances), entry


def _exhaustive(
    model: MeanSquareModel,
    costs: Sequence[FactorCost],
    target: Target,
    executor: concurrent.futures.Executor | None = None,
    memory_bytes: int = DEFAULT_MEMORY_BYTES,
):
    shape = tuple(int(cost.grades.size) for cost in costs)
    size = math.prod(shape)
    # A chunk's per-pose mean squares grow with the poses: the memory budget caps the combinations per chunk.
    chunk = min(_CHUNK, rows_within(memory_bytes, 8 * (2 * model.poses + 4 * len(costs) + 8)))
    tasks = [(model, costs, target, start, min(start + chunk, size)) for start in range(0, size, chunk)]
    fronts = []
    best = None  # (cost, sn, index); chunks merged in grid order, so ties go to the first, as in one pass

    def merge(index: int, result) -> None:
        nonlocal best
        front, entry = result
        fronts.append(front)
        if entry is not None and (best is None or (entry[0], -entry[1]) < (best[0], -best[1])):
            best = entry

    run_tasks(_grid_chunk, tasks, merge, executor=executor)
    front = _pareto(
        np.concatenate([item[0] for item in fronts]),
        np.concatenate([item[1] for item in fronts]),
        np.concatenate([item[2] for item in fronts]),
    )
    tightest = np.array([cost.grades[0] for cost in costs])
    if best is None:
        return tightest, False, front, size
    digits = np.unravel_index(best[2], shape)
    chosen = np.array([costs[f].grades[digits[f]] for f in range(len(costs))])
    return chosen, True, front, size


@dataclass(frozen=True)
class _Solution:
    """The continuous solver's design for one ceiling (API units), whether it converged, and why not."""

    tolerances: np.ndarray
    converged: bool
    message: str


class _Continuous:
    """SLSQP on log-tolerances for one target ceiling."""

    def __init__(self, model: MeanSquareModel, costs: Sequence[FactorCost], aggregate: str):
        self.costs = costs
        self.rows = model.rows(aggregate)
        self.lower = np.array([_bounds(cost)[0] for cost in costs])
        self.upper = np.array([_bounds(cost)[1] for cost in costs])
        self.scale = float(_total_cost(costs, self.lower))  # objective of order one
        self.evaluations = 0

    def objective(self, x: np.ndarray) -> float:
        self.evaluations += 1
        return float(_total_cost(self.costs, np.exp(x))) / self.scale

    def gradient(self, x: np.ndarray) -> np.ndarray:
        t = np.exp(x)
        return (
            np.array([_continuous_model(cost).log_derivative(t[i]) for i, cost in enumerate(self.costs)]) / self.scale
        )

    def feasible_start(self, ceiling: float) -> np.ndarray:
        """The upper bounds shrunk uniformly until feasible (clipped at the lower bounds)."""
        worst = float(np.max(self.rows @ self.upper**2))
        shrink = 1.0 if worst <= ceiling else math.sqrt(ceiling / worst)
        return np.log(np.clip(self.upper * shrink, self.lower, self.upper))

    def solve(self, ceiling: float, starts: Sequence[np.ndarray]) -> _Solution | None:
        """The cheapest repaired design over the starts (None if none is feasible), and whether it converged.

        It converged when a start the solver reports as successful reaches its cost (to 1e-9 relative): a start
        that stopped early (non-finite values, iteration limit) may still be the cheapest found, but is no proof
        of the optimum.
        """
        from scipy.optimize import minimize  # imported here: scipy.optimize takes about 0.4 s to import

        rows = self.rows / ceiling
        constraint = {
            "type": "ineq",
            "fun": lambda x: 1.0 - rows @ np.exp(2.0 * x),
            "jac": lambda x: -2.0 * rows * np.exp(2.0 * x)[np.newaxis, :],
        }
        bounds = list(zip(np.log(self.lower), np.log(self.upper), strict=True))
        found: list[tuple[float, np.ndarray, bool, str]] = []
        for start in starts:
            outcome = minimize(
                self.objective,
                np.clip(start, np.log(self.lower), np.log(self.upper)),
                jac=self.gradient,
                method="SLSQP",
                bounds=bounds,
                constraints=[constraint],
                options={"maxiter": 500, "ftol": 1e-13},
            )
            t = self._repair(np.exp(outcome.x), ceiling)
            if t is None:
                continue
            found.append((float(_total_cost(self.costs, t)), t, bool(outcome.success), str(outcome.message)))
        if not found:
            return None
        value, t, _, message = min(found, key=lambda item: item[0])
        converged = any(success and cost <= value + 1e-9 * abs(value) for cost, _, success, _ in found)
        return _Solution(t, converged, "" if converged else message)

    def _repair(self, t: np.ndarray, ceiling: float) -> np.ndarray | None:
        """Clip into the bounds and remove a round-off excess over the ceiling; None if truly infeasible."""
        # Accept a hair below the ceiling so that any order of summation finds the design feasible, and shrink
        # towards a little below that: a factor aimed exactly at the goal can round to 1 and leave the design a few
        # ulps above it, which would reject a solver's optimum sitting on the constraint.
        goal = ceiling * (1.0 - 1e-12)
        aim = ceiling * (1.0 - 4e-12)
        t = np.clip(t, self.lower, self.upper)
        worst = float(np.max(self.rows @ t**2))
        if worst > ceiling * (1.0 + 1e-4):
            return None
        for _ in range(len(t) + 1):
            if worst <= goal:
                return t
            # Shrink the tolerances not pinned at their lower bound just enough (each round pins one more at most).
            free = t > self.lower
            fixed_part = self.rows[:, ~free] @ t[~free] ** 2
            free_part = self.rows[:, free] @ t[free] ** 2
            active = free_part > 0.0
            if not np.any(active) or np.any(fixed_part > goal):
                return None
            factor = math.sqrt(max(0.0, float(np.min((aim - fixed_part[active]) / free_part[active]))))
            t = np.where(free, np.clip(t * factor, self.lower, self.upper), t)
            worst = float(np.max(self.rows @ t**2))
        return t if worst <= goal else None


def _continuous(
    model: MeanSquareModel,
    costs: Sequence[FactorCost],
    target: Target,
    *,
    starts: int,
    pareto_points: int,
    seed: int,
):
    solver = _Continuous(model, costs, target.aggregate)
    rng = np.random.default_rng(seed)
    log_lower, log_upper = np.log(solver.lower), np.log(solver.upper)

    def start_points(ceiling: float, warm: np.ndarray | None) -> list[np.ndarray]:
        points = [solver.feasible_start(ceiling), log_lower.copy()]
        if warm is not None:
            points.insert(0, np.log(warm))
        points += [rng.uniform(log_lower, log_upper) for _ in range(max(0, starts - 2))]
        return points

    best_possible = float(np.max(solver.rows @ solver.lower**2))
    ceiling = target.max_mean_square
    converged, message = True, ""
    if best_possible > ceiling * (1.0 + _FEASIBILITY_RTOL):
        chosen, feasible = solver.lower.copy(), False
    else:
        solution = solver.solve(ceiling, start_points(ceiling, None))
        if solution is None:
            # Every start failed: the tightest design meets the target, but it is the optimum only when the target
            # sits there (to round-off); otherwise the search failed and must not be reported as converged.
            chosen = solver.lower.copy()
            if best_possible < ceiling * (1.0 - 1e-9):
                converged, message = False, "no start of the solver ended within the target"
        else:
            chosen, converged, message = solution.tolerances, solution.converged, solution.message
        feasible = True

    # Pareto sweep: targets evenly spaced in dB between the loosest and the tightest design.
    loosest_sn = float(sn_from_mean_square(np.max(solver.rows @ solver.upper**2)))
    tightest_sn = float(sn_from_mean_square(best_possible))
    points_t = [solver.upper.copy()]
    warm = solver.upper.copy()
    for level in np.linspace(loosest_sn, tightest_sn, pareto_points)[1:]:
        ceiling_level = 10.0 ** (-level / 10.0)
        solution = solver.solve(ceiling_level, start_points(ceiling_level, warm)[: min(3, starts + 1)])
        # An unconverged point is a real design with its real cost; the front keeps it only if nothing beats it.
        if solution is not None:
            points_t.append(solution.tolerances)
            warm = solution.tolerances
    points_t.append(solver.lower.copy())
    if feasible:
        points_t.append(chosen)
    designs = np.array(points_t)
    front = _pareto(
        np.asarray(_total_cost(costs, designs), dtype=float),
        sn_from_mean_square(model.aggregate_mean_square(designs, target.aggregate)),
        designs,
    )
    return chosen, feasible, front, solver.evaluations, converged, message


def _widening(
    model: MeanSquareModel, costs: Sequence[FactorCost], tolerances: np.ndarray, target: Target, method: str
) -> tuple[np.ndarray, tuple[str, ...], tuple[str, ...]]:
    rows = model.rows(target.aggregate)  # (R, F)
    ceiling = target.max_mean_square
    squares = tolerances * tolerances
    limits = np.empty(len(costs))
    for index in range(len(costs)):
        others = rows @ squares - rows[:, index] * squares[index]
        room = ceiling - others
        if np.any(room < 0.0):
            limits[index] = np.nan
            continue
        effective = rows[:, index] > 0.0
        limits[index] = (
            np.inf if not np.any(effective) else float(np.min(np.sqrt(room[effective] / rows[effective, index])))
        )
    loosest = np.array([cost.grades[-1] if method == "exhaustive" else _bounds(cost)[1] for cost in costs], dtype=float)
    effect = np.any(rows > 0.0, axis=0)
    widenable = tuple(
        cost.name
        for cost, limit, loose, has_effect in zip(costs, limits, loosest, effect, strict=True)
        if has_effect and loose <= limit * (1 + 1e-9)
    )
    no_effect = tuple(cost.name for cost, has_effect in zip(costs, effect, strict=True) if not has_effect)
    return limits, widenable, no_effect


def allocate(
    model: MeanSquareModel,
    costs: Sequence[FactorCost],
    target: Target,
    *,
    method: str = "auto",
    max_combinations: int = DEFAULT_MAX_COMBINATIONS,
    starts: int = 8,
    pareto_points: int = 25,
    seed: int = 0,
    executor: concurrent.futures.Executor | None = None,
    memory_bytes: int = DEFAULT_MEMORY_BYTES,
) -> Allocation:
    """Find the cheapest tolerances meeting ``target`` under the first-order model.

    Parameters
    ----------
    model : MeanSquareModel
        Mean square per pose as a quadratic form in the tolerances (P poses, F factors).
    costs : sequence of FactorCost, length F
        One cost model per factor, in ``model.parameters`` order.
    target : Target
        The S/N floor or RMS ceiling, and the aggregate over poses.
    method : {"auto", "exhaustive", "continuous"}
    max_combinations : int
        Largest grid ``"auto"`` searches exhaustively.
    starts : int
        Starting points of the continuous solver (>= 1).
    pareto_points : int
        Targets swept for the continuous Pareto front (>= 2).
    seed : int
        Seed of the random starting points.
    executor : concurrent.futures.Executor, optional
        Runs the exhaustive grid's chunks as tasks (:mod:`robotol.evaluate.engine`); the same result.
    memory_bytes : int
        Working-memory budget of one chunk of the exhaustive grid (:mod:`robotol.evaluate.budget`).

    Returns
    -------
    Allocation
        With ``feasible=False`` (and the tightest tolerances) when no allowed set meets the target.
    """
    _check_inputs(model, costs)
    if starts < 1 or pareto_points < 2:
        raise RobotolError(f"starts = {starts} must be >= 1 and pareto_points = {pareto_points} >= 2")
    chosen_method = _choose_method(method, costs, max_combinations)
    converged, solver_message = True, ""
    if chosen_method == "exhaustive":
        tolerances, feasible, front, evaluated = _exhaustive(model, costs, target, executor, memory_bytes)
    else:
        tolerances, feasible, front, evaluated, converged, solver_message = _continuous(
            model, costs, target, starts=starts, pareto_points=pareto_points, seed=seed
        )
    pose_mean_square = model.mean_square(tolerances)
    mean_square = float(model.aggregate_mean_square(tolerances, target.aggregate))
    pose_sn = sn_from_mean_square(pose_mean_square)
    limiting = int(np.argmax(pose_mean_square))
    if chosen_method == "exhaustive":
        tightest = np.array([cost.grades[0] for cost in costs])
    else:
        tightest = np.array([_bounds(cost)[0] for cost in costs])
    best_sn = float(sn_from_mean_square(model.aggregate_mean_square(tightest, target.aggregate)))
    limits, widenable, no_effect = _widening(model, costs, tolerances, target, chosen_method)
    if chosen_method == "continuous":
        active = feasible and mean_square >= target.max_mean_square * (1.0 - 1e-6)
    else:
        active = feasible and _grid_active(model, costs, tolerances, target)
    shares = (model.coefficients[limiting] if target.aggregate == "worst" else model.coefficients.mean(axis=0)) * (
        tolerances * tolerances
    )
    total = float(np.sum(shares))
    contribution = shares / total if total > 0.0 else np.zeros_like(shares)
    if chosen_method == "exhaustive":
        cost_value = float(sum(float(cost.model.cost(tolerances[i])) for i, cost in enumerate(costs)))
    else:
        cost_value = float(_total_cost(costs, tolerances))
    return Allocation(
        parameters=model.parameters,
        tolerances=readonly(tolerances),
        cost=cost_value,
        feasible=bool(feasible),
        method=chosen_method,
        target=target,
        response=model.response,
        unit=model.unit,
        pose_mean_square=readonly(pose_mean_square),
        mean_square=mean_square,
        sn_db=float(sn_from_mean_square(mean_square)),
        rms_error=math.sqrt(mean_square),
        pose_sn_db=readonly(pose_sn),
        margin_db=readonly(pose_sn - target.sn_db),
        limiting_pose=limiting,
        constraint_active=bool(active),
        best_sn_db=best_sn,
        widening_limits=readonly(limits),
        widenable=widenable,
        no_effect=no_effect,
        contribution=readonly(contribution),
        pareto=front,
        evaluated=int(evaluated),
        converged=bool(converged),
        solver_message=solver_message,
    )


def _grid_active(model: MeanSquareModel, costs: Sequence[FactorCost], tolerances: np.ndarray, target: Target) -> bool:
    """On a grid the target binds when loosening any single factor by one grade breaks it."""
    for index, cost in enumerate(costs):
        position = int(np.searchsorted(cost.grades, tolerances[index]))
        if position + 1 < cost.grades.size:
            trial = tolerances.copy()
            trial[index] = cost.grades[position + 1]
            if float(model.aggregate_mean_square(trial, target.aggregate)) <= target.max_mean_square:
                return False
    return True
