"""Batched placements: roll-pitch-yaw rotations, URDF joint motions with tilted axes, base and tool deviations.

A rotation is carried as an array of shape (..., 3, 3) and a translation as (..., 3); a placement is the pair.
These are the building blocks of the URDF chain in :mod:`robotol.kinematics.forward` and of the frame parameters
(``base.*``, ``tool.*``) every robot has.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike


def rotations_from_rpy(roll: ArrayLike, pitch: ArrayLike, yaw: ArrayLike) -> np.ndarray:
    """``Rz(yaw) Ry(pitch) Rx(roll)`` (the URDF ``rpy`` convention), shape (..., 3, 3) from angles of shape (...)."""
    roll, pitch, yaw = np.broadcast_arrays(*(np.asarray(angle, dtype=float) for angle in (roll, pitch, yaw)))
    cr, sr = np.cos(roll), np.sin(roll)
    cp, sp = np.cos(pitch), np.sin(pitch)
    cy, sy = np.cos(yaw), np.sin(yaw)
    rows = (
        (cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr),
        (sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr),
        (-sp, cp * sr, cp * cr),
    )
    return np.stack([np.stack(row, axis=-1) for row in rows], axis=-2)


def rpy_from_rotation(rotation: np.ndarray) -> np.ndarray:
    """``(roll, pitch, yaw)`` with ``rotation = Rz(yaw) Ry(pitch) Rx(roll)``, shape (3,) from (3, 3).

    At pitch = +-90 deg (gimbal lock) roll is set to zero and yaw carries the whole rotation about z.
    """
    pitch = float(np.arctan2(-rotation[2, 0], np.hypot(rotation[0, 0], rotation[1, 0])))
    if np.hypot(rotation[0, 0], rotation[1, 0]) < 1e-12:
        yaw = float(np.arctan2(-rotation[0, 1], rotation[1, 1]))
        return np.array([0.0, pitch, yaw])
    return np.array(
        [
            float(np.arctan2(rotation[2, 1], rotation[2, 2])),
            pitch,
            float(np.arctan2(rotation[1, 0], rotation[0, 0])),
        ]
    )


def tilt_directions(axis: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The two unit directions ``(e_a, e_b)`` perpendicular to the unit ``axis`` (3,) about which it tilts.

    ``e_a`` is the coordinate axis least aligned with ``axis`` made perpendicular to it (the first such axis on a
    tie), ``e_b = axis x e_a``: for the z axis, x and y.
    """
    axis = np.asarray(axis, dtype=float)
    least = int(np.argmin(np.abs(axis)))
    direction = np.zeros(3)
    direction[least] = 1.0
    direction = direction - direction.dot(axis) * axis
    direction_a = direction / np.linalg.norm(direction)
    return direction_a, np.cross(axis, direction_a)


def tilted_axes(axis: np.ndarray, tilt_a: np.ndarray, tilt_b: np.ndarray) -> np.ndarray:
    """``Rot(e_a, tilt_a) Rot(e_b, tilt_b) axis``, shape (..., 3), for tilts of shape (...) (radians)."""
    direction_a, direction_b = tilt_directions(axis)
    tilt_a, tilt_b = np.broadcast_arrays(np.asarray(tilt_a, dtype=float), np.asarray(tilt_b, dtype=float))
    cos_a, sin_a, cos_b, sin_b = (
        value[..., np.newaxis] for value in (np.cos(tilt_a), np.sin(tilt_a), np.cos(tilt_b), np.sin(tilt_b))
    )
    return cos_b * (cos_a * axis - sin_a * direction_b) + sin_b * direction_a


def axis_rotations(axis: np.ndarray, angle: np.ndarray) -> np.ndarray:
    """Rotations by ``angle`` (...) about unit axes ``axis`` (..., 3) (Rodrigues), shape (..., 3, 3)."""
    angle = np.asarray(angle, dtype=float)
    cos, sin = np.cos(angle)[..., np.newaxis, np.newaxis], np.sin(angle)[..., np.newaxis, np.newaxis]
    x, y, z = axis[..., 0], axis[..., 1], axis[..., 2]
    zero = np.zeros_like(x)
    cross = np.stack(
        (np.stack((zero, -z, y), axis=-1), np.stack((z, zero, -x), axis=-1), np.stack((-y, x, zero), axis=-1)),
        axis=-2,
    )
    outer = axis[..., :, np.newaxis] * axis[..., np.newaxis, :]
    return cos * np.eye(3) + sin * cross + (1.0 - cos) * outer


def frame_deviations(deviations: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``Delta = Trans(x, y, z) Rz(yaw) Ry(pitch) Rx(roll)`` of ``deviations`` (..., 6) as rotation (..., 3, 3)
    and translation (..., 3)."""
    return rotations_from_rpy(deviations[..., 3], deviations[..., 4], deviations[..., 5]), deviations[..., 0:3]
