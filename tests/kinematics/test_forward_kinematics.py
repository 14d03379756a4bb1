"""Forward kinematics: closed forms, the paper's Rhino pose, batching and broadcasting, chunking."""

import numpy as np
import pytest
from _kinematics_reference import RHINO_JOINTS_DEG, RHINO_T5, reference_pose

from robotol.errors import KinematicsError
from robotol.kinematics import Robot, forward_kinematics, load_robot


def test_rhino_at_the_paper_joints_gives_the_paper_T5():
    pose = forward_kinematics(load_robot("rhino"), np.radians(RHINO_JOINTS_DEG))
    assert np.max(np.abs(pose.position - RHINO_T5[:, 3])) < 1e-3
    assert np.max(np.abs(pose.rotation - RHINO_T5[:, :3])) < 1e-3


def test_planar_arm_matches_its_closed_form():
    robot = load_robot("planar2")
    rng = np.random.default_rng(1)
    joints = rng.uniform(-np.pi, np.pi, size=(50, 2))
    lengths = rng.normal(0.0, 0.05, size=(50, 2))
    deviations = np.zeros((50, 2, 4))
    deviations[:, :, 2] = lengths
    pose = forward_kinematics(robot, joints, deviations)
    l1, l2 = 10.0 + lengths[:, 0], 8.0 + lengths[:, 1]
    t1, t12 = joints[:, 0], joints.sum(axis=1)
    expected = np.stack([l1 * np.cos(t1) + l2 * np.cos(t12), l1 * np.sin(t1) + l2 * np.sin(t12), 0 * t1], axis=-1)
    np.testing.assert_allclose(pose.position, expected, atol=1e-12)
    np.testing.assert_allclose(pose.rotation[:, 0, 0], np.cos(t12), atol=1e-12)
    np.testing.assert_allclose(pose.rotation[:, 1, 0], np.sin(t12), atol=1e-12)


def test_planar_arm_at_zero_is_stretched_along_x():
    pose = forward_kinematics(load_robot("planar2"), [0.0, 0.0])
    np.testing.assert_allclose(pose.position, [18.0, 0.0, 0.0])
    np.testing.assert_allclose(pose.rotation, np.eye(3))


@pytest.mark.parametrize("name", ["puma560", "rhino", "planar2"])
def test_batched_equals_per_sample_reference(name):
    robot = load_robot(name)
    rng = np.random.default_rng(7)
    joints = rng.uniform(-np.pi, np.pi, size=(4, robot.n_joints))
    deviations = rng.normal(0.0, 0.01, size=(3, 1, robot.n_joints, 4))
    pose = forward_kinematics(robot, joints, deviations)
    assert pose.rotation.shape == (3, 4, 3, 3)
    assert pose.position.shape == (3, 4, 3)
    for b in range(3):
        for p in range(4):
            expected = reference_pose(robot, joints[p], deviations[b, 0])
            np.testing.assert_allclose(pose.matrix()[b, p], expected, atol=1e-12)


def test_modified_convention_and_base_tool_against_reference():
    rng = np.random.default_rng(3)
    tool = np.eye(4)
    tool[:3, 3] = (0.1, -0.2, 0.3)
    angle = 0.4
    tool[:3, :3] = [[np.cos(angle), 0, np.sin(angle)], [0, 1, 0], [-np.sin(angle), 0, np.cos(angle)]]
    base = np.eye(4)
    base[:3, 3] = (1.0, 2.0, 3.0)
    base[:3, :3] = [[0, -1, 0], [1, 0, 0], [0, 0, 1]]
    robot = Robot(
        name="m",
        convention="modified",
        joint_types=("revolute", "prismatic", "revolute"),
        dh=rng.normal(size=(3, 4)),
        joint_limits=np.array([[-3, 3], [0, 1], [-3, 3.0]]),
        base=base,
        tool=tool,
    )
    joints = rng.normal(size=(5, 3))
    pose = forward_kinematics(robot, joints)
    for k in range(5):
        np.testing.assert_allclose(pose.matrix()[k], reference_pose(robot, joints[k]), atol=1e-12)


def test_prismatic_joint_adds_to_d():
    robot = Robot(
        name="slide",
        convention="standard",
        joint_types=("prismatic",),
        dh=np.array([[0.0, 0.5, 0.0, 0.0]]),
        joint_limits=np.array([[0.0, 2.0]]),
    )
    pose = forward_kinematics(robot, [[0.0], [1.25]])
    np.testing.assert_allclose(pose.position, [[0, 0, 0.5], [0, 0, 1.75]])
    np.testing.assert_allclose(pose.rotation, np.broadcast_to(np.eye(3), (2, 3, 3)))


def test_theta_deviation_of_a_prismatic_link_rotates_it():
    robot = Robot(
        name="slide",
        convention="standard",
        joint_types=("prismatic",),
        dh=np.array([[0.0, 0.0, 1.0, 0.0]]),
        joint_limits=np.array([[0.0, 2.0]]),
    )
    deviations = np.array([[[np.pi / 2, 0.0, 0.0, 0.0]]])
    pose = forward_kinematics(robot, [0.3], deviations)
    np.testing.assert_allclose(pose.position, [[0.0, 1.0, 0.3]], atol=1e-15)


def test_chunking_does_not_change_results():
    robot = load_robot("puma560")
    rng = np.random.default_rng(11)
    joints = rng.uniform(-1, 1, size=(6,))
    deviations = rng.normal(0, 1e-3, size=(1001, 6, 4))
    whole = forward_kinematics(robot, joints, deviations)
    chunked = forward_kinematics(robot, joints, deviations, chunk_size=64)
    np.testing.assert_array_equal(whole.rotation, chunked.rotation)
    np.testing.assert_array_equal(whole.position, chunked.position)
    assert whole.position.shape == (1001, 3)


def test_unbatched_call_returns_a_single_pose():
    pose = forward_kinematics(load_robot("puma560"), np.zeros(6))
    assert pose.rotation.shape == (3, 3)
    assert pose.position.shape == (3,)
    assert pose.shape == ()


def test_wrong_joint_count_is_a_kinematics_error():
    with pytest.raises(KinematicsError, match="'puma560' has 6 joints"):
        forward_kinematics(load_robot("puma560"), np.zeros(5))


def test_wrong_deviation_shape_is_a_kinematics_error():
    with pytest.raises(KinematicsError, match=r"deviations must have shape \(\.\.\., 6, 4\)"):
        forward_kinematics(load_robot("puma560"), np.zeros(6), np.zeros((6, 3)))


def test_incompatible_batch_shapes_raise():
    with pytest.raises(ValueError):
        forward_kinematics(load_robot("planar2"), np.zeros((3, 2)), np.zeros((4, 2, 4)))


def test_half_angle_cos_sin_matches_numpy_everywhere():
    from robotol.kinematics.forward import cos_sin

    angles = np.concatenate(
        [
            np.random.default_rng(0).uniform(-100, 100, 100_000),
            np.arange(-16, 17) * np.pi / 4,
            np.arange(-16, 17) * np.pi / 4 + 1e-13,
            [0.0, -0.0, 1e-300, np.pi, -np.pi, 3 * np.pi],
        ]
    )
    cosine, sine = cos_sin(angles)
    assert np.all(np.isfinite(cosine)) and np.all(np.isfinite(sine))
    assert np.max(np.abs(cosine - np.cos(angles))) < 1e-15
    assert np.max(np.abs(sine - np.sin(angles))) < 1e-15


@pytest.mark.parametrize("name", ["puma560", "panda"])
def test_zero_frame_deviations_take_the_constant_frames_and_give_the_same_numbers(name, monkeypatch):
    from robotol.kinematics import forward

    robot = load_robot(name)
    rng = np.random.default_rng(5)
    joints = rng.uniform(-1.0, 1.0, size=(64, robot.n_joints))
    flat = np.zeros((64, robot.parameter_count))
    flat[:, : robot.dh.size] = rng.normal(0.0, 1e-3, size=(64, robot.dh.size))
    table = flat[:, : robot.dh.size].reshape(64, robot.n_joints, -1)
    # The per-sample frame path with explicit zero frames, as every flat deviation vector took it before.
    explicit = forward._tool_columns(robot, joints, table, np.zeros((64, 2, 6)), forward.Scratch())
    seen = []
    original = forward.frame_transforms

    def recording(robot, frames):
        seen.append(frames)
        return original(robot, frames)

    monkeypatch.setattr(forward, "frame_transforms", recording)
    pose = forward_kinematics(robot, joints, flat)
    assert seen and all(frames is None for frames in seen)
    np.testing.assert_array_equal(pose.position, explicit[3].T)
    for column in range(3):
        np.testing.assert_array_equal(pose.rotation[:, :, column], explicit[column].T)
    # A nonzero frame deviation still applies.
    flat[3, robot.dh.size + 2] = 1e-3
    moved = forward_kinematics(robot, joints, flat)
    assert not np.array_equal(moved.position[3], pose.position[3])
    np.testing.assert_array_equal(np.delete(moved.position, 3, axis=0), np.delete(pose.position, 3, axis=0))


def test_kinds_without_deviations_give_the_same_bits_as_varying_rows():
    # A kind whose deviations are zero throughout a chunk is carried as constants (no rows, no cosines); the
    # numbers are those of the varying rows it would otherwise be: one extra sample with every kind perturbed
    # makes every kind vary and must not change the other samples' poses.
    robot = load_robot("stanford")  # a prismatic joint too
    rng = np.random.default_rng(11)
    joints = rng.uniform(-1.0, 1.0, size=(40, robot.n_joints))
    deviations = np.zeros((40, robot.n_joints, 4))
    deviations[:, 1, 2] = rng.normal(0.0, 1e-3, size=40)  # a2 only
    alone = forward_kinematics(robot, joints, deviations)
    extra = rng.normal(0.0, 1e-3, size=(1, robot.n_joints, 4))
    together = forward_kinematics(
        robot, np.vstack([joints, joints[:1]]), np.concatenate([deviations, extra]), chunk_size=10_000
    )
    np.testing.assert_array_equal(together.position[:40], alone.position)
    np.testing.assert_array_equal(together.rotation[:40], alone.rotation)


def test_scratch_arrays_are_reused_from_chunk_to_chunk_with_the_same_numbers():
    from robotol.kinematics.forward import Scratch, cos_sin, frame_columns

    robot = load_robot("puma560")
    rng = np.random.default_rng(2)
    scratch = Scratch()
    first = scratch.array("work", (3, 100))
    assert np.shares_memory(first, scratch.array("work", (3, 50)))  # a smaller chunk: the same memory
    assert scratch.array("work", (3, 200)).shape == (3, 200)  # a larger one grows the buffer
    joints = rng.uniform(-1.0, 1.0, size=(300, 6))
    deviations = rng.normal(0.0, 1e-3, size=(300, robot.parameter_count))
    deviations[:, robot.dh.size :] = 0.0
    fresh = [np.array(column) for column in frame_columns(robot, joints, deviations)]
    shared = Scratch()
    larger = frame_columns(robot, joints, deviations, shared)[3]
    reused = frame_columns(robot, joints[:100], deviations[:100], shared)
    assert np.shares_memory(larger, reused[3])  # the second chunk's result is in the first one's memory
    for column, expected in zip(reused, fresh, strict=True):
        np.testing.assert_array_equal(column, expected[:, :100])
    angles = rng.uniform(-7.0, 7.0, size=(4, 33))
    for with_scratch, without in zip(cos_sin(angles, Scratch()), cos_sin(angles), strict=True):
        np.testing.assert_array_equal(with_scratch, without)


def test_an_empty_batch_gives_empty_frame_columns():
    from robotol.kinematics.forward import frame_columns

    robot = load_robot("puma560")
    columns = frame_columns(robot, np.zeros((0, 6)), np.zeros((0, robot.parameter_count)))
    assert [column.shape for column in columns] == [(3, 0)] * 4
