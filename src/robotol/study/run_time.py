"""How long a study will take: its planned evaluations at a rate measured here, on the chosen workers.

Public names: ``RunTimeEstimate``, ``estimate_run_time(resolved, workers)``.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from robotol.evaluate.batch import evaluate_deviations, pose_range
from robotol.study.pipeline import planned_evaluations
from robotol.study.resolve import ResolvedStudy

PARALLEL_EFFICIENCY = 0.9
"""Speed-up per worker of a large study (benchmarks/scale.py measured 1.8x on two cores of the development
machine); the rest goes to shipping tasks and merging their results."""

POOL_START_SECONDS = 0.05
"""Starting a local pool of worker processes and shipping its first tasks: about 20-50 ms on the development
machine (a dask cluster's connection and its workers' first imports take longer, about a second)."""

_CALIBRATION_EVALUATIONS = 32_768


@dataclass(frozen=True)
class RunTimeEstimate:
    """A study's planned kinematics work and its expected wall-clock time.

    Attributes
    ----------
    evaluations : int
        Planned kinematics evaluations.
    rate : float
        Evaluations per second on one worker, measured on this machine on the study's robot and poses.
    workers : int
    seconds : float
        Expected wall-clock time of the kinematics (the analysis and the report add a little).
    """

    evaluations: int
    rate: float
    workers: int
    seconds: float


def estimate_run_time(resolved: ResolvedStudy, workers: int = 1) -> RunTimeEstimate:
    """Time a short batch of the study's own evaluations and scale it to the planned work on ``workers``."""
    robot = resolved.robot
    poses = pose_range(resolved.poses, 0, min(resolved.poses.count, 64))
    sets = max(1, _CALIBRATION_EVALUATIONS // poses.count)
    deviations = np.zeros((sets, robot.n_joints, 4))
    evaluate_deviations(robot, poses, deviations[:1], "position", "rpy")  # first call: imports and caches
    start = time.perf_counter()
    evaluate_deviations(robot, poses, deviations, "position", "rpy")
    elapsed = max(time.perf_counter() - start, 1e-6)
    rate = sets * poses.count / elapsed
    evaluations = planned_evaluations(resolved)
    workers = max(1, int(workers))
    seconds = evaluations / rate
    if workers > 1:
        seconds = POOL_START_SECONDS + seconds / (workers * PARALLEL_EFFICIENCY)
    return RunTimeEstimate(evaluations=evaluations, rate=rate, workers=workers, seconds=seconds)
