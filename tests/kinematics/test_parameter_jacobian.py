"""The parameter Jacobian against central finite differences of forward kinematics."""

import numpy as np
import pytest

from robotol.kinematics import Robot, forward_kinematics, load_robot, parameter_jacobian, rpy_angles

STEP = 1e-6


def finite_differences(robot, joints):
    nominal = forward_kinematics(robot, joints)
    # The flat parameter vector: the table, then the base and tool frame parameters.
    steps = np.eye(robot.parameter_count) * STEP
    plus = forward_kinematics(robot, joints, steps)
    minus = forward_kinematics(robot, joints, -steps)
    position = ((plus.position - minus.position) / (2 * STEP)).T
    d_rotation = (plus.rotation - minus.rotation) / (2 * STEP) @ nominal.rotation.T
    rotation = np.stack([d_rotation[:, 2, 1], d_rotation[:, 0, 2], d_rotation[:, 1, 0]])
    rpy = ((rpy_angles(plus.rotation) - rpy_angles(minus.rotation)) / (2 * STEP)).T
    return position, rotation, rpy


def _prismatic_modified_robot():
    rng = np.random.default_rng(5)
    tool = np.eye(4)
    tool[:3, 3] = (0.05, 0.02, 0.1)
    return Robot(
        name="mixed",
        convention="modified",
        joint_types=("revolute", "prismatic", "revolute", "revolute"),
        dh=rng.normal(0, 0.5, size=(4, 4)),
        joint_limits=np.array([[-3, 3], [0, 1], [-3, 3], [-3, 3.0]]),
        tool=tool,
    )


@pytest.mark.parametrize("robot", [load_robot("puma560"), load_robot("rhino"), _prismatic_modified_robot()])
def test_jacobian_matches_finite_differences(robot):
    joints = np.random.default_rng(2).uniform(-1.2, 1.2, size=robot.n_joints)
    jacobian = parameter_jacobian(robot, joints)
    position, rotation, rpy = finite_differences(robot, joints)
    scale = 1.0 + np.abs(robot.lengths).sum()
    np.testing.assert_allclose(jacobian.position, position, atol=1e-8 * scale)
    np.testing.assert_allclose(jacobian.rotation, rotation, atol=1e-8)
    np.testing.assert_allclose(jacobian.rpy, rpy, atol=1e-7)
    assert jacobian.names == robot.parameter_names()


def test_joint_columns_are_theta_or_d():
    robot = _prismatic_modified_robot()
    jacobian = parameter_jacobian(robot, np.zeros(4))
    assert jacobian.joint_columns == (0, 5, 8, 12)
    assert [jacobian.names[column] for column in jacobian.joint_columns] == ["theta1", "d2", "theta3", "theta4"]


def test_jacobian_is_batched():
    robot = load_robot("puma560")
    joints = np.random.default_rng(3).uniform(-1, 1, size=(2, 3, 6))
    batched = parameter_jacobian(robot, joints)
    assert batched.position.shape == (2, 3, 3, 24 + 12)
    assert batched.rpy.shape == (2, 3, 3, 24 + 12)
    single = parameter_jacobian(robot, joints[1, 2])
    np.testing.assert_allclose(batched.position[1, 2], single.position, atol=1e-15)
    np.testing.assert_allclose(batched.rotation[1, 2], single.rotation, atol=1e-15)
    np.testing.assert_allclose(batched.rpy[1, 2], single.rpy, atol=1e-14)


def test_planar_jacobian_closed_form():
    robot = load_robot("planar2")
    t1, t2 = 0.3, -0.8
    jacobian = parameter_jacobian(robot, [t1, t2])
    names = jacobian.names
    # d p / d theta1 = (-y, x) of the tip; d p / d a2 = unit vector along link 2.
    tip = forward_kinematics(robot, [t1, t2]).position
    np.testing.assert_allclose(jacobian.position[:, names.index("theta1")], [-tip[1], tip[0], 0.0], atol=1e-12)
    np.testing.assert_allclose(jacobian.position[:, names.index("a2")], [np.cos(t1 + t2), np.sin(t1 + t2), 0.0])
    np.testing.assert_allclose(jacobian.rotation[:, names.index("theta2")], [0.0, 0.0, 1.0])
    np.testing.assert_allclose(jacobian.rpy[:, names.index("theta1")], [1.0, 0.0, 0.0], atol=1e-12)
