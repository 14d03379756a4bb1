"""The one evaluation of "these deviations at these poses", chunked under the memory budget.

Public names: ``evaluate_deviations(robot, poses, deviations, response, orientation_metric)``, ``pose_range(poses,
start, stop)``.
"""

from __future__ import annotations

import numpy as np

from robotol.evaluate.budget import KINEMATICS_CHUNK
from robotol.evaluate.poses import NominalPoses
from robotol.evaluate.responses import response_errors
from robotol.kinematics import forward_kinematics, rpy_angles, wrap_angle
from robotol.kinematics.forward import Scratch, frame_columns


def pose_range(poses: NominalPoses, start: int, stop: int) -> NominalPoses:
    """The nominal poses ``start`` .. ``stop - 1`` (views, no copies)."""
    if start == 0 and stop == poses.count:
        return poses
    return NominalPoses(
        names=poses.names[start:stop],
        joints=poses.joints[start:stop],
        position=poses.position[start:stop],
        rotation=poses.rotation[start:stop],
    )


def _row_norm(rows: np.ndarray, out: np.ndarray) -> None:
    """``sqrt(r0^2 + r1^2 + r2^2)`` of the three rows of ``rows`` into ``out``, summed in that order (the bits of
    ``np.linalg.norm`` over a last axis of three); ``rows`` is overwritten."""
    rows *= rows
    np.add(rows[0], rows[1], out=out)
    out += rows[2]
    np.sqrt(out, out=out)


def evaluate_deviations(
    robot,
    poses: NominalPoses,
    deviations: np.ndarray,
    response: str,
    orientation_metric: str,
    *,
    out: np.ndarray | None = None,
) -> np.ndarray:
    """Errors (..., P) of the flat deviation sets (..., N), each at every nominal pose (into ``out`` when given:
    a float array of that shape whose rows are contiguous, returned).

    Forward kinematics runs on sub-batches of about :data:`robotol.evaluate.budget.KINEMATICS_CHUNK` evaluations
    written into the result, so the working memory beyond the result is fixed. Each evaluation is element-wise
    arithmetic, so the errors do not depend on how the batch is cut.
    """
    deviations = np.asarray(deviations, dtype=float)
    lead = deviations.shape[:-1]
    flat = deviations.reshape(-1, deviations.shape[-1])
    if out is not None and (out.shape != (*lead, poses.count) or not out.flags.c_contiguous):
        raise ValueError(f"out must be a C-contiguous array of shape {(*lead, poses.count)}; got {out.shape}")
    errors = np.empty((flat.shape[0], poses.count)) if out is None else out.reshape(flat.shape[0], poses.count)
    pose_step = max(1, min(poses.count, KINEMATICS_CHUNK))
    rows = max(1, KINEMATICS_CHUNK // pose_step)
    position_only = response == "position"
    rpy_only = response == "orientation" and orientation_metric == "rpy"
    scratch = Scratch()  # the chunks' work arrays, allocated once
    for first_pose in range(0, poses.count, pose_step):
        part = pose_range(poses, first_pose, min(first_pose + pose_step, poses.count))
        nominal = np.ascontiguousarray(part.position.T)[:, np.newaxis, :]  # (3, 1, P)
        if rpy_only:
            nominal_rpy = np.ascontiguousarray(np.moveaxis(rpy_angles(part.rotation), -1, 0))[:, np.newaxis, :]
        for start in range(0, flat.shape[0], rows):
            stop = min(start + rows, flat.shape[0])
            batch = flat[start:stop, np.newaxis]
            target = errors[start:stop, first_pose : first_pose + part.count]
            if position_only:
                # Only the tool position is needed: no rotation matrices, and the distance on contiguous rows
                # (the same sums, in the same order, as robotol.kinematics.position_error).
                difference = frame_columns(robot, part.joints, batch, scratch)[3]
                difference -= nominal
                _row_norm(difference, target)
            elif rpy_only:
                # The rotation's first column and last row are all the angles need: no (..., 3, 3) matrices, and
                # the arithmetic of robotol.kinematics.rpy_error_deg on contiguous rows (the same bits).
                c0, c1, c2, _ = frame_columns(robot, part.joints, batch, scratch)
                angles = np.stack(
                    (
                        np.arctan2(c0[1], c0[0]),
                        np.arctan2(-c0[2], np.hypot(c1[2], c2[2])),
                        np.arctan2(c1[2], c2[2]),
                    )
                )
                angles -= nominal_rpy
                _row_norm(wrap_angle(angles), target)
                np.degrees(target, out=target)
            else:
                pose_batch = forward_kinematics(robot, part.joints, batch, chunk_size=rows * pose_step)
                target[...] = response_errors(part, pose_batch, response, orientation_metric)
    return errors.reshape(*lead, poses.count) if out is None else out
