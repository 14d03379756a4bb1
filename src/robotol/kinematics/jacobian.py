"""The parameter Jacobian: first derivatives of the end-effector pose with respect to every kinematic parameter
(the DH or URDF table, and the base and tool frame parameters).

Each DH parameter moves the distal part of the chain by a screw about (or along) a known axis:

* standard DH, link i: theta_i rotates about z_{i-1} through o_{i-1}; d_i slides along z_{i-1}; a_i slides along
  x_i; alpha_i rotates about x_i through o_i;
* modified DH, link i: alpha_{i-1} rotates about x_{i-1} through o_{i-1}; a_{i-1} slides along x_{i-1}; theta_i
  rotates about z_i through o_i; d_i slides along z_i.

A rotation about unit axis u through point c gives ``dp = u x (p - c)`` and ``w = u``; a slide along u gives
``dp = u`` and ``w = 0``. The derivative with respect to joint variable i equals the theta_i column (revolute) or
the d_i column (prismatic), since the joint variable adds to that parameter.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from robotol.kinematics.forward import _apply_transform, chain_frames, link_parameters, urdf_steps
from robotol.kinematics.metrics import rpy_angles
from robotol.kinematics.placement import rotations_from_rpy, tilt_directions
from robotol.kinematics.robot import Robot


@dataclass(frozen=True, eq=False)
class ParameterJacobian:
    """Derivatives of the pose with respect to the parameters, columns in ``robot.parameter_names()`` order.

    Attributes
    ----------
    position : numpy.ndarray, shape (..., 3, N)
        d(position)/d(parameter), in length unit per radian (angles) or length unit per length unit.
    rotation : numpy.ndarray, shape (..., 3, N)
        Small-rotation vector w in the world frame per unit parameter: ``dR R^T = [w]x``.
    rpy : numpy.ndarray, shape (..., 3, N)
        d(phi, Gamma, psi)/d(parameter) of the roll-pitch-yaw angles ``R = Rz(phi) Ry(Gamma) Rx(psi)``; infinite
        or NaN at Gamma = +-90 deg, where the angles are singular.
    names : tuple of str
        The parameter name of each column.
    joint_columns : tuple of int
        Column of each joint variable's derivative (DH: the theta column for revolute, d for prismatic joints;
        URDF: the offset column).
    """

    position: np.ndarray
    rotation: np.ndarray
    rpy: np.ndarray
    names: tuple[str, ...]
    joint_columns: tuple[int, ...]


def _cross(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Cross product of vectors stored along axis 0, shape (3, ...)."""
    return np.stack(
        (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]),
        axis=0,
    )


def rpy_rates(rotation: np.ndarray, angular: np.ndarray) -> np.ndarray:
    """Map world-frame small rotations to roll-pitch-yaw derivatives.

    Parameters
    ----------
    rotation : numpy.ndarray, shape (..., 3, 3)
        The current orientation.
    angular : numpy.ndarray, shape (..., 3, k)
        Small-rotation vectors (columns).

    Returns
    -------
    numpy.ndarray, shape (..., 3, k)
        d(phi, Gamma, psi) per column.
    """
    angles = rpy_angles(rotation)
    phi, gamma = angles[..., 0, None], angles[..., 1, None]
    cos_phi, sin_phi = np.cos(phi), np.sin(phi)
    with np.errstate(divide="ignore", invalid="ignore"):
        secant = 1.0 / np.cos(gamma)
        wx, wy, wz = angular[..., 0, :], angular[..., 1, :], angular[..., 2, :]
        horizontal = cos_phi * wx + sin_phi * wy
        yaw_rate = horizontal * secant
        roll_rate = wz + np.sin(gamma) * yaw_rate
        pitch_rate = cos_phi * wy - sin_phi * wx
    return np.stack((roll_rate, pitch_rate, yaw_rate), axis=-2)


def _dh_columns(robot: Robot, frames: list, end_point: np.ndarray, zero: np.ndarray) -> tuple[list, list]:
    position_columns, rotation_columns = [], []
    for link in range(robot.n_joints):
        before, after = frames[link], frames[link + 1]
        if robot.convention == "standard":
            theta_axis, theta_point = before[2], before[3]
            d_axis = before[2]
            a_axis = after[0]
            alpha_axis, alpha_point = after[0], after[3]
        else:
            alpha_axis, alpha_point = before[0], before[3]
            a_axis = before[0]
            theta_axis, theta_point = after[2], after[3]
            d_axis = after[2]
        position_columns += [
            _cross(theta_axis, end_point - theta_point),
            np.broadcast_to(d_axis, zero.shape),
            np.broadcast_to(a_axis, zero.shape),
            _cross(alpha_axis, end_point - alpha_point),
        ]
        rotation_columns += [
            np.broadcast_to(theta_axis, zero.shape),
            zero,
            zero,
            np.broadcast_to(alpha_axis, zero.shape),
        ]
    return position_columns, rotation_columns


def _axes_first(vectors: np.ndarray) -> np.ndarray:
    """(..., 3) -> (3, ...)."""
    return np.moveaxis(vectors, -1, 0)


def _urdf_columns(robot: Robot, parameters: np.ndarray) -> tuple[list, list, tuple]:
    """Columns of the URDF table parameters and the frame after the last joint ``(c0, c1, c2, p)``, each (3, ...).

    Per joint, with the frame before it ``(R, o)``, the placement frame ``(R P, o + R origin)`` and the joint's
    motion ``(M, t)``: x, y, z slide along R's axes; yaw, pitch and roll rotate about ``R z``, ``R Rz(yaw) y`` and
    ``R P x`` through the placement origin; the offset rotates about (slides along) the joint axis ``R P u``; a
    tilt of the axis about ``e`` is ``Rot(e) M Rot(e)^T``, a rotation about ``R P e`` through the placement origin
    followed by the opposite one about ``R P M e`` through the frame after the motion.
    """
    # Robot checks that a URDF robot has its joint axes (and only a URDF robot reaches here).
    assert robot.axes is not None
    joint_axes = robot.axes
    batch = parameters.shape[:-2]
    rotation = np.broadcast_to(robot.base[:3, :3], (*batch, 3, 3))
    position = np.broadcast_to(robot.base[:3, 3], (*batch, 3))
    steps = []  # per joint: the placement frame, the yaw-rotated frame, the motion, the tilt directions
    for joint, (origin, placement, _, motion_rotation, motion_translation) in enumerate(urdf_steps(robot, parameters)):
        before = rotation
        placement_point = position + (rotation @ origin[..., np.newaxis])[..., 0]
        placement_rotation = rotation @ placement
        yaw = parameters[..., joint, 5]
        yawed = before @ rotations_from_rpy(np.zeros_like(yaw), np.zeros_like(yaw), yaw)
        if motion_rotation is None:
            after_point = placement_point + (placement_rotation @ motion_translation[..., np.newaxis])[..., 0]
            after_rotation = placement_rotation
        else:
            after_point = placement_point
            after_rotation = placement_rotation @ motion_rotation
        steps.append((before, placement_point, placement_rotation, yawed, after_point, after_rotation))
        rotation, position = after_rotation, after_point
    end = _apply_transform((*(_axes_first(rotation[..., :, j]) for j in range(3)), _axes_first(position)), robot.tool)
    end_point = end[3]
    zero = np.zeros((3, *batch))
    position_columns, rotation_columns = [], []

    def rotation_about(axis, point):
        return _cross(axis, end_point - point), axis

    for joint, (before, placement_point, placement_rotation, yawed, after_point, after_rotation) in enumerate(steps):
        point = _axes_first(placement_point)
        columns = [(_axes_first(before[..., :, k]), zero) for k in range(3)]
        columns += [
            rotation_about(_axes_first(placement_rotation[..., :, 0]), point),
            rotation_about(_axes_first(yawed[..., :, 1]), point),
            rotation_about(_axes_first(before[..., :, 2]), point),
        ]
        axis = _axes_first(placement_rotation @ joint_axes[joint])
        if robot.joint_types[joint] == "revolute":
            columns.append(rotation_about(axis, point))
        else:
            columns.append((axis, zero))
        for direction in tilt_directions(joint_axes[joint]):
            first = _axes_first(placement_rotation @ direction)
            second = _axes_first(after_rotation @ direction)
            moved = _cross(first, end_point - point) - _cross(second, end_point - _axes_first(after_point))
            columns.append((moved, first - second))
        position_columns += [np.broadcast_to(column[0], zero.shape) for column in columns]
        rotation_columns += [np.broadcast_to(column[1], zero.shape) for column in columns]
    return position_columns, rotation_columns, end


def _frame_columns(end: tuple, zero: np.ndarray) -> tuple[list, list]:
    """Columns of ``base.*`` (world axes through the world origin) and ``tool.*`` (tool axes through the tool
    point): x, y, z slide, roll, pitch, yaw rotate about the x, y, z axes."""
    end_point = end[3]
    position_columns, rotation_columns = [], []
    world = np.eye(3)
    for k in range(3):
        axis = np.broadcast_to(world[:, k].reshape((3,) + (1,) * (zero.ndim - 1)), zero.shape)
        position_columns.append(axis)
        rotation_columns.append(zero)
    for k in range(3):
        axis = np.broadcast_to(world[:, k].reshape((3,) + (1,) * (zero.ndim - 1)), zero.shape)
        position_columns.append(_cross(axis, end_point))
        rotation_columns.append(axis)
    for k in range(3):
        position_columns.append(np.broadcast_to(end[k], zero.shape))
        rotation_columns.append(zero)
    for k in range(3):
        position_columns.append(zero)
        rotation_columns.append(np.broadcast_to(end[k], zero.shape))
    return position_columns, rotation_columns


def parameter_jacobian(robot: Robot, joints: np.ndarray) -> ParameterJacobian:
    """Jacobian of the end-effector pose with respect to the flat parameter vector at nominal parameters.

    Parameters
    ----------
    robot : Robot
    joints : array_like, shape (..., n)
        Joint variables.

    Returns
    -------
    ParameterJacobian
        ``position``, ``rotation`` and ``rpy``, each (..., 3, N), columns in ``robot.parameter_names()`` order
        (the table row by row, then ``base.*`` and ``tool.*``); angles per radian.
    """
    joints = robot.check_joints(joints)
    parameters = link_parameters(robot, joints, None)
    batch = joints.shape[:-1]
    zero = np.zeros((3, *batch))
    if robot.convention == "urdf":
        position_columns, rotation_columns, end = _urdf_columns(robot, parameters)
    else:
        frames = list(chain_frames(robot, parameters))
        end = _apply_transform(frames[-1], robot.tool)
        position_columns, rotation_columns = _dh_columns(robot, frames, end[3], zero)
    frame_position, frame_rotation = _frame_columns(end, zero)
    position_columns += frame_position
    rotation_columns += frame_rotation
    # (N, 3, *batch) -> (*batch, 3, N)
    position = np.moveaxis(np.stack(position_columns, axis=0), (0, 1), (-1, -2))
    rotation = np.moveaxis(np.stack(rotation_columns, axis=0), (0, 1), (-1, -2))
    end_rotation = np.moveaxis(np.stack(end[:3], axis=-1), 0, -2)
    kinds = len(robot.parameter_kinds)
    joint_columns = tuple(int(link * kinds + column) for link, column in enumerate(robot.joint_parameter_column))
    return ParameterJacobian(
        position=np.ascontiguousarray(position),
        rotation=np.ascontiguousarray(rotation),
        rpy=rpy_rates(end_rotation, rotation),
        names=robot.parameter_names(),
        joint_columns=joint_columns,
    )
