"""Numerical inverse kinematics: bounded nonlinear least squares with seeded restarts."""

from __future__ import annotations

import numpy as np

from robotol.errors import KinematicsError, UnreachablePoseError
from robotol.kinematics.forward import forward_kinematics
from robotol.kinematics.jacobian import parameter_jacobian
from robotol.kinematics.metrics import position_error, rotation_angle, rpy_angles
from robotol.kinematics.robot import Robot

DEFAULT_ROTATION_TOLERANCE = 1e-6
"""Largest accepted rotation error of a solution, radians."""

DEFAULT_RELATIVE_POSITION_TOLERANCE = 1e-6
"""Largest accepted position error of a solution, as a fraction of the robot's length scale."""


def length_scale(robot: Robot) -> float:
    """A characteristic length of the arm: the sum of its link lengths (DH |d|, |a|; URDF |x|, |y|, |z|), prismatic
    ranges and the base and tool offsets."""
    scale = float(np.abs(robot.lengths).sum())
    scale += float(np.abs(robot.joint_limits[robot.prismatic]).max(axis=1).sum()) if robot.prismatic.any() else 0.0
    scale += float(np.linalg.norm(robot.base[:3, 3]) + np.linalg.norm(robot.tool[:3, 3]))
    return scale if scale > 0.0 else 1.0


def nearest_rotation(matrix: np.ndarray) -> np.ndarray:
    """The rotation matrix closest (Frobenius) to ``matrix`` (3, 3), e.g. a pose printed to three decimals."""
    u, _, vt = np.linalg.svd(matrix)
    correction = np.diag([1.0, 1.0, np.sign(np.linalg.det(u @ vt))])
    return u @ correction @ vt


def _check_target(robot: Robot, position, rotation) -> tuple[np.ndarray, np.ndarray | None]:
    position = np.asarray(position, dtype=float)
    if position.shape != (3,) or not np.all(np.isfinite(position)):
        raise KinematicsError(f"robot {robot.name!r}: target position must be 3 finite numbers; got {position!r}")
    if rotation is None:
        return position, None
    rotation = np.asarray(rotation, dtype=float)
    if rotation.shape != (3, 3) or not np.all(np.isfinite(rotation)):
        raise KinematicsError(f"robot {robot.name!r}: target rotation must be a finite 3x3 matrix")
    if np.linalg.det(rotation) <= 0.0:
        raise KinematicsError(f"robot {robot.name!r}: target rotation has a non-positive determinant")
    return position, nearest_rotation(rotation)


def inverse_kinematics(
    robot: Robot,
    position: np.ndarray,
    rotation: np.ndarray | None = None,
    *,
    initial: np.ndarray | None = None,
    restarts: int = 8,
    seed: int = 0,
    position_tolerance: float | None = None,
    rotation_tolerance: float = DEFAULT_ROTATION_TOLERANCE,
) -> np.ndarray:
    """Joint values, within the joint limits, whose forward kinematics reach a target pose.

    Parameters
    ----------
    robot : Robot
    position : array_like, shape (3,)
        Target tool position, in the robot's length unit.
    rotation : array_like, shape (3, 3), optional
        Target tool orientation; without it only the position is solved. A slightly non-orthonormal matrix (a
        printed pose) is replaced by the nearest rotation.
    initial : array_like, shape (n,), optional
        First starting point (clipped to the limits); default the middle of the joint limits.
    restarts : int
        Further attempts from starts drawn uniformly within the joint limits by ``numpy.random.default_rng(seed)``.
    seed : int
        Seed of the restart draws; the same seed gives the same result.
    position_tolerance : float, optional
        Largest accepted position error (length unit); default 1e-6 times the arm's length scale.
    rotation_tolerance : float
        Largest accepted rotation error (radians, geodesic angle).

    Returns
    -------
    numpy.ndarray, shape (n,)
        The first solution found within the tolerances.

    Raises
    ------
    UnreachablePoseError
        When no start converges within the tolerances; the message names the target and the best residual.
    """
    target_position, target_rotation = _check_target(robot, position, rotation)
    if restarts < 0:
        raise KinematicsError(f"restarts must be >= 0; got {restarts}")
    scale = length_scale(robot)
    if position_tolerance is None:
        position_tolerance = DEFAULT_RELATIVE_POSITION_TOLERANCE * scale
    if position_tolerance <= 0.0 or rotation_tolerance <= 0.0:
        raise KinematicsError(
            f"tolerances must be positive; got position {position_tolerance!r}, rotation {rotation_tolerance!r}"
        )
    # Every reachable point lies within length_scale of the world origin (each term of the chain moves the tool by
    # at most its |d| + |a|), so a farther target is refused before the solver meets overflowing residuals.
    largest = float(np.abs(target_position).max())
    # Scaled so that a target near the float range (1e308) does not overflow in the squares.
    distance = largest * float(np.linalg.norm(target_position / largest)) if largest > 0.0 else 0.0
    if distance > scale + position_tolerance:
        raise UnreachablePoseError(
            f"robot {robot.name!r} cannot reach position {np.array2string(target_position, precision=6)} "
            f"{robot.length_unit}: it is {distance:.6g} {robot.length_unit} from the origin, beyond the arm's reach "
            f"bound {scale:.6g} {robot.length_unit}"
        )
    rotation_weight = np.sqrt(2.0) * rotation_tolerance
    lower, upper = robot.joint_limits[:, 0].copy(), robot.joint_limits[:, 1].copy()
    fixed = lower >= upper
    # least_squares needs lower < upper; a joint locked by its limits gets a negligible range.
    upper[fixed] = lower[fixed] + 1e-12 * max(1.0, scale)
    joint_columns = list(parameter_jacobian(robot, np.zeros(robot.n_joints)).joint_columns)

    def residual(joints: np.ndarray) -> np.ndarray:
        pose = forward_kinematics(robot, joints)
        # Residuals in units of their tolerances, so that an arm that cannot meet both exactly (fewer than six
        # joints, a rounded target) trades them off in proportion. ||R - R_target||_F / sqrt(2) ~ the angle.
        parts = [(pose.position - target_position) / position_tolerance]
        if target_rotation is not None:
            parts.append((pose.rotation - target_rotation).reshape(-1) / rotation_weight)
        return np.concatenate(parts)

    def jacobian(joints: np.ndarray) -> np.ndarray:
        derivatives = parameter_jacobian(robot, joints)
        blocks = [derivatives.position[:, joint_columns] / position_tolerance]
        if target_rotation is not None:
            rotation_now = forward_kinematics(robot, joints).rotation
            angular = derivatives.rotation[:, joint_columns]  # (3, n)
            # d R = [w]x R: each column of R is crossed with w.
            d_rotation = np.cross(angular.T[:, :, None], rotation_now[None, :, :], axis=1)  # (n, 3, 3)
            blocks.append(d_rotation.reshape(robot.n_joints, 9).T / rotation_weight)
        return np.concatenate(blocks, axis=0)

    if initial is None:
        first = (lower + upper) / 2.0
    else:
        first = robot.check_joints(initial)
        if first.shape != (robot.n_joints,):
            raise KinematicsError(f"initial joints must have shape ({robot.n_joints},); got {first.shape}")
    from scipy.optimize import least_squares  # imported here: scipy.optimize takes about 0.4 s to import

    rng = np.random.default_rng(seed)
    starts = [np.clip(first, lower, upper)] + [rng.uniform(lower, upper) for _ in range(restarts)]
    best = (np.inf, np.inf)
    for start in starts:
        solution = least_squares(
            residual, start, jac=jacobian, bounds=(lower, upper), method="trf", xtol=1e-15, ftol=1e-15, gtol=1e-15
        ).x
        pose = forward_kinematics(robot, solution)
        distance = float(position_error(target_position, pose.position))
        angle = 0.0 if target_rotation is None else float(rotation_angle(target_rotation, pose.rotation))
        if distance <= position_tolerance and angle <= rotation_tolerance:
            return solution
        if (distance / position_tolerance + angle / rotation_tolerance) < (
            best[0] / position_tolerance + best[1] / rotation_tolerance
        ):
            best = (distance, angle)
    target = f"position {np.array2string(target_position, precision=6)} {robot.length_unit}"
    if target_rotation is not None:
        target += f" with rpy {np.array2string(np.degrees(rpy_angles(target_rotation)), precision=4)} deg"
    raise UnreachablePoseError(
        f"robot {robot.name!r} cannot reach {target} within its joint limits: best of {len(starts)} starts leaves "
        f"position error {best[0]:.3g} {robot.length_unit} (tolerance {position_tolerance:.3g}) and rotation error "
        f"{best[1]:.3g} rad (tolerance {rotation_tolerance:.3g})"
    )
