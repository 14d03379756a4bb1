"""Nominal poses: the arm configurations at which the tolerances are evaluated.

A study has one or more nominal poses, given as joint configurations or as Cartesian targets solved by inverse
kinematics. The nominal end-effector pose (error-free parameters) is computed once and kept, so every
estimator measures the error of a perturbed pose against it.

Public names
------------
``NominalPoses`` (frozen): ``names`` (P,), ``joints`` (P, n), ``position`` (P, 3), ``rotation`` (P, 3, 3);
property ``count``.
``joint_poses(robot, joints, *, names=None, degrees=False) -> NominalPoses`` (``degrees=True`` reads revolute
joints in degrees, as files and the CLI give them; prismatic joints are always in the length unit);
``cartesian_poses(robot, positions, rotations=None, *, names=None, restarts=8, seed=0) -> NominalPoses``
(raises ``UnreachablePoseError`` naming the pose).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from robotol.display import Displayed, frame_from_columns
from robotol.errors import KinematicsError, UnreachablePoseError
from robotol.kinematics import forward_kinematics, inverse_kinematics


@dataclass(frozen=True, repr=False)
class NominalPoses(Displayed):
    """Nominal configurations and their error-free end-effector poses.

    Attributes
    ----------
    names : tuple of str
        One name per pose (``"pose1"``, ... by default).
    joints : ndarray (P, n)
        Joint variables, radians (revolute) / length unit (prismatic). Read-only.
    position : ndarray (P, 3)
        Nominal end-effector positions, length unit. Read-only.
    rotation : ndarray (P, 3, 3)
        Nominal end-effector orientations. Read-only.
    """

    names: tuple[str, ...]
    joints: np.ndarray
    position: np.ndarray
    rotation: np.ndarray

    @property
    def count(self) -> int:
        """Number of poses P."""
        return int(self.joints.shape[0])

    def _summary_lines(self) -> list[str]:
        lines = [f"NominalPoses: {self.count} pose{'s' if self.count != 1 else ''} of {self.joints.shape[1]} joints"]
        for index in range(min(self.count, 8)):
            x, y, z = (float(value) for value in self.position[index])
            lines.append(f"  {self.names[index]}: position {x:.6g}, {y:.6g}, {z:.6g}")
        if self.count > 8:
            lines.append(f"  ... and {self.count - 8} more (to_frame() lists them all)")
        return lines

    def to_frame(self) -> Any:
        """One row per pose: ``pose`` (name), ``joint1`` ... ``jointN`` (radians for revolute joints, the length
        unit for prismatic ones), ``x``, ``y``, ``z`` (the robot's length unit)."""
        columns: dict[str, Any] = {"pose": self.names}
        for joint in range(self.joints.shape[1]):
            columns[f"joint{joint + 1}"] = self.joints[:, joint]
        for axis, name in enumerate(("x", "y", "z")):
            columns[name] = self.position[:, axis]
        return frame_from_columns("NominalPoses.to_frame", columns, {})


def _names(names: Sequence[str] | None, count: int) -> tuple[str, ...]:
    if names is None:
        return tuple(f"pose{index + 1}" for index in range(count))
    result = tuple(str(name) for name in names)
    if len(result) != count:
        raise KinematicsError(f"{len(result)} pose names given for {count} poses")
    if len(set(result)) != len(result):
        raise KinematicsError(f"pose names must be distinct; got {list(result)}")
    return result


def _freeze(*arrays: np.ndarray) -> None:
    for array in arrays:
        array.flags.writeable = False


def joint_poses(
    robot, joints: np.ndarray | Sequence[Sequence[float]], *, names: Sequence[str] | None = None, degrees: bool = False
) -> NominalPoses:
    """Nominal poses from joint configurations.

    Parameters
    ----------
    robot : Robot
    joints : array_like (P, n) or (n,)
        Joint variables; radians for revolute joints unless ``degrees``; prismatic joints in the length unit.
    names : sequence of str, optional
    degrees : bool
        Read revolute joint values in degrees.
    """
    values = np.array(joints, dtype=float)
    if values.ndim == 1:
        values = values.reshape(1, -1)
    if values.ndim != 2 or values.shape[1] != robot.n_joints or values.shape[0] == 0:
        raise KinematicsError(
            f"robot {robot.name!r} has {robot.n_joints} joints; nominal joints must have shape (P, {robot.n_joints}),"
            f" got {values.shape}"
        )
    if not np.all(np.isfinite(values)):
        raise KinematicsError(f"nominal joints must be finite; got {values.tolist()}")
    if degrees:
        values = robot.joints_from_degrees(values)
    pose = forward_kinematics(robot, values)
    position = np.array(pose.position)
    rotation = np.array(pose.rotation)
    _freeze(values, position, rotation)
    return NominalPoses(names=_names(names, values.shape[0]), joints=values, position=position, rotation=rotation)


def cartesian_poses(
    robot,
    positions: np.ndarray | Sequence[Sequence[float]],
    rotations: np.ndarray | None = None,
    *,
    names: Sequence[str] | None = None,
    restarts: int = 8,
    seed: int = 0,
) -> NominalPoses:
    """Nominal poses from Cartesian targets, each solved by ``inverse_kinematics``.

    Parameters
    ----------
    robot : Robot
    positions : array_like (P, 3) or (3,)
        Target positions, length unit.
    rotations : array_like (P, 3, 3) or (3, 3), optional
        Target orientations; ``None`` solves for position only.
    names : sequence of str, optional
    restarts, seed : int
        Passed to ``inverse_kinematics``.

    Raises
    ------
    UnreachablePoseError
        Naming the first target that inverse kinematics cannot reach.
    """
    targets = np.array(positions, dtype=float)
    if targets.ndim == 1:
        targets = targets.reshape(1, -1)
    if targets.ndim != 2 or targets.shape[1] != 3 or targets.shape[0] == 0:
        raise KinematicsError(f"Cartesian targets must have shape (P, 3); got {targets.shape}")
    orientation = None
    if rotations is not None:
        orientation = np.array(rotations, dtype=float)
        if orientation.ndim == 2:
            orientation = orientation.reshape(1, 3, 3)
        if orientation.shape != (targets.shape[0], 3, 3):
            raise KinematicsError(
                f"target rotations must have shape ({targets.shape[0]}, 3, 3); got {orientation.shape}"
            )
    pose_names = _names(names, targets.shape[0])
    solutions = []
    for index, name in enumerate(pose_names):
        target_rotation = None if orientation is None else orientation[index]
        try:
            solution = inverse_kinematics(robot, targets[index], target_rotation, restarts=restarts, seed=seed)
        except UnreachablePoseError as error:
            raise UnreachablePoseError(f"pose {name!r} is unreachable: {error}") from error
        solutions.append(np.asarray(solution, dtype=float))
    return joint_poses(robot, np.stack(solutions), names=pose_names)
