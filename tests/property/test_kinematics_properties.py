"""Properties of the kinematics (hypothesis): rotations, batching, metrics, Jacobian, IK round trips."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from scipy.spatial.transform import Rotation

from robotol.kinematics import (
    Robot,
    forward_kinematics,
    inverse_kinematics,
    load_robot,
    parameter_jacobian,
    position_error,
    rotation_angle,
    rpy_angles,
)

SETTINGS = settings(max_examples=40, deadline=None, derandomize=True)
finite = st.floats(-3.0, 3.0, allow_nan=False, allow_infinity=False)


@st.composite
def robots(draw):
    n = draw(st.integers(1, 7))
    joint_types = tuple(draw(st.sampled_from(["revolute", "prismatic"])) for _ in range(n))
    dh = draw(arrays(float, (n, 4), elements=finite))
    return Robot(
        name="random",
        convention=draw(st.sampled_from(["standard", "modified"])),
        joint_types=joint_types,
        dh=dh,
        joint_limits=np.tile([-np.pi, np.pi], (n, 1)),
    )


@st.composite
def robot_and_batch(draw):
    robot = draw(robots())
    samples = draw(st.integers(1, 5))
    joints = draw(arrays(float, (samples, robot.n_joints), elements=finite))
    deviations = draw(arrays(float, (samples, robot.n_joints, 4), elements=st.floats(-0.1, 0.1)))
    return robot, joints, deviations


@SETTINGS
@given(robot_and_batch())
def test_rotations_are_orthonormal_with_determinant_one(case):
    robot, joints, deviations = case
    rotation = forward_kinematics(robot, joints, deviations).rotation
    identity = np.broadcast_to(np.eye(3), rotation.shape)
    np.testing.assert_allclose(rotation @ np.swapaxes(rotation, -1, -2), identity, atol=1e-12)
    np.testing.assert_allclose(np.linalg.det(rotation), 1.0, atol=1e-12)


@SETTINGS
@given(robot_and_batch())
def test_batch_equals_a_loop_over_samples(case):
    robot, joints, deviations = case
    batched = forward_kinematics(robot, joints[None, :, :], deviations[:, None, :, :])
    for b in range(deviations.shape[0]):
        for p in range(joints.shape[0]):
            single = forward_kinematics(robot, joints[p], deviations[b])
            np.testing.assert_allclose(batched.rotation[b, p], single.rotation, atol=1e-13)
            np.testing.assert_allclose(batched.position[b, p], single.position, atol=1e-13)


@SETTINGS
@given(robot_and_batch(), st.floats(1e-7, 1e-5))
def test_jacobian_predicts_small_deviations(case, size):
    robot, joints, deviations = case
    joints = joints[0]
    delta = deviations[0] / 0.1 * size
    nominal = forward_kinematics(robot, joints)
    moved = forward_kinematics(robot, joints, delta)
    jacobian = parameter_jacobian(robot, joints)
    table = robot.dh.size  # the deviations cover the table columns, not the frame parameters
    predicted = jacobian.position[:, :table] @ delta.reshape(-1)
    scale = 1.0 + np.abs(robot.dh[:, 1:3]).sum() + np.abs(joints).sum()
    # First order: the remainder is O(size^2).
    np.testing.assert_allclose(moved.position - nominal.position, predicted, atol=50 * scale * size**2 + 1e-13)
    angle = rotation_angle(nominal.rotation, moved.rotation)
    assert abs(angle - np.linalg.norm(jacobian.rotation[:, :table] @ delta.reshape(-1))) <= 50 * size**2 + 1e-13


@SETTINGS
@given(arrays(float, (3,), elements=st.floats(-3.0, 3.0)), arrays(float, (3,), elements=st.floats(-1.0, 1.0)))
def test_rotation_angle_is_a_symmetric_metric_matching_axis_angle(rpy, axis):
    first = Rotation.from_euler("ZYX", rpy).as_matrix()
    step = Rotation.from_rotvec(axis).as_matrix()
    second = first @ step
    angle = np.linalg.norm(axis)
    assert np.isclose(rotation_angle(first, second), angle, rtol=1e-9, atol=1e-12)
    assert np.isclose(rotation_angle(second, first), rotation_angle(first, second), rtol=1e-12, atol=1e-15)
    # rpy_angles inverts Rz(phi) Ry(Gamma) Rx(psi), the same as scipy's intrinsic "ZYX".
    np.testing.assert_allclose(Rotation.from_euler("ZYX", rpy_angles(first)).as_matrix(), first, atol=1e-12)


ARMS = [load_robot(name) for name in ("puma560", "rhino", "stanford", "ur5", "panda")]


@settings(max_examples=15, deadline=None, derandomize=True)
@given(st.sampled_from(ARMS), st.integers(0, 2**31 - 1))
def test_inverse_kinematics_round_trip(robot, draw_seed):
    low, high = robot.joint_limits.T
    # Stay a little inside the limits so the target is not on a joint stop.
    margin = 0.05 * (high - low)
    joints = np.random.default_rng(draw_seed).uniform(low + margin, high - margin)
    target = forward_kinematics(robot, joints)
    solved = inverse_kinematics(robot, target.position, target.rotation, seed=draw_seed)
    reached = forward_kinematics(robot, solved)
    assert np.all(solved >= low) and np.all(solved <= high)
    assert position_error(target.position, reached.position) < 1e-5
    assert rotation_angle(target.rotation, reached.rotation) < 1e-5
