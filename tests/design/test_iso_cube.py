"""The ISO 9283 test cube: its five poses from the cube's geometry, their inverse kinematics, the largest cube."""

import itertools
import math

import numpy as np
import pytest

from robotol.design import TestCube, largest_reachable_cube, solve_cube_poses
from robotol.errors import DesignError, RobotolError
from robotol.kinematics import forward_kinematics, load_robot
from robotol.kinematics.metrics import rotation_from_rpy


def _rotation_about(axis, angle):
    axis = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    cross = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + math.sin(angle) * cross + (1 - math.cos(angle)) * cross @ cross


def test_unit_cube_poses_by_hand():
    # Edge 1 at the origin: the space diagonal is sqrt 3 and 10 % of it from a corner (+-0.5 each coordinate)
    # is 0.1 of the way to the opposite corner, so each coordinate moves from 0.5 to 0.4.
    positions = TestCube([0, 0, 0], 1.0, np.eye(3)).pose_positions()
    expected = [[0, 0, 0], [-0.4, -0.4, -0.4], [0.4, -0.4, -0.4], [0.4, 0.4, 0.4], [-0.4, 0.4, 0.4]]
    np.testing.assert_allclose(positions, expected, atol=1e-15)


def test_rotated_cube_poses_follow_the_standards_construction():
    centre = np.array([0.3, -0.2, 0.7])
    edge = 0.25
    orientation = _rotation_about([1, 2, 3], 0.7)
    cube = TestCube(centre, edge, orientation)
    positions = cube.pose_positions()
    # The cube's corners from its geometry: centre plus half an edge along each of its axes, either way.
    corners = [centre + 0.5 * edge * orientation @ np.array(signs) for signs in itertools.product((-1, 1), repeat=3)]
    assert np.allclose(positions[0], centre)
    used = []
    for point in positions[1:]:
        # Each of P2..P5 is 10 % of the space diagonal from one corner, on the diagonal towards the opposite corner.
        distances = [np.linalg.norm(point - corner) for corner in corners]
        nearest = int(np.argmin(distances))
        assert distances[nearest] == pytest.approx(0.1 * math.sqrt(3) * edge, rel=1e-12)
        opposite = 2 * centre - corners[nearest]
        along = (point - corners[nearest]) / np.linalg.norm(opposite - corners[nearest])
        np.testing.assert_allclose(along * np.linalg.norm(opposite - corners[nearest]), point - corners[nearest])
        np.testing.assert_allclose(np.cross(point - corners[nearest], opposite - corners[nearest]), 0, atol=1e-14)
        used.append(corners[nearest])
    # The four corners span one diagonal plane through the centre: a rectangle of sides edge and edge sqrt 2.
    used = np.array(used)
    normal = np.cross(used[1] - used[0], used[3] - used[0])
    for point in (*used, centre, *positions):
        assert abs(np.dot(point - used[0], normal)) < 1e-12
    sides = sorted(np.linalg.norm(used[(index + 1) % 4] - used[index]) for index in range(4))
    np.testing.assert_allclose(sides, [edge, edge, edge * math.sqrt(2), edge * math.sqrt(2)], rtol=1e-12)
    assert len({tuple(np.round(corner, 12)) for corner in used}) == 4


@pytest.mark.parametrize(
    ("centre", "edge", "orientation", "message"),
    [
        ([0, 0], 1.0, np.eye(3), "3 finite numbers"),
        ([0, 0, math.nan], 1.0, np.eye(3), "3 finite numbers"),
        ([0, 0, 0], 0.0, np.eye(3), "edge must be a finite length > 0"),
        ([0, 0, 0], -1.0, np.eye(3), "edge must be a finite length > 0"),
        ([0, 0, 0], math.inf, np.eye(3), "edge must be a finite length > 0"),
        ([0, 0, 0], 1.0, 2 * np.eye(3), "not orthonormal"),
        ([0, 0, 0], 1.0, -np.eye(3), "positive determinant"),
    ],
)
def test_bad_cube_is_a_one_line_error(centre, edge, orientation, message):
    with pytest.raises(DesignError, match=message) as raised:
        TestCube(centre, edge, orientation)
    assert "\n" not in str(raised.value)


def test_cube_poses_are_solved_at_the_tool_orientation():
    robot = load_robot("puma560")
    rotation = rotation_from_rpy(0.0, math.pi, 0.0)
    solved = solve_cube_poses(robot, TestCube([0.5, 0.0, 0.2], 0.15, np.eye(3)), rotation)
    assert solved.unreachable == () and solved.reachable == (0, 1, 2, 3, 4)
    pose = forward_kinematics(robot, np.stack(solved.joints))
    np.testing.assert_allclose(pose.position, solved.positions, atol=1e-5)
    np.testing.assert_allclose(pose.rotation, np.broadcast_to(rotation, (5, 3, 3)), atol=1e-5)


def test_unreachable_poses_are_reported_not_raised():
    robot = load_robot("puma560")
    solved = solve_cube_poses(robot, TestCube([0.9, 0.0, 0.0], 0.4, np.eye(3)), restarts=2)
    assert solved.unreachable and all("unreachable" in message for message in solved.unreachable)
    assert len(solved.reachable) + len(solved.unreachable) == 5
    for index in range(5):
        assert (solved.joints[index] is None) == (index not in solved.reachable)


def test_largest_reachable_cube_is_reached_and_inside_the_box():
    robot = load_robot("puma560")
    rotation = rotation_from_rpy(0.0, math.pi, 0.0)
    low, high = np.array([0.3, -0.3, -0.2]), np.array([0.7, 0.3, 0.4])
    cube = largest_reachable_cube(robot, low, high, rotation, steps=6, restarts=2)
    assert 0 < cube.edge <= 0.4
    assert np.all(cube.corners() >= low - 1e-12) and np.all(cube.corners() <= high + 1e-12)
    assert solve_cube_poses(robot, cube, rotation, restarts=2).unreachable == ()


def test_largest_cube_rejects_a_bad_or_unreachable_box():
    robot = load_robot("puma560")
    with pytest.raises(DesignError, match="box_low < box_high"):
        largest_reachable_cube(robot, [0, 0, 0], [1, 0, 1])
    with pytest.raises(RobotolError, match="no cube centred"):
        largest_reachable_cube(robot, [5, 5, 5], [6, 6, 6], steps=2, restarts=0)
