"""The Taguchi estimator: the S/N of each inner case over the runs of the outer (noise) array.

For case c and pose p: ``mean_square[c, p] = mean over outer runs r of y[c, r, p]^2`` and ``sn = -10
log10(mean_square)`` (the paper's Steps 4-5). All inner x outer runs x poses are evaluated in one batched
forward-kinematics call per chunk; the chunk size follows a memory budget.

Public names
------------
``taguchi_errors(experiment, poses, *, response="position", orientation_metric="rpy", memory_bytes=...,
executor=None) -> ndarray (cases, outer runs, poses)``;
``taguchi_estimate(robot, cases, poses, *, noise=None, response="position", orientation_metric="rpy",
memory_bytes=..., executor=None) -> TaguchiEstimate`` (``cases``: InnerDesign or ToleranceCases; ``noise``:
NoisePlan, default the automatic two-level plan).
"""

from __future__ import annotations

import concurrent.futures

import numpy as np

from robotol.design.experiment import CrossedExperiment, crossed_experiment, scaled_deviations
from robotol.design.factors import ToleranceCases
from robotol.design.inner import InnerDesign
from robotol.design.noise import NoisePlan
from robotol.evaluate.batch import evaluate_deviations, pose_range
from robotol.evaluate.budget import DEFAULT_MEMORY_BYTES, check_memory, evaluations_within
from robotol.evaluate.engine import run_tasks
from robotol.evaluate.poses import NominalPoses
from robotol.evaluate.responses import check_response, response_unit
from robotol.evaluate.results import TaguchiEstimate
from robotol.evaluate.sn import sn_from_mean_square


def _taguchi_task(
    robot, indices: np.ndarray, tolerances: np.ndarray, multipliers: np.ndarray, poses: NominalPoses, response, metric
) -> np.ndarray:
    """Errors (rows, poses) of the crossed-experiment rows given by their tolerances and multipliers."""
    deviations = scaled_deviations(robot, indices, tolerances, multipliers)
    return evaluate_deviations(robot, poses, deviations, response, metric)


def taguchi_errors(
    experiment: CrossedExperiment,
    poses: NominalPoses,
    *,
    response: str = "position",
    orientation_metric: str = "rpy",
    memory_bytes: int = DEFAULT_MEMORY_BYTES,
    executor: concurrent.futures.Executor | None = None,
) -> np.ndarray:
    """The response of every run of the crossed experiment at every pose.

    The (case, run) rows x poses are cut into tasks within ``memory_bytes`` (:mod:`robotol.evaluate.budget`),
    run on ``executor`` if given; each error is computed on its own, so the cut never changes a value.

    Returns
    -------
    ndarray (cases, outer runs, poses)
        Length unit (position) or degrees (orientation).
    """
    check_response(response, orientation_metric)
    memory_bytes = check_memory(memory_bytes)
    robot = experiment.robot
    tolerances = np.asarray(experiment.cases.tolerances)
    multipliers = experiment.noise.multipliers
    cases, runs = tolerances.shape[0], multipliers.shape[0]
    # Flatten (case, run) so a task can hold part of a case when one case alone exceeds the budget.
    case_index = np.repeat(np.arange(cases), runs)
    run_index = np.tile(np.arange(runs), cases)
    allowed = evaluations_within(memory_bytes, robot.n_joints, len(robot.parameter_kinds))
    pose_chunk = max(1, min(poses.count, allowed))
    rows = max(1, allowed // pose_chunk)
    errors = np.empty((cases * runs, poses.count))
    cells = [
        (slice(start, min(start + rows, cases * runs)), slice(first, min(first + pose_chunk, poses.count)))
        for start in range(0, cases * runs, rows)
        for first in range(0, poses.count, pose_chunk)
    ]
    tasks = [
        (
            robot,
            experiment.parameter_indices,
            tolerances[case_index[row]],
            multipliers[run_index[row]],
            pose_range(poses, pose.start, pose.stop),
            response,
            orientation_metric,
        )
        for row, pose in cells
    ]

    def place(index: int, result: np.ndarray) -> None:
        errors[cells[index]] = result

    run_tasks(_taguchi_task, tasks, place, executor=executor)
    return errors.reshape(cases, runs, poses.count)


def taguchi_estimate(
    robot,
    cases: InnerDesign | ToleranceCases,
    poses: NominalPoses,
    *,
    noise: NoisePlan | None = None,
    response: str = "position",
    orientation_metric: str = "rpy",
    memory_bytes: int = DEFAULT_MEMORY_BYTES,
    executor: concurrent.futures.Executor | None = None,
) -> TaguchiEstimate:
    """Per-case, per-pose S/N over the outer array (the paper's Taguchi method).

    Parameters
    ----------
    robot : Robot
    cases : InnerDesign or ToleranceCases
        The tolerance cases (cases, F), internal units.
    poses : NominalPoses
        P nominal poses.
    noise : NoisePlan, optional
        The outer array (default: the automatic two-level plan for F factors).
    response : {"position", "orientation"}
    orientation_metric : {"rpy", "geodesic"}
        Used for orientation responses (degrees).
    memory_bytes : int
        Working-memory budget per task.
    executor : concurrent.futures.Executor, optional
        Runs the tasks; the errors are the same as on the serial path.

    Returns
    -------
    TaguchiEstimate
        ``evaluations`` = cases x outer runs x poses forward-kinematics evaluations.
    """
    response, metric = check_response(response, orientation_metric)
    experiment = crossed_experiment(robot, cases, noise)
    errors = taguchi_errors(
        experiment,
        poses,
        response=response,
        orientation_metric=orientation_metric,
        memory_bytes=memory_bytes,
        executor=executor,
    )
    mean_square = np.mean(errors * errors, axis=1)
    plan = experiment.noise
    return TaguchiEstimate(
        method="taguchi",
        response=response,
        orientation_metric=metric,
        unit=response_unit(robot, response),
        parameters=tuple(cases.parameters),
        tolerances=np.asarray(cases.tolerances),
        pose_names=poses.names,
        mean_square=mean_square,
        sn=sn_from_mean_square(mean_square),
        evaluations=int(errors.size),
        evaluation_kind="forward kinematics",
        noise_array=plan.array.name,
        noise_columns=plan.columns,
        noise_levels=plan.levels,
        outer_runs=plan.runs,
        mean_error=np.mean(errors, axis=1),
    )
