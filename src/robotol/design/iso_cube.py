"""The ISO 9283 test cube and its five measuring poses, solved by inverse kinematics.

The cube has a centre, an edge length and an orientation (its axes in the world frame). In cube coordinates
(half edge h) its corners are ``(+-h, +-h, +-h)``. The measuring plane is the diagonal plane through the two
cube edges parallel to the cube's x axis at ``(y, z) = (-h, -h)`` and ``(+h, +h)``; its corners are

    C1 = (-h, -h, -h),  C2 = (+h, -h, -h),  C3 = (+h, +h, +h),  C4 = (-h, +h, +h).

P1 is the cube's centre. P2..P5 lie on the plane's diagonals (which are space diagonals of the cube, length
``sqrt(3) * edge``), at 10 % of that length from the corners C1..C4: ``P_k = C + 0.8 (C_k - C)`` for the centre C.

Public names
------------
``TestCube`` (frozen): ``centre`` (3,), ``edge``, ``orientation`` (3, 3); ``corners()``, ``measuring_corners()``,
``pose_positions()`` (5, 3).
``CubePoses`` (frozen): the solved poses (names, positions, joints or None per pose, unreachable messages).
``solve_cube_poses(robot, cube, tool_rotation=None, *, restarts=8, seed=0) -> CubePoses``;
``largest_reachable_cube(robot, box_low, box_high, tool_rotation=None, ...) -> TestCube``;
``POSE_NAMES``, ``CORNER_FRACTION``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from robotol.errors import DesignError, UnreachablePoseError
from robotol.kinematics.inverse import inverse_kinematics, nearest_rotation

POSE_NAMES: tuple[str, ...] = ("P1", "P2", "P3", "P4", "P5")
CORNER_FRACTION = 0.1
"""Distance of P2..P5 from their corners, as a fraction of the measuring plane's diagonal."""

_MEASURING_CORNERS = np.array([[-1.0, -1.0, -1.0], [1.0, -1.0, -1.0], [1.0, 1.0, 1.0], [-1.0, 1.0, 1.0]])
_ALL_CORNERS = np.array([[x, y, z] for x in (-1.0, 1.0) for y in (-1.0, 1.0) for z in (-1.0, 1.0)])


def _finite_vector(values, what: str) -> np.ndarray:
    try:
        array = np.array(values, dtype=float)
    except (TypeError, ValueError):
        raise DesignError(f"{what} must be 3 real numbers; got {values!r}") from None
    if array.shape != (3,) or not np.all(np.isfinite(array)):
        raise DesignError(f"{what} must be 3 finite numbers; got {values!r}")
    return array


def _rotation(values, what: str) -> np.ndarray:
    try:
        array = np.array(values, dtype=float)
    except (TypeError, ValueError):
        raise DesignError(f"{what} must be a 3x3 rotation matrix; got {values!r}") from None
    if array.shape != (3, 3) or not np.all(np.isfinite(array)) or np.linalg.det(array) <= 0.0:
        raise DesignError(f"{what} must be a finite 3x3 rotation matrix with a positive determinant")
    if not np.allclose(array @ array.T, np.eye(3), atol=1e-6):
        raise DesignError(f"{what} is not orthonormal (R R^T differs from the identity by more than 1e-6)")
    return nearest_rotation(array)


@dataclass(frozen=True, eq=False)
class TestCube:
    """An ISO 9283 test cube.

    Attributes
    ----------
    centre : numpy.ndarray, shape (3,)
        Centre of the cube (P1), in the robot's length unit.
    edge : float
        Edge length, > 0.
    orientation : numpy.ndarray, shape (3, 3)
        The cube's axes in the world frame (columns); the identity aligns the cube with the world axes.
    """

    # Not a pytest test class, despite the name.
    __test__ = False

    centre: np.ndarray
    edge: float
    orientation: np.ndarray

    def __post_init__(self) -> None:
        centre = _finite_vector(self.centre, "cube centre")
        edge = float(self.edge)
        if not math.isfinite(edge) or edge <= 0.0:
            raise DesignError(f"cube edge must be a finite length > 0; got {self.edge!r}")
        orientation = _rotation(self.orientation, "cube orientation")
        centre.flags.writeable = False
        orientation.flags.writeable = False
        object.__setattr__(self, "centre", centre)
        object.__setattr__(self, "edge", edge)
        object.__setattr__(self, "orientation", orientation)

    def _world(self, unit_points: np.ndarray) -> np.ndarray:
        return self.centre + (0.5 * self.edge * unit_points) @ self.orientation.T

    def corners(self) -> np.ndarray:
        """The eight corners, shape (8, 3)."""
        return self._world(_ALL_CORNERS)

    def measuring_corners(self) -> np.ndarray:
        """The corners C1..C4 of the measuring (diagonal) plane, shape (4, 3)."""
        return self._world(_MEASURING_CORNERS)

    def pose_positions(self) -> np.ndarray:
        """The positions of P1..P5, shape (5, 3)."""
        inward = 1.0 - 2.0 * CORNER_FRACTION  # 10 % of the full diagonal from a corner is 80 % of the half diagonal
        return np.vstack([self.centre, self.centre + inward * (self.measuring_corners() - self.centre)])


@dataclass(frozen=True, eq=False)
class CubePoses:
    """The five measuring poses of a cube, solved by inverse kinematics.

    Attributes
    ----------
    cube : TestCube
    names : tuple of str
        ``("P1", ..., "P5")``.
    positions : numpy.ndarray, shape (5, 3)
        Commanded positions.
    tool_rotation : numpy.ndarray (3, 3) or None
        Commanded tool orientation at every pose; ``None`` when only positions were solved.
    joints : tuple of (numpy.ndarray (n,) or None)
        The solution per pose, ``None`` where the pose is unreachable.
    unreachable : tuple of str
        One message per unreachable pose (empty when all are reached).
    """

    cube: TestCube
    names: tuple[str, ...]
    positions: np.ndarray
    tool_rotation: np.ndarray | None
    joints: tuple[np.ndarray | None, ...]
    unreachable: tuple[str, ...]

    @property
    def reachable(self) -> tuple[int, ...]:
        """0-based indices of the poses that were reached."""
        return tuple(index for index, solution in enumerate(self.joints) if solution is not None)


def _solve(robot, position: np.ndarray, rotation: np.ndarray | None, restarts: int, seed: int, initial):
    try:
        return inverse_kinematics(robot, position, rotation, initial=initial, restarts=restarts, seed=seed), None
    except UnreachablePoseError as error:
        return None, str(error)


def solve_cube_poses(
    robot, cube: TestCube, tool_rotation: np.ndarray | None = None, *, restarts: int = 8, seed: int = 0
) -> CubePoses:
    """Solve P1..P5 of ``cube`` by inverse kinematics at one tool orientation.

    P1 is solved first and its solution seeds P2..P5, so that the five poses lie on one branch of the arm's
    inverse kinematics where it can (a real test also visits them in one configuration).

    Parameters
    ----------
    robot : Robot
    cube : TestCube
    tool_rotation : array_like (3, 3), optional
        Tool orientation at every pose; ``None`` solves positions only.
    restarts, seed : int
        Passed to :func:`robotol.kinematics.inverse_kinematics`.
    """
    rotation = None if tool_rotation is None else _rotation(tool_rotation, "tool orientation")
    positions = cube.pose_positions()
    first, first_message = _solve(robot, positions[0], rotation, restarts, seed, None)
    solutions: list[np.ndarray | None] = [first]
    messages = [first_message]
    for position in positions[1:]:
        solution, message = _solve(robot, position, rotation, restarts, seed, first)
        solutions.append(solution)
        messages.append(message)
    unreachable = tuple(
        f"pose {name} is unreachable: {message}"
        for name, message in zip(POSE_NAMES, messages, strict=True)
        if message is not None
    )
    return CubePoses(
        cube=cube,
        names=POSE_NAMES,
        positions=positions,
        tool_rotation=rotation,
        joints=tuple(solutions),
        unreachable=unreachable,
    )


def largest_reachable_cube(
    robot,
    box_low,
    box_high,
    tool_rotation: np.ndarray | None = None,
    *,
    steps: int = 12,
    restarts: int = 8,
    seed: int = 0,
) -> TestCube:
    """The largest world-aligned cube centred in a box whose five measuring poses the robot reaches.

    The cube starts as the largest one inside the box (edge = the box's shortest side) and its edge is bisected
    ``steps`` times between reached and not reached; the result is the largest edge found reached.

    Parameters
    ----------
    robot : Robot
    box_low, box_high : array_like (3,)
        Opposite corners of an axis-aligned box, ``box_low < box_high`` on every axis.
    tool_rotation : array_like (3, 3), optional
        Tool orientation at every pose; ``None`` solves positions only.
    steps : int
        Bisection steps (the edge is found to within ``2**-steps`` of the box's shortest side).

    Raises
    ------
    DesignError
        For a bad box, or when not even the smallest cube tried is reached (the message gives P1's reason).
    """
    low = _finite_vector(box_low, "box_low")
    high = _finite_vector(box_high, "box_high")
    if np.any(high <= low):
        raise DesignError(f"the box needs box_low < box_high on every axis; got {low.tolist()} and {high.tolist()}")
    if not isinstance(steps, int) or steps < 1:
        raise DesignError(f"steps must be an integer >= 1; got {steps!r}")
    centre = (low + high) / 2.0
    largest = float(np.min(high - low))

    def reached(edge: float) -> CubePoses:
        return solve_cube_poses(robot, TestCube(centre, edge, np.eye(3)), tool_rotation, restarts=restarts, seed=seed)

    if not reached(largest).unreachable:
        return TestCube(centre, largest, np.eye(3))
    good, bad = 0.0, 1.0
    for _ in range(steps):
        middle = (good + bad) / 2.0
        if reached(middle * largest).unreachable:
            bad = middle
        else:
            good = middle
    if good == 0.0:
        smallest = reached(largest * 2.0**-steps)
        raise DesignError(
            f"no cube centred at {np.array2string(centre, precision=6)} is reachable down to edge "
            f"{largest * 2.0**-steps:.6g}: {smallest.unreachable[0]}"
        )
    return TestCube(centre, good * largest, np.eye(3))
