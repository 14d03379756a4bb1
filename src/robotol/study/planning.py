"""What a run will cost before it starts: the planned evaluations, the memory budget and, for a long run, the time.

The time of a study over :data:`ESTIMATE_ABOVE` evaluations is estimated from a short calibration on this
machine: the Monte Carlo estimator on the study's own robot, response and first case, one block of samples at up
to :data:`CALIBRATION_POSES` of its poses, timed twice (the faster counts, the first warms the caches). Every
planned evaluation (an outer-array run, a Monte Carlo sample or a Jacobian at one pose) is priced at that rate,
so the estimate follows the machine's current load and is a guide, not a promise.

Public names: ``RunPlan`` (frozen), ``plan_run(resolved, *, estimate_time=None) -> RunPlan``, ``ESTIMATE_ABOVE``.
"""

from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass

from robotol.design.factors import ToleranceCases
from robotol.evaluate import montecarlo_estimate
from robotol.evaluate.montecarlo import BLOCK_SAMPLES
from robotol.evaluate.poses import NominalPoses
from robotol.study.pipeline import memory_budget, planned_evaluations
from robotol.study.resolve import ResolvedStudy

ESTIMATE_ABOVE = 10**8
"""Studies planning more evaluations than this get a run-time estimate."""
CALIBRATION_POSES = 64
"""Most poses of the calibration run."""


@dataclass(frozen=True)
class RunPlan:
    """The cost of a run.

    Attributes
    ----------
    evaluations : int
        Kinematics evaluations planned (as :func:`robotol.study.planned_evaluations`).
    memory_bytes : int
        The working-memory budget every estimator chunks under (``[run] memory_mib`` or the default).
    seconds : float or None
        Estimated run time of the estimators, or ``None`` when not estimated.
    rate : float or None
        Evaluations per second measured by the calibration.
    calibration_evaluations : int
        Evaluations the calibration made (0 without one).
    basis : str
        How ``seconds`` was obtained, in words.
    """

    evaluations: int
    memory_bytes: int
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


def plan_run(resolved: ResolvedStudy, *, estimate_time: bool | None = None) -> RunPlan:
    """The planned evaluations, the memory budget and (above :data:`ESTIMATE_ABOVE` evaluations, or when
    ``estimate_time`` is True) the estimated run time from a short calibration."""
    evaluations = planned_evaluations(resolved)
    plan = RunPlan(
        evaluations=evaluations,
        memory_bytes=memory_budget(resolved),
        seconds=None,
        rate=None,
        calibration_evaluations=0,
        basis="not estimated: 10^8 evaluations or fewer",
    )
    if estimate_time is False or (estimate_time is None and evaluations <= ESTIMATE_ABOVE):
        return plan
    rate, spent = _calibration_rate(resolved)
    return dataclasses.replace(
        plan,
        seconds=evaluations / rate,
        rate=rate,
        calibration_evaluations=spent,
        basis=f"calibrated on this machine: {spent} evaluations at {rate:.3g} per second",
    )
