"""The Monte Carlo estimator: the S/N of each case from N sampled deviation sets.

For case c and pose p, ``mean_square[c, p]`` is the sample mean of y^2 over N deviation sets drawn from the
chosen distribution (see :mod:`robotol.evaluate.distributions`), every set evaluated at every pose. The
confidence interval on the S/N comes from the standard error of that mean (the sample variance of y^2) by the
delta method: half-width ``z * 10 / ln(10) * se / mean_square`` dB.

Randomness and reproducibility. Samples are drawn in fixed blocks of :data:`BLOCK_SAMPLES`; block b (0-based)
of the common draws comes from ``default_rng(SeedSequence(seed, spawn_key=(b,)))`` (the b-th child of
``SeedSequence(seed).spawn``), and with independent draws block b of case c from ``spawn_key=(c, b)``. The sums
of y, y^2 and y^4 are formed per block (a contiguous pairwise sum) and added block by block in order. A chunk
is a whole number of blocks, so the same seed gives bit-identical results whatever the chunk size or memory
budget, and the first N samples of a longer run are those of a shorter one.

Population statistics. Given an upper ``limit`` on the error, the same pass counts the population against it
(:mod:`robotol.evaluate.population`: yields, quantiles, histograms, capability) block by block, so they too are
bit-identical whatever the chunking.

Common random numbers (the default, as in the paper): every case scales the same standard draws by its own
tolerances, so differences between cases are not blurred by sampling noise.

Public names
------------
``montecarlo_estimate(robot, cases, poses, *, samples=10_000, distribution="normal", k=1.0, seed=0,
common_random_numbers=True, response="position", orientation_metric="rpy", confidence=0.95,
memory_bytes=..., chunk_samples=None, progress=None, limit=None, spec_poses=None, population_bytes=...)
-> MonteCarloEstimate``;
``BLOCK_SAMPLES``;
``chunk_plan(cases, poses, n_joints, memory_bytes, chunk_samples=None, *, parameters_per_joint=4) -> (samples per
chunk, cases per group)``.
"""

from __future__ import annotations

import concurrent.futures
import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy import special

from robotol.design.experiment import scaled_deviations
from robotol.design.factors import ToleranceCases, parameter_flat_indices
from robotol.design.inner import InnerDesign
from robotol.errors import RobotolError
from robotol.evaluate.batch import evaluate_deviations, pose_range
from robotol.evaluate.budget import (
    DEFAULT_MEMORY_BYTES,
    ERROR_ONLY_BYTES,
    RETAINED_BYTES,
    SUM_SLICE_EVALUATIONS,
    TaskPlan,
    check_memory,
    plan_tasks,
)
from robotol.evaluate.distributions import check_distribution, standard_multipliers
from robotol.evaluate.engine import executor_workers, run_tasks
from robotol.evaluate.population import (
    HistogramBins,
    PopulationAccumulator,
    PopulationPiece,
    population_piece,
    population_statistics,
)
from robotol.evaluate.poses import NominalPoses
from robotol.evaluate.responses import check_response, response_unit
from robotol.evaluate.results import MonteCarloEstimate
from robotol.evaluate.sn import sn_from_mean_square
from robotol.kinematics.robot import FRAME_KINDS, FRAMES, Robot

_FRAME_PARAMETERS = len(FRAMES) * len(FRAME_KINDS)

BLOCK_SAMPLES = 4096
"""Samples per random-number block; the unit of chunking and of summation."""


def chunk_plan(
    cases: int,
    poses: int,
    n_joints: int,
    memory_bytes: int,
    chunk_samples: int | None = None,
    *,
    samples: int | None = None,
    min_tasks: int = 1,
    parameters_per_joint: int = 4,
    population: bool = True,
    draws_per_sample: int = 0,
) -> TaskPlan:
    """The task plan of a Monte Carlo run (:func:`robotol.evaluate.budget.plan_tasks` with :data:`BLOCK_SAMPLES`).

    ``samples`` defaults to a number large enough that the plan is limited by the budget alone. Without
    ``population`` statistics a task keeps fewer arrays per evaluation, so it may hold more of them.
    ``draws_per_sample``: the random numbers of a sample (the factors, times the cases without common random
    numbers); a task holds one block of them.
    """
    total = samples if samples is not None else BLOCK_SAMPLES * 2**20
    return plan_tasks(
        cases,
        total,
        poses,
        n_joints,
        memory_bytes,
        BLOCK_SAMPLES,
        chunk_samples=chunk_samples,
        min_tasks=min_tasks,
        parameters_per_joint=parameters_per_joint,
        retained_bytes=RETAINED_BYTES if population else ERROR_ONLY_BYTES,
        # A block's draws and deviation sets (every parameter), and without population statistics the summed slice.
        fixed_bytes=8 * BLOCK_SAMPLES * (draws_per_sample + n_joints * parameters_per_joint + _FRAME_PARAMETERS)
        + (0 if population else 2 * 8 * SUM_SLICE_EVALUATIONS),
    )


def _block_draws(
    seed: int, block: int, count: int, factors: int, cases: range, common: bool, distribution: str, k: float
) -> np.ndarray:
    """Multipliers of one block: (count, F) when common, else (len(cases), count, F)."""
    if common:
        rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(block,)))
        return standard_multipliers(distribution, k, rng, (BLOCK_SAMPLES, factors))[:count]
    draws = np.empty((len(cases), count, factors))
    for row, case in enumerate(cases):
        rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(case, block)))
        draws[row] = standard_multipliers(distribution, k, rng, (BLOCK_SAMPLES, factors))[:count]
    return draws


@dataclass(frozen=True, eq=False)
class _Work:
    """What every task of one Monte Carlo run shares (pickled to the workers with each task)."""

    robot: Robot
    tolerances: np.ndarray
    indices: np.ndarray
    samples: int
    seed: int
    common: bool
    distribution: str
    k: float
    response: str
    orientation_metric: str
    bins: HistogramBins | None
    store: bool


@dataclass(frozen=True, eq=False)
class _TaskResult:
    """Per block, the sums of y, y^2, y^4 (blocks, 3, group, poses); and the population pieces per block."""

    sums: np.ndarray
    pieces: tuple[PopulationPiece, ...] | None


def _montecarlo_task(
    work: _Work, poses: NominalPoses, spec_poses: np.ndarray, blocks: range, cases: range
) -> _TaskResult:
    """Evaluate sample ``blocks`` of ``cases`` at ``poses`` and reduce each block on its own."""
    counts = [min(BLOCK_SAMPLES, work.samples - block * BLOCK_SAMPLES) for block in blocks]
    factors = work.tolerances.shape[1]
    tolerances = work.tolerances[cases.start : cases.stop, np.newaxis, :]
    # One block and one case at a time: a flat deviation set holds every parameter of the robot (toleranced or
    # not), so the sets of a whole task would outweigh its errors. One block's draws, and its sets in one array,
    # zero but for the toleranced columns, which each (block, case) overwrites. Each evaluation is element-wise,
    # so the errors are those of one call on everything.
    errors = np.empty((len(cases), sum(counts), poses.count))
    deviations = np.zeros((max(counts), work.robot.parameter_count))
    offset = 0
    for block_number, count in zip(blocks, counts, strict=True):
        draws = _block_draws(work.seed, block_number, count, factors, cases, work.common, work.distribution, work.k)
        block_deviations = deviations[:count]
        for row in range(len(cases)):
            scaled_deviations(
                work.robot, work.indices, tolerances[row], draws if work.common else draws[row], out=block_deviations
            )
            evaluate_deviations(
                work.robot,
                poses,
                block_deviations,
                work.response,
                work.orientation_metric,
                out=errors[row, offset : offset + count],
            )
        offset += count
    sums = np.empty((len(counts), 3, len(cases), poses.count))
    pieces = []
    offset = 0
    for position, count in enumerate(counts):
        # One contiguous block (cases, poses, samples), summed along its last axis: identical however the tasks
        # were cut. Without population statistics the block is copied a slice at a time, one case and a few poses
        # (the same rows, the same sums), so its copy and square are a fixed size (budget.SUM_SLICE_EVALUATIONS).
        if work.bins is None:
            poses_at_once = max(1, SUM_SLICE_EVALUATIONS // count)
            for row in range(len(cases)):
                for first in range(0, poses.count, poses_at_once):
                    part = slice(first, first + poses_at_once)
                    block = np.ascontiguousarray(errors[row, offset : offset + count, part].T)
                    _sum_moments(block, sums[position, :, row, part])
        else:
            block = np.ascontiguousarray(np.moveaxis(errors[:, offset : offset + count, :], 1, -1))
            _sum_moments(block, sums[position])
            pieces.append(population_piece(block, work.bins, spec_poses, store=work.store))
        offset += count
    return _TaskResult(sums=sums, pieces=tuple(pieces) if work.bins is not None else None)


def _sum_moments(block: np.ndarray, out: np.ndarray) -> None:
    """The sums of y, y^2 and y^4 along the last axis of ``block`` into ``out[0]``, ``out[1]``, ``out[2]``."""
    square = block * block
    np.sum(block, axis=-1, out=out[0])
    np.sum(square, axis=-1, out=out[1])
    square *= square
    np.sum(square, axis=-1, out=out[2])


class _Merge:
    """Folds task results into the run's sums and population in task order: a fixed tree, block by block.

    The tasks of one (blocks, cases) row run over the poses in order; the worst spec pose per robot is their
    running maximum (exact), counted once the row's last pose run is in.
    """

    def __init__(self, tasks: list, poses: int, sums: np.ndarray, population: PopulationAccumulator | None) -> None:
        self.tasks = tasks
        self.poses = poses
        self.sums = sums
        self.population = population
        self.worst: list[np.ndarray] = []

    def __call__(self, index: int, result: _TaskResult) -> None:
        blocks, cases, poses = self.tasks[index]
        cells = (slice(cases.start, cases.stop), slice(poses.start, poses.stop))
        for position in range(len(blocks)):
            for moment in range(3):
                self.sums[moment][cells] += result.sums[position, moment]
        if self.population is None or result.pieces is None:
            return
        first = blocks.start * BLOCK_SAMPLES
        for position, piece in enumerate(result.pieces):
            self.population.add_piece(cases, poses, first, piece)
            first += piece.worst.shape[1]
            if poses.start == 0:
                self.worst.append(piece.worst)
            else:
                np.maximum(self.worst[position], piece.worst, out=self.worst[position])
        if poses.stop == self.poses:
            for block_worst in self.worst:
                self.population.add_worst(cases, block_worst)
            self.worst = []


def _check_options(samples, seed, confidence) -> tuple[int, int, float]:
    if not isinstance(samples, int | np.integer) or samples < 2:
        raise RobotolError(f"samples must be an integer >= 2; got {samples!r}")
    if not isinstance(seed, int | np.integer) or seed < 0:
        raise RobotolError(f"seed must be a non-negative integer; got {seed!r}")
    confidence = float(confidence)
    if not 0.0 < confidence < 1.0:
        raise RobotolError(f"confidence must be in (0, 1); got {confidence!r}")
    return int(samples), int(seed), confidence


def montecarlo_estimate(
    robot,
    cases: InnerDesign | ToleranceCases,
    poses: NominalPoses,
    *,
    samples: int = 10_000,
    distribution: str = "normal",
    k: float = 1.0,
    seed: int = 0,
    common_random_numbers: bool = True,
    response: str = "position",
    orientation_metric: str = "rpy",
    confidence: float = 0.95,
    memory_bytes: int = DEFAULT_MEMORY_BYTES,
    chunk_samples: int | None = None,
    progress: Callable[[int, int], None] | None = None,
    limit: float | None = None,
    spec_poses: np.ndarray | None = None,
    population_bytes: int = DEFAULT_MEMORY_BYTES,
    executor: concurrent.futures.Executor | None = None,
) -> MonteCarloEstimate:
    """Per-case, per-pose S/N from ``samples`` sampled deviation sets per case.

    Parameters
    ----------
    robot : Robot
    cases : InnerDesign or ToleranceCases
        Tolerance cases (cases, F), internal units.
    poses : NominalPoses
    samples : int
        Deviation sets per case (>= 2); each is evaluated at every pose.
    distribution : {"normal", "uniform", "truncated-normal"}
    k : float
        sigma = tolerance / k for the normal and truncated normal.
    seed : int
        Non-negative; the same seed gives bit-identical results.
    common_random_numbers : bool
        True: the same standard draws for every case; False: independent draws per case.
    response, orientation_metric
        As in :func:`robotol.evaluate.responses.response_errors`.
    confidence : float
        Level of the S/N interval.
    memory_bytes : int
        Working-memory budget of one task (samples x cases x poses; :mod:`robotol.evaluate.budget`).
    chunk_samples : int, optional
        Force the samples per task (rounded up to whole blocks); results do not depend on it.
    progress : callable, optional
        Called as ``progress(done, total)`` in forward-kinematics evaluations, after each task.
    limit : float, optional
        Upper spec limit on the error (response unit); given, ``population`` holds the population statistics.
    spec_poses : ndarray (P,) bool, optional
        The poses where ``limit`` applies (default: every pose).
    population_bytes : int
        The whole population is kept for exact quantiles when cases x samples x poses floats fit this budget;
        otherwise (0: always) quantiles come from fine histograms. Separate from ``memory_bytes`` so that the
        chunking never changes a result.
    executor : concurrent.futures.Executor, optional
        Runs the tasks (a process pool, a dask client's executor); the results are bit-identical to the serial
        run (:mod:`robotol.evaluate.engine`).

    Returns
    -------
    MonteCarloEstimate
        ``evaluations`` = cases x samples x poses forward-kinematics evaluations.
    """
    response, metric = check_response(response, orientation_metric)
    distribution, k = check_distribution(distribution, k)
    samples, seed, confidence = _check_options(samples, seed, confidence)
    memory_bytes = check_memory(memory_bytes)
    if not isinstance(population_bytes, int | np.integer) or population_bytes < 0:
        raise RobotolError(f"population_bytes must be a non-negative integer; got {population_bytes!r}")
    tolerances = np.asarray(cases.tolerances)
    case_count = tolerances.shape[0]
    indices = parameter_flat_indices(robot, cases.parameters)
    common = bool(common_random_numbers)
    plan = chunk_plan(
        case_count,
        poses.count,
        robot.n_joints,
        memory_bytes,
        chunk_samples,
        samples=samples,
        min_tasks=4 * executor_workers(executor) if executor is not None else 1,
        parameters_per_joint=len(robot.parameter_kinds),
        population=limit is not None,
        draws_per_sample=tolerances.shape[1] * (1 if common_random_numbers else case_count),
    )
    sums = np.zeros((3, case_count, poses.count))  # sum of y, y^2, y^4
    population = None
    if limit is not None:
        population = PopulationAccumulator(
            case_count, samples, poses.count, limit, spec_poses, memory_bytes=population_bytes
        )
    work = _Work(
        robot=robot,
        tolerances=tolerances,
        indices=indices,
        samples=samples,
        seed=seed,
        common=common,
        distribution=distribution,
        k=k,
        response=response,
        orientation_metric=orientation_metric,
        bins=None if population is None else population.bins,
        store=population is not None and population.stored is not None,
    )
    mask = np.ones(poses.count, dtype=bool) if population is None else population.spec_poses
    tasks = plan.tasks()
    arguments = [
        (work, pose_range(poses, pose.start, pose.stop), mask[pose.start : pose.stop], blocks, group)
        for blocks, group, pose in tasks
    ]
    weights = [
        len(group) * len(pose) * (min(samples, blocks.stop * BLOCK_SAMPLES) - blocks.start * BLOCK_SAMPLES)
        for blocks, group, pose in tasks
    ]
    total = case_count * samples * poses.count
    done = 0

    def advance(weight: int) -> None:
        nonlocal done
        done += weight
        if progress is not None:
            progress(done, total)

    run_tasks(
        _montecarlo_task,
        arguments,
        _Merge(tasks, poses.count, sums, population),
        executor=executor,
        weights=weights,
        progress=advance,
    )
    mean_error, mean_square, mean_fourth = sums / samples
    variance = np.maximum(mean_fourth - mean_square**2, 0.0) * samples / (samples - 1)
    standard_error = np.sqrt(variance / samples)
    sn = sn_from_mean_square(mean_square)
    z = float(special.ndtri(0.5 + confidence / 2.0))
    with np.errstate(divide="ignore", invalid="ignore"):
        half_width = z * 10.0 / math.log(10.0) * standard_error / mean_square
    return MonteCarloEstimate(
        method="montecarlo",
        response=response,
        orientation_metric=metric,
        unit=response_unit(robot, response),
        parameters=tuple(cases.parameters),
        tolerances=tolerances,
        pose_names=poses.names,
        mean_square=mean_square,
        sn=sn,
        evaluations=case_count * samples * poses.count,
        evaluation_kind="forward kinematics",
        distribution=distribution,
        k=k,
        samples=samples,
        seed=seed,
        common_random_numbers=common,
        confidence=confidence,
        mean_square_standard_error=standard_error,
        sn_low=sn - half_width,
        sn_high=sn + half_width,
        mean_error=mean_error,
        population=None
        if population is None
        else population_statistics(
            population.total(),
            confidence=confidence,
            pose_mean=mean_error,
            pose_mean_square=mean_square,
            stored=population.stored,
            stored_pose_major=True,
        ),
    )
