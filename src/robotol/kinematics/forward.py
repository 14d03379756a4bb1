"""Batched forward kinematics.

The chain is evaluated column by column: the rotation is carried as its three column vectors and the position as
one vector, each of shape (3, *batch), and every link updates them with a handful of element-wise products (the
structure of Rz and Rx makes a full 4x4 product unnecessary). There is a loop over the links, never over samples.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from robotol.errors import KinematicsError
from robotol.kinematics.robot import Robot

DEFAULT_CHUNK_SIZE = 4096
"""Poses evaluated per chunk. Small enough that the working arrays stay in the CPU cache (for puma560 on the
development machine 4096 ran 3.6x faster per pose than 65536), and it bounds the working memory whatever the
batch size."""


@dataclass(frozen=True, eq=False)
class Pose:
    """End-effector poses.

    Attributes
    ----------
    rotation : numpy.ndarray, shape (..., 3, 3)
        Orientation of the tool frame in the world frame.
    position : numpy.ndarray, shape (..., 3)
        Origin of the tool frame, in the robot's length unit.
    """

    rotation: np.ndarray
    position: np.ndarray

    @property
    def shape(self) -> tuple[int, ...]:
        """Batch shape (the leading axes)."""
        return self.position.shape[:-1]

    def matrix(self) -> np.ndarray:
        """Homogeneous transforms, shape (..., 4, 4)."""
        result = np.zeros((*self.shape, 4, 4))
        result[..., :3, :3] = self.rotation
        result[..., :3, 3] = self.position
        result[..., 3, 3] = 1.0
        return result


def _link_step(convention, columns, theta, d, a, alpha):
    """Apply one link to the frame ``columns = (c0, c1, c2, p)``, each (3, *batch); return the new frame."""
    c0, c1, c2, p = columns
    cos_theta, sin_theta = np.cos(theta), np.sin(theta)
    cos_alpha, sin_alpha = np.cos(alpha), np.sin(alpha)
    if convention == "standard":
        # Rz(theta) Tz(d) Tx(a) Rx(alpha)
        x = c0 * cos_theta + c1 * sin_theta
        y = c1 * cos_theta - c0 * sin_theta
        p = p + c2 * d + x * a
        new_y = y * cos_alpha + c2 * sin_alpha
        new_z = c2 * cos_alpha - y * sin_alpha
        return x, new_y, new_z, p
    # Rx(alpha) Tx(a) Rz(theta) Tz(d)
    y = c1 * cos_alpha + c2 * sin_alpha
    z = c2 * cos_alpha - c1 * sin_alpha
    p = p + c0 * a
    new_x = c0 * cos_theta + y * sin_theta
    new_y = y * cos_theta - c0 * sin_theta
    p = p + z * d
    return new_x, new_y, z, p


def _apply_transform(columns, transform):
    """Right-multiply the frame by a constant 4x4 ``transform``."""
    c0, c1, c2, p = columns
    rotation = transform[:3, :3]
    new = tuple(c0 * rotation[0, j] + c1 * rotation[1, j] + c2 * rotation[2, j] for j in range(3))
    offset = transform[:3, 3]
    return (*new, p + c0 * offset[0] + c1 * offset[1] + c2 * offset[2])


def _initial_frame(robot: Robot, ndim: int):
    shape = (3,) + (1,) * ndim
    base = robot.base
    return (*(base[:3, j].reshape(shape) for j in range(3)), base[:3, 3].reshape(shape))


def link_parameters(robot: Robot, joints: np.ndarray, deviations: np.ndarray | None) -> np.ndarray:
    """Effective DH parameters ``(theta, d, a, alpha)`` per link, shape (..., n, 4).

    The joint variable is added to theta (revolute) or d (prismatic), and ``deviations`` to all four.
    """
    joint_part = np.zeros((*joints.shape, 4))
    prismatic = robot.prismatic
    joint_part[..., ~prismatic, 0] = joints[..., ~prismatic]
    joint_part[..., prismatic, 1] = joints[..., prismatic]
    parameters = robot.dh + joint_part
    if deviations is not None:
        parameters = parameters + deviations
    return parameters


def _check_deviations(robot: Robot, deviations) -> np.ndarray | None:
    if deviations is None:
        return None
    try:
        array = np.asarray(deviations, dtype=float)
    except (TypeError, ValueError) as error:
        raise KinematicsError(
            f"robot {robot.name!r}: deviations must be real numbers, shape (..., {robot.n_joints}, 4); "
            f"got {type(deviations).__name__} ({' '.join(str(error).split())})"
        ) from None
    if array.ndim < 2 or array.shape[-2:] != (robot.n_joints, 4):
        raise KinematicsError(
            f"robot {robot.name!r}: deviations must have shape (..., {robot.n_joints}, 4); got {array.shape}"
        )
    return array


def chain_frames(robot: Robot, parameters: np.ndarray):
    """Yield the frame after the base and after each link, as ``(c0, c1, c2, p)`` arrays of shape (3, ...).

    ``parameters`` has shape (..., n, 4) (from :func:`link_parameters`). The tool transform is not applied.
    """
    batch_ndim = parameters.ndim - 2
    columns = _initial_frame(robot, batch_ndim)
    yield columns
    for link in range(robot.n_joints):
        theta, d, a, alpha = (parameters[..., link, kind] for kind in range(4))
        columns = _link_step(robot.convention, columns, theta, d, a, alpha)
        yield columns


def forward_kinematics(
    robot: Robot,
    joints: np.ndarray,
    deviations: np.ndarray | None = None,
    *,
    chunk_size: int = DEFAULT_CHUNK_SIZE,
) -> Pose:
    """End-effector pose ``base @ A_1(q_1) ... A_n(q_n) @ tool`` for a batch of joints and DH deviations.

    Parameters
    ----------
    robot : Robot
        The arm.
    joints : array_like, shape (..., n)
        Joint variables (radians for revolute joints, the length unit for prismatic ones).
    deviations : array_like, shape (..., n, 4), optional
        Added to each link's ``(theta, d, a, alpha)``. Its leading axes broadcast with those of ``joints``
        (joints (P, n) with deviations (B, 1, n, 4) give poses of shape (B, P)).
    chunk_size : int
        Poses evaluated at a time along the first batch axis; bounds the working memory.

    Returns
    -------
    Pose
        ``rotation`` (..., 3, 3) and ``position`` (..., 3), with the broadcast batch shape.
    """
    joints = robot.check_joints(joints)
    deviations = _check_deviations(robot, deviations)
    n = robot.n_joints
    try:
        batch = (
            joints.shape[:-1] if deviations is None else np.broadcast_shapes(joints.shape[:-1], deviations.shape[:-2])
        )
    except ValueError:
        raise KinematicsError(
            f"robot {robot.name!r}: the batch axes of joints {joints.shape} and deviations {deviations.shape} "
            "do not broadcast together"
        ) from None
    joints = np.broadcast_to(joints, (*batch, n))
    if deviations is not None:
        deviations = np.broadcast_to(deviations, (*batch, n, 4))
    rotation = np.empty((*batch, 3, 3))
    position = np.empty((*batch, 3))
    for part in _batch_slices(batch, chunk_size):
        columns = _chain_end(
            robot, *_parameter_rows(robot, joints[part], None if deviations is None else deviations[part])
        )
        # rotation[part] is a contiguous block, so these reshapes are views into the result.
        block_rotation = rotation[part].reshape(-1, 3, 3)
        for j in range(3):
            block_rotation[:, :, j] = columns[j].T
        position[part].reshape(-1, 3)[:] = columns[3].T
    return Pose(rotation=rotation, position=position)


def _batch_slices(batch: tuple[int, ...], chunk_size: int) -> list:
    """Slices along the first batch axis holding about ``chunk_size`` evaluations each."""
    if len(batch) == 0:
        return [()]
    per_row = int(np.prod(batch[1:], dtype=np.int64))
    rows = max(1, int(chunk_size) // max(per_row, 1))
    return [slice(start, min(start + rows, batch[0])) for start in range(0, batch[0], rows)]


def frame_columns(robot: Robot, joints: np.ndarray, deviations: np.ndarray | None = None) -> tuple[np.ndarray, ...]:
    """The tool frame as its columns ``(c0, c1, c2, p)``, each (3, *batch): :func:`forward_kinematics` without
    the (…, 3, 3) and (…, 3) layout, for callers that need only some of it (a position error needs ``p``).

    ``joints`` (..., n) and ``deviations`` (..., n, 4) as in :func:`forward_kinematics`, already valid; the
    whole batch is evaluated at once (the caller bounds its size).
    """
    batch = joints.shape[:-1] if deviations is None else np.broadcast_shapes(joints.shape[:-1], deviations.shape[:-2])
    columns = _chain_end(robot, *_parameter_rows(robot, joints, deviations))
    return tuple(column.reshape(3, *batch) for column in columns)


def _leading_rows(values: np.ndarray, batch_ndim: int) -> np.ndarray:
    """``values`` (..., n) as a view (n, ...) that broadcasts against (n, *batch) (missing batch axes lead)."""
    moved = np.moveaxis(values, -1, 0)
    return moved.reshape(moved.shape[:1] + (1,) * (batch_ndim - (values.ndim - 1)) + moved.shape[1:])


def _parameter_rows(robot: Robot, joints: np.ndarray, deviations: np.ndarray | None) -> tuple[np.ndarray, ...]:
    """Effective ``theta, d, a, alpha``, each (n, m) contiguous (m: the flattened broadcast batch).

    The same sums as :func:`link_parameters`, ``(dh + joint) + deviation``, written straight into the layout the
    chain loop reads, without the (m, n, 4) intermediate arrays.
    """
    n = robot.n_joints
    batch = joints.shape[:-1] if deviations is None else np.broadcast_shapes(joints.shape[:-1], deviations.shape[:-2])
    expand = (n,) + (1,) * len(batch)
    joint_rows = _leading_rows(joints, len(batch))
    prismatic = robot.prismatic
    block = np.empty((4, n, *batch))  # one allocation for the four rows
    for kind in range(4):
        out = block[kind]
        if kind == 0 and not prismatic.any():
            np.add(robot.dh[:, kind].reshape(expand), joint_rows, out=out)
        else:
            out[...] = robot.dh[:, kind].reshape(expand)
            if kind in (0, 1):
                for link in np.flatnonzero(prismatic if kind == 1 else ~prismatic):
                    out[link] += joint_rows[link]
        if deviations is not None:
            out += _leading_rows(deviations[..., kind], len(batch))
    return tuple(block[kind].reshape(n, -1) for kind in range(4))


def cos_sin(angle: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Cosine and sine through the half-angle tangent, both within 3e-16 of ``np.cos`` / ``np.sin``.

    numpy's float64 ``tan`` is vectorised where ``sin`` and ``cos`` are not (on the development machine 1.5 ns
    against 7 ns per value), so one ``tan`` and a few products give both about three times faster. ``tan`` of a
    float never reaches infinity or overflows when squared, so the formulas hold for every finite angle. Written
    in place on three arrays: a kinematics chunk's temporaries are large enough that allocating each costs as
    much as the arithmetic.
    """
    tangent = np.multiply(angle, 0.5)
    np.tan(tangent, out=tangent)
    squared = np.multiply(tangent, tangent)
    inverse = np.add(squared, 1.0)
    np.divide(1.0, inverse, out=inverse)
    cosine = np.subtract(1.0, squared, out=squared)
    cosine *= inverse
    tangent *= 2.0
    tangent *= inverse
    return cosine, tangent


def _chain_end(robot: Robot, theta, d, a, alpha) -> tuple[np.ndarray, ...]:
    """The tool frame ``(c0, c1, c2, p)``, each (3, m), for parameter rows ``theta, d, a, alpha`` (n, m).

    Same arithmetic as :func:`_link_step`, written in place on preallocated arrays (about 20 % faster), because
    this is the hot loop of every Monte Carlo and Taguchi evaluation.
    """
    n, m = theta.shape
    cos_theta, sin_theta = cos_sin(theta)
    cos_alpha, sin_alpha = cos_sin(alpha)
    base = robot.base
    c0, c1, c2, p = (np.repeat(base[:3, column, None], m, axis=1) for column in range(4))
    x, y, scratch = np.empty((3, m)), np.empty((3, m)), np.empty((3, m))
    standard = robot.convention == "standard"
    for link in range(n):
        ct, st, ca, sa = cos_theta[link], sin_theta[link], cos_alpha[link], sin_alpha[link]
        if standard:
            # Rz(theta): x, y from c0, c1; Tz(d) Tx(a): p; Rx(alpha): y, z.
            np.multiply(c0, ct, out=x)
            x += np.multiply(c1, st, out=scratch)
            np.multiply(c1, ct, out=y)
            y -= np.multiply(c0, st, out=scratch)
            p += np.multiply(c2, d[link], out=scratch)
            p += np.multiply(x, a[link], out=scratch)
            np.multiply(y, ca, out=c1)
            c1 += np.multiply(c2, sa, out=scratch)
            c2 *= ca
            c2 -= np.multiply(y, sa, out=scratch)
            c0, x = x, c0
        else:
            # Rx(alpha): y, z from c1, c2; Tx(a): p; Rz(theta): x, y; Tz(d): p.
            np.multiply(c1, ca, out=y)
            y += np.multiply(c2, sa, out=scratch)
            c2 *= ca
            c2 -= np.multiply(c1, sa, out=scratch)
            p += np.multiply(c0, a[link], out=scratch)
            np.multiply(c0, ct, out=x)
            x += np.multiply(y, st, out=scratch)
            np.multiply(y, ct, out=c1)
            c1 -= np.multiply(c0, st, out=scratch)
            p += np.multiply(c2, d[link], out=scratch)
            c0, x = x, c0
    if np.array_equal(robot.tool, np.eye(4)):
        return c0, c1, c2, p
    return _apply_transform((c0, c1, c2, p), robot.tool)
