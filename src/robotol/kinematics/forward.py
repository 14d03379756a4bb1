"""Batched forward kinematics.

The chain is evaluated column by column: the rotation is carried as its three column vectors and the position as
one vector, each of shape (3, *batch), and every link updates them with a handful of element-wise products (the
structure of Rz and Rx makes a full 4x4 product unnecessary). There is a loop over the links, never over samples.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from robotol.errors import KinematicsError
from robotol.kinematics.compiled import compiled_chain
from robotol.kinematics.placement import axis_rotations, frame_deviations, rotations_from_rpy, tilted_axes
from robotol.kinematics.robot import FRAME_KINDS, FRAMES, URDF_KINDS, Robot

DEFAULT_CHUNK_SIZE = 4096
"""Poses evaluated per chunk. Small enough that the working arrays stay in the CPU cache (for puma560 on the
development machine 4096 ran 3.6x faster per pose than 65536), and it bounds the working memory whatever the
batch size."""


class Scratch:
    """Work arrays reused from one chunk of a batched evaluation to the next.

    A chunk's temporaries are about 100 KiB each: allocated and freed per chunk, they cost page faults and
    system calls whenever the C allocator returns freed memory to the system at once (dask.distributed starts
    its workers with ``MALLOC_TRIM_THRESHOLD_=65536``, which made every Monte Carlo evaluation there a third
    slower than in a process pool). One ``Scratch`` per batched call keeps one buffer per name, grown to the
    largest chunk; what a chunk returns from it is valid until the next chunk asks for the same name.
    """

    def __init__(self) -> None:
        self._buffers: dict[str, np.ndarray] = {}

    def array(self, name: str, shape: tuple[int, ...]) -> np.ndarray:
        """An uninitialised float array of ``shape``, the same memory on every call with ``name``."""
        size = math.prod(shape)
        buffer = self._buffers.get(name)
        if buffer is None or buffer.size < size:
            buffer = self._buffers[name] = np.empty(size)
        return buffer[:size].reshape(shape)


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
    """Right-multiply the frame by ``transform``: a constant (4, 4) or one per sample, (m, 4, 4)."""
    c0, c1, c2, p = columns
    rotation = transform[..., :3, :3]
    new = tuple(c0 * rotation[..., 0, j] + c1 * rotation[..., 1, j] + c2 * rotation[..., 2, j] for j in range(3))
    offset = transform[..., :3, 3]
    return (*new, p + c0 * offset[..., 0] + c1 * offset[..., 1] + c2 * offset[..., 2])


def _transforms(rotation: np.ndarray, translation: np.ndarray) -> np.ndarray:
    result = np.zeros((*translation.shape[:-1], 4, 4))
    result[..., :3, :3] = rotation
    result[..., :3, 3] = translation
    result[..., 3, 3] = 1.0
    return result


def frame_transforms(robot: Robot, frames: np.ndarray | None) -> tuple[np.ndarray, np.ndarray]:
    """The base and tool transforms with the frame deviations ``frames`` (..., 2, 6) applied, each (..., 4, 4).

    Without deviations the robot's constant (4, 4) base and tool.
    """
    if frames is None:
        return robot.base, robot.tool
    rotation, translation = frame_deviations(frames)
    base = _transforms(rotation[..., 0, :, :], translation[..., 0, :]) @ robot.base
    tool = robot.tool @ _transforms(rotation[..., 1, :, :], translation[..., 1, :])
    return base, tool


def _initial_frame(base: np.ndarray, ndim: int):
    """The frame columns of ``base`` (4, 4) broadcast to ``ndim`` batch axes, or of per-sample bases (..., 4, 4)."""
    if base.ndim == 2:
        shape = (3,) + (1,) * ndim
        return (*(base[:3, j].reshape(shape) for j in range(3)), base[:3, 3].reshape(shape))
    return tuple(np.moveaxis(base[..., :3, j], -1, 0) for j in range(4))


def link_parameters(robot: Robot, joints: np.ndarray, deviations: np.ndarray | None) -> np.ndarray:
    """Effective table parameters per joint, shape (..., n, k) (``k`` = ``len(robot.parameter_kinds)``).

    The joint variable is added to its column (DH theta or d; URDF offset), and ``deviations`` (..., n, k) to all.
    """
    joint_part = np.zeros((*joints.shape, len(robot.parameter_kinds)))
    joint_part[..., np.arange(robot.n_joints), robot.joint_parameter_column] = joints
    parameters = robot.dh + joint_part
    if deviations is not None:
        parameters = parameters + deviations
    return parameters


def _check_deviations(robot: Robot, deviations) -> tuple[np.ndarray | None, np.ndarray | None]:
    """Split ``deviations`` into table rows (..., n, k) and frame rows (..., 2, 6) (None when not given).

    Accepted shapes: (..., n, k), the table only; (..., N), the flat vector of ``robot.parameter_names()``.
    """
    if deviations is None:
        return None, None
    rows = (robot.n_joints, len(robot.parameter_kinds))
    count = robot.parameter_count
    expected = f"(..., {rows[0]}, {rows[1]}) or (..., {count})"
    try:
        array = np.asarray(deviations, dtype=float)
    except (TypeError, ValueError) as error:
        raise KinematicsError(
            f"robot {robot.name!r}: deviations must be real numbers, shape {expected}; "
            f"got {type(deviations).__name__} ({' '.join(str(error).split())})"
        ) from None
    if array.ndim >= 2 and array.shape[-2:] == rows:
        return array, None
    if array.ndim >= 1 and array.shape[-1] == count:
        batch = array.shape[:-1]
        table = array[..., : robot.dh.size].reshape(*batch, *rows)
        frame_part = array[..., robot.dh.size :]
        if not frame_part.any():
            # No base or tool deviation in the batch (every study without base.* or tool.* factors): the robot's
            # constant frames, not a per-sample transform product that is the identity anyway (it took half of
            # a Monte Carlo evaluation). Exact: applying an identity changes no nonzero number.
            return table, None
        return table, frame_part.reshape(*batch, len(FRAMES), len(FRAME_KINDS))
    raise KinematicsError(f"robot {robot.name!r}: deviations must have shape {expected}; got {array.shape}")


def urdf_steps(robot: Robot, parameters: np.ndarray):
    """Yield per URDF joint ``(origin, placement, axis, motion_rotation, motion_translation)``.

    ``parameters`` (..., n, 9) from :func:`link_parameters`. The joint transform is ``Trans(origin) placement
    Trans(motion_translation) motion_rotation``: origin (..., 3), placement (..., 3, 3), axis (..., 3) (the tilted
    unit axis in the placement frame), motion_rotation (..., 3, 3) or None (prismatic), motion_translation (..., 3)
    or None (revolute).
    """
    axes = robot.axes
    assert axes is not None, "a URDF robot has its joint axes (Robot checks them)"
    for joint in range(robot.n_joints):
        x, y, z, roll, pitch, yaw, value, tilt_a, tilt_b = (parameters[..., joint, kind] for kind in range(9))
        origin = np.stack((x, y, z), axis=-1)
        placement = rotations_from_rpy(roll, pitch, yaw)
        axis = tilted_axes(axes[joint], tilt_a, tilt_b)
        if robot.joint_types[joint] == "revolute":
            yield origin, placement, axis, axis_rotations(axis, value), None
        else:
            yield origin, placement, axis, None, axis * value[..., np.newaxis]


_ROTATED_PAIR = {0: (1, 2), 1: (2, 0), 2: (0, 1)}
"""The frame columns a rotation about coordinate axis k changes, in the order (i, j) with (i, j, k) cyclic."""


def _coordinate_axis(axis: np.ndarray) -> tuple[int, float] | None:
    """``(k, sign)`` when ``axis`` is ``sign * e_k`` exactly, else None."""
    nonzero = np.flatnonzero(axis)
    if nonzero.size == 1 and abs(axis[nonzero[0]]) == 1.0:
        return int(nonzero[0]), float(axis[nonzero[0]])
    return None


class _Frame:
    """The frame columns ``c`` (three (3, m) arrays) and origin ``p`` (3, m), updated in place with two scratch
    arrays: the URDF chain's hot loop, written like the DH one in :func:`_chain_end`."""

    def __init__(self, base: np.ndarray, m: int) -> None:
        if base.ndim == 2:
            columns = [np.repeat(base[:3, column, None], m, axis=1) for column in range(4)]
        else:
            columns = [np.ascontiguousarray(base[:, :3, column].T) for column in range(4)]
        self.c, self.p = columns[:3], columns[3]
        self.spare, self.scratch = np.empty((3, m)), np.empty((3, m))

    def translate(self, k: int, amount: np.ndarray) -> None:
        self.p += np.multiply(self.c[k], amount, out=self.scratch)

    def rotate(self, k: int, angle: np.ndarray | float) -> None:
        """Right-multiply by the rotation about the frame's own axis k by ``angle`` (m,) or a scalar."""
        cos, sin = (math.cos(angle), math.sin(angle)) if isinstance(angle, float) else cos_sin(angle)
        i, j = _ROTATED_PAIR[k]
        first, second, new = self.c[i], self.c[j], self.spare
        np.multiply(first, cos, out=new)
        new += np.multiply(second, sin, out=self.scratch)
        second *= cos
        second -= np.multiply(first, sin, out=self.scratch)
        self.c[i], self.spare = new, first

    def apply(self, rotation: np.ndarray) -> None:
        """Right-multiply by per-sample rotations (m, 3, 3)."""
        self.c = [sum(self.c[k] * rotation[:, k, j] for k in range(3)) for j in range(3)]

    def columns(self) -> tuple[np.ndarray, ...]:
        return (*self.c, self.p)


def _urdf_chain_end(
    robot: Robot, joints: np.ndarray, deviations: np.ndarray | None, base: np.ndarray
) -> tuple[np.ndarray, ...]:
    """The frame ``(c0, c1, c2, p)``, each (3, m), after the last URDF joint, for joints (m, n) and table
    deviations (m, n, 9) or None.

    Each joint is ``Trans(x, y, z) Rz(yaw) Ry(pitch) Rx(roll)`` and its motion, applied as elementary steps on
    the frame columns. A parameter without deviations in the chunk stays a scalar (its cosine is computed once),
    and a step whose parameter is zero for the whole chunk is skipped; a motion about a coordinate axis without
    tilt is one more elementary rotation.
    """
    m, n = joints.shape
    axes = robot.axes
    assert axes is not None, "a URDF robot has its joint axes (Robot checks them)"
    joint_rows = np.ascontiguousarray(joints.T)  # (n, m)
    # One pass over the deviations says which parameters vary in this chunk; the others stay nominal scalars.
    varying = np.zeros((n, 9), dtype=bool) if deviations is None else np.any(deviations != 0.0, axis=0)

    def value(joint: int, kind: int):
        nominal = float(robot.dh[joint, kind])
        return nominal + deviations[:, joint, kind] if deviations is not None and varying[joint, kind] else nominal

    frame = _Frame(base, m)
    offset = URDF_KINDS.index("offset")
    for joint in range(n):
        for k in range(3):
            amount = value(joint, k)
            if not isinstance(amount, float) or amount != 0.0:
                frame.translate(k, amount)
        for k, kind in ((2, 5), (1, 4), (0, 3)):  # Rz(yaw) Ry(pitch) Rx(roll)
            angle = value(joint, kind)
            if not isinstance(angle, float) or angle != 0.0:
                frame.rotate(k, angle)
        motion = joint_rows[joint] + value(joint, offset)
        tilt_a, tilt_b = value(joint, 7), value(joint, 8)
        coordinate = _coordinate_axis(axes[joint])
        prismatic = robot.joint_types[joint] == "prismatic"
        if coordinate is not None and not varying[joint, 7:9].any() and tilt_a == 0.0 and tilt_b == 0.0:
            k, sign = coordinate
            signed = motion if sign > 0.0 else -motion
            if prismatic:
                frame.translate(k, signed)
            else:
                frame.rotate(k, signed)
            continue
        axis = tilted_axes(axes[joint], tilt_a, tilt_b)  # (3,) or (m, 3)
        if prismatic:
            for k in range(3):
                frame.translate(k, axis[..., k] * motion)
        else:
            frame.apply(np.broadcast_to(axis_rotations(axis, motion), (m, 3, 3)))
    return frame.columns()


def chain_frames(robot: Robot, parameters: np.ndarray):
    """Yield the frame after the base and after each DH link, as ``(c0, c1, c2, p)`` arrays of shape (3, ...).

    ``parameters`` has shape (..., n, 4) (from :func:`link_parameters`). The tool transform is not applied.
    """
    batch_ndim = parameters.ndim - 2
    columns = _initial_frame(robot.base, batch_ndim)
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
    deviations : array_like, shape (..., n, k) or (..., N), optional
        Added to the parameters: (..., n, k) to each row of the table (``robot.parameter_kinds``, k = 4 for DH),
        (..., N) to the flat vector of ``robot.parameter_names()`` (the table, then the base and tool frame
        parameters). Its leading axes broadcast with those of ``joints`` (joints (P, n) with deviations
        (B, 1, n, 4) give poses of shape (B, P)).
    chunk_size : int
        Poses evaluated at a time along the first batch axis; bounds the working memory.

    Returns
    -------
    Pose
        ``rotation`` (..., 3, 3) and ``position`` (..., 3), with the broadcast batch shape.
    """
    joints = robot.check_joints(joints)
    table, frames = _check_deviations(robot, deviations)
    n, kinds = robot.n_joints, len(robot.parameter_kinds)
    try:
        batch = joints.shape[:-1] if table is None else np.broadcast_shapes(joints.shape[:-1], table.shape[:-2])
    except ValueError:
        given = np.asarray(deviations, dtype=float).shape  # _check_deviations has converted it once already
        raise KinematicsError(
            f"robot {robot.name!r}: the batch axes of joints {joints.shape} and deviations {given} "
            "do not broadcast together"
        ) from None
    joints = np.broadcast_to(joints, (*batch, n))
    if table is not None:
        table = np.broadcast_to(table, (*batch, n, kinds))
    if frames is not None:
        frames = np.broadcast_to(frames, (*batch, len(FRAMES), len(FRAME_KINDS)))
    rotation = np.empty((*batch, 3, 3))
    position = np.empty((*batch, 3))
    scratch = Scratch()
    for part in _batch_slices(batch, chunk_size):
        columns = _tool_columns(
            robot,
            joints[part],
            None if table is None else table[part],
            None if frames is None else frames[part],
            scratch,
        )
        # rotation[part] is a contiguous block, so these reshapes are views into the result.
        block_rotation = rotation[part].reshape(-1, 3, 3)
        for j in range(3):
            block_rotation[:, :, j] = columns[j].T
        position[part].reshape(-1, 3)[:] = columns[3].T
    return Pose(rotation=rotation, position=position)


def _batch_slices(batch: tuple[int, ...], chunk_size: int) -> list:
    """Slices along the first batch axis holding at most about ``chunk_size`` evaluations each, of equal size
    (10,000 evaluations as three chunks of 3,334, not 4,096, 4,096 and a small 1,808 that pays the same per-call
    overhead for less work)."""
    if len(batch) == 0:
        return [()]
    per_row = int(np.prod(batch[1:], dtype=np.int64))
    rows = max(1, int(chunk_size) // max(per_row, 1))
    rows = max(1, -(-batch[0] // max(1, -(-batch[0] // rows))))  # the same number of chunks, balanced
    return [slice(start, min(start + rows, batch[0])) for start in range(0, batch[0], rows)]


def frame_columns(
    robot: Robot, joints: np.ndarray, deviations: np.ndarray | None = None, scratch: Scratch | None = None
) -> tuple[np.ndarray, ...]:
    """The tool frame as its columns ``(c0, c1, c2, p)``, each (3, *batch): :func:`forward_kinematics` without
    the (…, 3, 3) and (…, 3) layout, for callers that need only some of it (a position error needs ``p``).

    ``joints`` (..., n), already valid, and ``deviations`` (..., n, k) or (..., N) as in
    :func:`forward_kinematics`; the whole batch is evaluated at once (the caller bounds its size). With a
    ``scratch`` (a caller evaluating chunk after chunk), the columns may live in its arrays: valid until the next
    call with the same ``scratch``.
    """
    table, frames = _check_deviations(robot, deviations)
    batch = joints.shape[:-1] if table is None else np.broadcast_shapes(joints.shape[:-1], table.shape[:-2])
    columns = _tool_columns(robot, joints, table, frames, Scratch() if scratch is None else scratch)
    return tuple(column.reshape(3, *batch) for column in columns)


def _tool_columns(
    robot: Robot, joints: np.ndarray, table: np.ndarray | None, frames: np.ndarray | None, scratch: Scratch
) -> tuple[np.ndarray, ...]:
    """The tool frame ``(c0, c1, c2, p)``, each (3, m) over the flattened broadcast batch of joints (..., n),
    table deviations (..., n, k) and frame deviations (..., 2, 6) (either None when not given).

    DH robots take the in-place chain on parameter rows; URDF robots their own elementary-step chain.
    """
    n = robot.n_joints
    batch = joints.shape[:-1] if table is None else np.broadcast_shapes(joints.shape[:-1], table.shape[:-2])
    if frames is not None:
        batch = np.broadcast_shapes(batch, frames.shape[:-2])
        frames = np.broadcast_to(frames, (*batch, len(FRAMES), len(FRAME_KINDS))).reshape(
            -1, len(FRAMES), len(FRAME_KINDS)
        )
    if robot.convention == "urdf":
        base, tool = frame_transforms(robot, frames)
        kinds = len(robot.parameter_kinds)
        flat_joints = np.broadcast_to(joints, (*batch, n)).reshape(-1, n)
        flat_table = None if table is None else np.broadcast_to(table, (*batch, n, kinds)).reshape(-1, n, kinds)
        return _apply_transform(_urdf_chain_end(robot, flat_joints, flat_table, base), tool)
    if joints.shape[:-1] != batch:
        joints = np.broadcast_to(joints, (*batch, n))
    return _chain_end(robot, _link_terms(robot, joints, table, scratch), frames, scratch)


def _leading_rows(values: np.ndarray, batch_ndim: int) -> np.ndarray:
    """``values`` (..., n) as a view (n, ...) that broadcasts against (n, *batch) (missing batch axes lead)."""
    moved = np.moveaxis(values, -1, 0)
    return moved.reshape(moved.shape[:1] + (1,) * (batch_ndim - (values.ndim - 1)) + moved.shape[1:])


_ROW_KINDS = (0, 3, 1, 2)
"""The DH kinds (theta, alpha, d, a) in the order of :func:`_link_terms`' block: the two angles adjacent, so that
one :func:`cos_sin` call takes both."""


def _link_terms(
    robot: Robot, joints: np.ndarray, deviations: np.ndarray | None, scratch: Scratch
) -> tuple[np.ndarray, ...]:
    """``cos theta, sin theta, cos alpha, sin alpha, d, a`` per link for the chain loop: each (n, m) (m: the
    flattened broadcast batch), or (n,) for a kind that is the same for every evaluation of the batch (no joint
    variable enters it and its deviations are zero throughout, as for most kinds of a Monte Carlo study with a
    few toleranced parameters: no rows to build and no cosines to take for them).

    The parameters are the same sums as :func:`link_parameters`, ``(dh + joint) + deviation`` (``dh +
    deviation`` where no joint variable enters), each row written once straight into one block in the layout
    the chain loop reads, without the (m, n, 4) intermediate arrays; the cosines and sines of the varying angle
    rows come from one :func:`cos_sin` call.
    """
    n = robot.n_joints
    batch = joints.shape[:-1] if deviations is None else np.broadcast_shapes(joints.shape[:-1], deviations.shape[:-2])
    expand = (n,) + (1,) * len(batch)
    joint_rows = _leading_rows(joints, len(batch))
    joint_links = {0: ~robot.prismatic, 1: robot.prismatic}
    first = None if deviations is None or deviations.size == 0 else deviations[(0,) * (deviations.ndim - 2)]

    def varies(kind: int) -> bool:
        links = joint_links.get(kind)
        if links is not None and links.any():
            return True
        if first is None or deviations is None:
            return False
        return bool(first[:, kind].any() or deviations[..., kind].any())

    kinds = [kind for kind in _ROW_KINDS if varies(kind)]
    block = scratch.array("rows", (len(kinds), n, *batch))  # one block for the varying rows
    values = {}
    for row, kind in zip(range(len(kinds)), kinds, strict=True):
        out = block[row]
        nominal = robot.dh[:, kind].reshape(expand)
        deviation = None if deviations is None else _leading_rows(deviations[..., kind], len(batch))
        links = joint_links.get(kind)
        if links is not None and links.all():
            np.add(nominal, joint_rows, out=out)
        elif deviation is not None and (links is None or not links.any()):
            np.add(nominal, deviation, out=out)  # the nominal plus its deviation in one pass
            deviation = None
        else:
            out[...] = nominal
            for link in np.flatnonzero(links) if links is not None else ():
                out[link] += joint_rows[link]
        if deviation is not None:
            out += deviation
        values[kind] = out.reshape(n, -1)
    for kind in _ROW_KINDS:
        if kind not in values:
            # The nominal plus the zero deviation, exactly as the rows would hold it (0.0 turns -0.0 into 0.0).
            values[kind] = robot.dh[:, kind] + 0.0 if deviations is not None else robot.dh[:, kind].copy()
    angles = [kind for kind in kinds if kind in (0, 3)]
    terms = {}
    if angles:  # the varying angles are the leading rows of the block
        cosines, sines = cos_sin(block[: len(angles)].reshape(len(angles), n, -1), scratch)
        for position, kind in enumerate(angles):
            terms[kind] = cosines[position], sines[position]
    for kind in (0, 3):
        if kind not in terms:
            # cos_sin gives the same bits for a value wherever it sits in an array (checked by a test).
            terms[kind] = cos_sin(values[kind])
    return (*terms[0], *terms[3], values[1], values[2])


def cos_sin(angle: np.ndarray, scratch: Scratch | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Cosine and sine through the half-angle tangent, both within 3e-16 of ``np.cos`` / ``np.sin``.

    numpy's float64 ``tan`` is vectorised where ``sin`` and ``cos`` are not (on the development machine 1.5 ns
    against 7 ns per value), so one ``tan`` and a few products give both about three times faster. ``tan`` of a
    float never reaches infinity or overflows when squared, so the formulas hold for every finite angle. Written
    in place on three arrays: a kinematics chunk's temporaries are large enough that allocating each costs as
    much as the arithmetic.
    """
    if scratch is None:
        tangent = np.multiply(angle, 0.5)
        squared = np.multiply(tangent, tangent)
    else:  # the same arithmetic into reused arrays
        shape = np.shape(angle)
        tangent = np.multiply(angle, 0.5, out=scratch.array("tangent", shape))
        squared = scratch.array("squared", shape)
    np.tan(tangent, out=tangent)
    np.multiply(tangent, tangent, out=squared)
    inverse = np.add(squared, 1.0) if scratch is None else np.add(squared, 1.0, out=scratch.array("inverse", shape))
    np.divide(1.0, inverse, out=inverse)
    cosine = np.subtract(1.0, squared, out=squared)
    cosine *= inverse
    tangent *= 2.0
    tangent *= inverse
    return cosine, tangent


def _link_rows(term: np.ndarray, n: int, m: int) -> np.ndarray:
    """A link term as (n, m) for the compiled chain: a view (a term that is the same for every evaluation, (n,),
    repeated along m with a zero stride: the kernel only reads it)."""
    if term.ndim == 2:
        return term
    row = np.array(term, dtype=float)
    return np.lib.stride_tricks.as_strided(row, (n, m), (row.strides[0], 0))


def _chain_end(
    robot: Robot, terms: tuple[np.ndarray, ...], frames: np.ndarray | None, scratch: Scratch
) -> tuple[np.ndarray, ...]:
    """The tool frame ``(c0, c1, c2, p)``, each (3, m), of a DH robot for the link terms of :func:`_link_terms`
    and frame deviations (m, 2, 6) or None.

    The DH chain uses the same arithmetic as :func:`_link_step`, written in place on preallocated arrays (about
    20 % faster), because this is the hot loop of every Monte Carlo and Taguchi evaluation.
    """
    base, tool = frame_transforms(robot, frames)
    cos_theta, sin_theta, cos_alpha, sin_alpha, d, a = terms
    n = robot.n_joints
    m = max((term.shape[1] for term in terms if term.ndim == 2), default=1)
    c0, c1, c2, p = (scratch.array(name, (3, m)) for name in ("c0", "c1", "c2", "p"))
    for column, target in enumerate((c0, c1, c2, p)):
        target[...] = base[:3, column, None] if base.ndim == 2 else base[:, :3, column].T
    standard = robot.convention == "standard"
    kernel = compiled_chain(m) if base.ndim == 2 else None
    if kernel is not None:
        kernel(standard, np.array(base, dtype=float), *(_link_rows(term, n, m) for term in terms), c0, c1, c2, p)
        n = 0  # the compiled loop has applied every link
    x, y, work = (scratch.array(name, (3, m)) for name in ("x", "y", "work"))
    for link in range(n):
        ct, st, ca, sa = cos_theta[link], sin_theta[link], cos_alpha[link], sin_alpha[link]
        if standard:
            # Rz(theta): x, y from c0, c1; Tz(d) Tx(a): p; Rx(alpha): y, z.
            np.multiply(c0, ct, out=x)
            x += np.multiply(c1, st, out=work)
            np.multiply(c1, ct, out=y)
            y -= np.multiply(c0, st, out=work)
            p += np.multiply(c2, d[link], out=work)
            p += np.multiply(x, a[link], out=work)
            np.multiply(y, ca, out=c1)
            c1 += np.multiply(c2, sa, out=work)
            c2 *= ca
            c2 -= np.multiply(y, sa, out=work)
            c0, x = x, c0
        else:
            # Rx(alpha): y, z from c1, c2; Tx(a): p; Rz(theta): x, y; Tz(d): p.
            np.multiply(c1, ca, out=y)
            y += np.multiply(c2, sa, out=work)
            c2 *= ca
            c2 -= np.multiply(c1, sa, out=work)
            p += np.multiply(c0, a[link], out=work)
            np.multiply(c0, ct, out=x)
            x += np.multiply(y, st, out=work)
            np.multiply(y, ct, out=c1)
            c1 -= np.multiply(c0, st, out=work)
            p += np.multiply(c2, d[link], out=work)
            c0, x = x, c0
    if tool.ndim == 2 and np.array_equal(tool, np.eye(4)):
        return c0, c1, c2, p
    return _apply_transform((c0, c1, c2, p), tool)
