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

import math
from collections.abc import Callable

import numpy as np
from scipy import special

from robotol.design.experiment import scaled_deviations
from robotol.design.factors import ToleranceCases, parameter_flat_indices
from robotol.design.inner import InnerDesign
from robotol.errors import RobotolError
from robotol.evaluate._batch import DEFAULT_MEMORY_BYTES, bytes_per_evaluation, check_memory, evaluate_deviations
from robotol.evaluate.distributions import check_distribution, standard_multipliers
from robotol.evaluate.population import PopulationAccumulator, population_statistics
from robotol.evaluate.poses import NominalPoses
from robotol.evaluate.responses import check_response, response_unit
from robotol.evaluate.results import MonteCarloEstimate
from robotol.evaluate.sn import sn_from_mean_square

BLOCK_SAMPLES = 4096
"""Samples per random-number block; the unit of chunking and of summation."""


def chunk_plan(
    cases: int,
    poses: int,
    n_joints: int,
    memory_bytes: int,
    chunk_samples: int | None = None,
    *,
    parameters_per_joint: int = 4,
) -> tuple[int, int]:
    """Samples per chunk (a multiple of :data:`BLOCK_SAMPLES`) and cases evaluated together.

    With ``chunk_samples`` given it is rounded up to whole blocks and all cases are evaluated together; otherwise
    both follow the memory budget (cases are split into groups only when one block of all cases exceeds it).
    """
    per_evaluation = bytes_per_evaluation(n_joints, parameters_per_joint) * poses
    if chunk_samples is not None:
        if not isinstance(chunk_samples, int | np.integer) or chunk_samples < 1:
            raise RobotolError(f"chunk_samples must be a positive integer; got {chunk_samples!r}")
        return BLOCK_SAMPLES * math.ceil(int(chunk_samples) / BLOCK_SAMPLES), cases
    group = max(1, min(cases, memory_bytes // (per_evaluation * BLOCK_SAMPLES)))
    blocks = max(1, memory_bytes // (per_evaluation * BLOCK_SAMPLES * group))
    return blocks * BLOCK_SAMPLES, group


def _block_draws(
    seed: int, block: int, count: int, factors: int, cases: int, common: bool, distribution: str, k: float
) -> np.ndarray:
    """Multipliers of one block: (count, F) when common, else (cases, count, F)."""
    if common:
        rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(block,)))
        return standard_multipliers(distribution, k, rng, (BLOCK_SAMPLES, factors))[:count]
    draws = np.empty((cases, count, factors))
    for case in range(cases):
        rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(case, block)))
        draws[case] = standard_multipliers(distribution, k, rng, (BLOCK_SAMPLES, factors))[:count]
    return draws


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
        Working-memory budget of one chunk.
    chunk_samples : int, optional
        Force the chunk length (rounded up to whole blocks); results do not depend on it.
    progress : callable, optional
        Called as ``progress(done, total)`` with samples per case done and ``samples``, after each chunk.
    limit : float, optional
        Upper spec limit on the error (response unit); given, ``population`` holds the population statistics.
    spec_poses : ndarray (P,) bool, optional
        The poses where ``limit`` applies (default: every pose).
    population_bytes : int
        The whole population is kept for exact quantiles when cases x samples x poses floats fit this budget;
        otherwise (0: always) quantiles come from fine histograms. Separate from ``memory_bytes`` so that the
        chunking never changes a result.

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
    case_count, factors = tolerances.shape
    indices = parameter_flat_indices(robot, cases.parameters)
    per_chunk, group = chunk_plan(
        case_count,
        poses.count,
        robot.n_joints,
        memory_bytes,
        chunk_samples,
        parameters_per_joint=len(robot.parameter_kinds),
    )
    common = bool(common_random_numbers)
    sums = np.zeros((3, case_count, poses.count))  # sum of y, y^2, y^4
    population = None
    if limit is not None:
        population = PopulationAccumulator(
            case_count, samples, poses.count, limit, spec_poses, memory_bytes=population_bytes
        )
    blocks = math.ceil(samples / BLOCK_SAMPLES)
    blocks_per_chunk = per_chunk // BLOCK_SAMPLES
    for first_block in range(0, blocks, blocks_per_chunk):
        chunk_blocks = range(first_block, min(first_block + blocks_per_chunk, blocks))
        counts = [min(BLOCK_SAMPLES, samples - block * BLOCK_SAMPLES) for block in chunk_blocks]
        draws = [
            _block_draws(seed, block, count, factors, case_count, common, distribution, k)
            for block, count in zip(chunk_blocks, counts, strict=True)
        ]
        multipliers = np.concatenate(draws, axis=0 if common else 1)
        for start in range(0, case_count, group):
            stop = min(start + group, case_count)
            part = multipliers if common else multipliers[start:stop]
            deviations = scaled_deviations(robot, indices, tolerances[start:stop, np.newaxis, :], part)
            errors = evaluate_deviations(robot, poses, deviations, response, orientation_metric)
            offset = 0
            for count in counts:
                # One contiguous block, summed along its last axis: identical however the chunks were cut.
                block = np.ascontiguousarray(np.moveaxis(errors[:, offset : offset + count, :], 1, -1))
                square = block * block
                sums[0, start:stop] += np.sum(block, axis=-1)
                sums[1, start:stop] += np.sum(square, axis=-1)
                sums[2, start:stop] += np.sum(square * square, axis=-1)
                if population is not None:
                    population.add(start, block)
                offset += count
        if progress is not None:
            progress(min(samples, chunk_blocks.stop * BLOCK_SAMPLES), samples)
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
