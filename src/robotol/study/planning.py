"""What a run will cost before it starts: the planned evaluations, the memory budget and, for a long run, the time.

The time of a study over :data:`ESTIMATE_ABOVE` evaluations is estimated from a short calibration on this
machine: the Monte Carlo estimator on the study's own robot, response and first case, one block of samples at up
to :data:`CALIBRATION_POSES` of its poses, timed twice (the faster counts, the first warms the caches). Every
planned evaluation (an outer-array run, a Monte Carlo sample or a Jacobian at one pose) is priced at that rate,
so the estimate follows the machine's current load and is a guide, not a promise. On W > 1 workers the time is
divided by W x :data:`PARALLEL_EFFICIENCY` and the pool's start (:data:`POOL_START_SECONDS`) is added.

Public names: ``RunPlan`` (frozen), ``plan_run(resolved, *, workers=1, estimate_time=None) -> RunPlan``,
``ESTIMATE_ABOVE``, ``PARALLEL_EFFICIENCY``, ``POOL_START_SECONDS``.
"""

from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass

from robotol.design.factors import ToleranceCases
from robotol.evaluate import montecarlo_estimate
from robotol.evaluate.montecarlo import BLOCK_SAMPLES
from robotol.evaluate.poses import NominalPoses
from robotol.study.pipeline import memory_budget, planned_evaluations, prepare_compiled_chain
from robotol.study.resolve import ResolvedStudy

ESTIMATE_ABOVE = 10**8
"""Studies planning more evaluations than this get a run-time estimate."""
CALIBRATION_POSES = 64
"""Most poses of the calibration run."""
PARALLEL_EFFICIENCY = 0.9
"""Speed-up per worker of a large study (benchmarks/scale.py measured 1.8x on two cores of the development
machine); the rest goes to shipping tasks and merging their results."""
POOL_START_SECONDS = 0.05
"""Starting a local pool of worker processes and shipping its first tasks: about 20-50 ms on the development
machine (a dask cluster's connection and its workers' first imports take longer, about a second)."""


@dataclass(frozen=True)
class RunPlan:
    """The cost of a run.

    Attributes
    ----------
    evaluations : int
        Kinematics evaluations planned (as :func:`robotol.study.planned_evaluations`).
    memory_bytes : int
        The working-memory budget every estimator's task chunks under (``[run] memory_mib`` or the default; each
        worker holds its own).
    workers : int
        The workers the estimate is for.
    seconds : float or None
        Estimated run time of the estimators on ``workers``, or ``None`` when not estimated.
    rate : float or None
        Evaluations per second on one worker, measured by the calibration.
    calibration_evaluations : int
        Evaluations the calibration made (0 without one).
    basis : str
        How ``seconds`` was obtained, in words.
    """

    evaluations: int
    memory_bytes: int
    workers: int
    seconds: float | None
    rate: float | None
    calibration_evaluations: int
    basis: str


def _calibration_rate(resolved: ResolvedStudy) -> tuple[float, int]:
    """Evaluations per second of the Monte Carlo estimator on a small part of the study (see the module)."""
    count = min(CALIBRATION_POSES, resolved.poses.count)
    poses = NominalPoses(
        names=resolved.poses.names[:count],
        joints=resolved.poses.joints[:count],
        position=resolved.poses.position[:count],
        rotation=resolved.poses.rotation[:count],
    )
    inner = resolved.inner
    cases = ToleranceCases(tuple(inner.parameters), inner.tolerances[:1])
    config = resolved.study.config
    best = float("inf")
    evaluations = 0
    for _ in range(2):
        start = time.perf_counter()
        estimate = montecarlo_estimate(
            resolved.robot,
            cases,
            poses,
            samples=BLOCK_SAMPLES,
            response=resolved.responses[0],
            orientation_metric=config.responses.orientation_metric,
            memory_bytes=memory_budget(resolved),
        )
        best = min(best, time.perf_counter() - start)
        evaluations += estimate.evaluations
    return estimate.evaluations / max(best, 1e-9), evaluations


def plan_run(resolved: ResolvedStudy, *, workers: int = 1, estimate_time: bool | None = None) -> RunPlan:
    """The planned evaluations, the memory budget and (above :data:`ESTIMATE_ABOVE` evaluations, or when
    ``estimate_time`` is True) the estimated run time on ``workers`` from a short calibration."""
    evaluations = planned_evaluations(resolved)
    workers = max(1, int(workers))
    plan = RunPlan(
        evaluations=evaluations,
        memory_bytes=memory_budget(resolved),
        workers=workers,
        seconds=None,
        rate=None,
        calibration_evaluations=0,
        basis="not estimated: 10^8 evaluations or fewer",
    )
    if estimate_time is False or (estimate_time is None and evaluations <= ESTIMATE_ABOVE):
        return plan
    prepare_compiled_chain(resolved, evaluations)  # calibrate the chain the run will use
    rate, spent = _calibration_rate(resolved)
    seconds = evaluations / rate
    if workers > 1:
        seconds = POOL_START_SECONDS + seconds / (workers * PARALLEL_EFFICIENCY)
    return dataclasses.replace(
        plan,
        seconds=seconds,
        rate=rate,
        calibration_evaluations=spent,
        basis=f"calibrated on this machine: {spent} evaluations at {rate:.3g} per second",
    )
