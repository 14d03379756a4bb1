"""Responses: the end-effector error of a batch of perturbed poses against the nominal poses.

Two response kinds: ``"position"`` (Euclidean distance, the robot's length unit) and ``"orientation"``, with
two orientation metrics: ``"rpy"`` (the paper's sqrt(dphi^2 + dGamma^2 + dpsi^2) of the roll-pitch-yaw angles)
and ``"geodesic"`` (the angle of the rotation from nominal to actual); both in degrees.

Public names
------------
``RESPONSE_KINDS``, ``OrientationMetric``, ``ORIENTATION_METRICS`` (from ``robotol.options``);
``check_response(response, orientation_metric) -> (response, metric or None)``;
``response_unit(robot, response) -> str``;
``response_errors(poses, pose_batch, response, orientation_metric="rpy") -> ndarray (..., P)``.
"""

from __future__ import annotations

import numpy as np

from robotol.evaluate.poses import NominalPoses
from robotol.kinematics import Pose, position_error, rotation_angle, rpy_error_deg
from robotol.options import ORIENTATION_METRICS as ORIENTATION_METRICS
from robotol.options import RESPONSES, checked_choice
from robotol.options import OrientationMetric as OrientationMetric

RESPONSE_KINDS = RESPONSES


def check_response(response: str, orientation_metric: str) -> tuple[str, str | None]:
    """Validate the options; the metric is ``None`` for position responses.

    Raises
    ------
    UnknownNameError
        Naming the bad value and the valid set.
    """
    checked_choice("response", response, RESPONSES)
    checked_choice("orientation metric", orientation_metric, ORIENTATION_METRICS)
    return response, (orientation_metric if response == "orientation" else None)


def response_unit(robot, response: str) -> str:
    """The unit of a response: the robot's length unit for position, ``"deg"`` for orientation."""
    return robot.length_unit if response == "position" else "deg"


def response_errors(
    poses: NominalPoses, pose_batch: Pose, response: str, orientation_metric: str = "rpy"
) -> np.ndarray:
    """Errors of perturbed poses against the nominal poses.

    Parameters
    ----------
    poses : NominalPoses
        P nominal poses.
    pose_batch : Pose
        Perturbed poses of batch shape (..., P): the last batch axis runs over the nominal poses.
    response : {"position", "orientation"}
    orientation_metric : {"rpy", "geodesic"}

    Returns
    -------
    ndarray (..., P)
        Length unit (position) or degrees (orientation).
    """
    response, metric = check_response(response, orientation_metric)
    if response == "position":
        return position_error(poses.position, pose_batch.position)
    if metric == "rpy":
        return rpy_error_deg(poses.rotation, pose_batch.rotation)
    return np.degrees(rotation_angle(poses.rotation, pose_batch.rotation))
