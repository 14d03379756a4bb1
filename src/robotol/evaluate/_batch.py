"""Shared internals of the sampling estimators: chunk sizes from a memory budget, one batched evaluation."""

from __future__ import annotations

import numpy as np

from robotol.errors import RobotolError
from robotol.evaluate.poses import NominalPoses
from robotol.evaluate.responses import response_errors
from robotol.kinematics import forward_kinematics

DEFAULT_MEMORY_BYTES = 64 * 2**20
"""Default working-memory budget of one chunk (64 MiB)."""


def bytes_per_evaluation(n_joints: int, parameters_per_joint: int = 4) -> int:
    """Rough working memory of one forward-kinematics evaluation and its error (bytes).

    The deviations and link parameters (2 x k n floats, k = 4 per DH link, 9 per URDF joint), the frame columns
    and their temporaries (about 48 floats per link step, a few alive at once), the output pose (12) and the
    metric's temporaries (about 24).
    """
    return 8 * (2 * parameters_per_joint * n_joints + 4 * 48 + 12 + 24)


def check_memory(memory_bytes: int) -> int:
    """Validate a memory budget (bytes, >= 1 MiB)."""
    if not isinstance(memory_bytes, int | np.integer) or memory_bytes < 2**20:
        raise RobotolError(f"memory budget must be an integer number of bytes >= 1 MiB; got {memory_bytes!r}")
    return int(memory_bytes)


def evaluate_deviations(
    robot, poses: NominalPoses, deviations: np.ndarray, response: str, orientation_metric: str
) -> np.ndarray:
    """Errors (..., P) of the flat deviation sets (..., N), each at every nominal pose, in one batched call."""
    pose_batch = forward_kinematics(robot, poses.joints, deviations[..., np.newaxis, :])
    return response_errors(poses, pose_batch, response, orientation_metric)
