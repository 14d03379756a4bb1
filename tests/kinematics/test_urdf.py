"""URDF robots: forward kinematics of published URDFs against pinocchio, the UR5 URDF against the UR5 DH table,
the parameter Jacobian of the joint-placement parameters against finite differences, and hostile files."""

from pathlib import Path

import numpy as np
import pytest

from robotol.errors import RobotFileError
from robotol.kinematics import forward_kinematics, inverse_kinematics, load_robot, parameter_jacobian
from robotol.kinematics.placement import rotations_from_rpy
from robotol.kinematics.urdf import load_urdf, parse_urdf, read_urdf

DATA = Path(__file__).parents[1] / "data" / "urdf"
PUBLISHED = [("ur5_robot.urdf", "tool0"), ("panda.urdf", "panda_hand_tcp"), ("so100.urdf", None)]


def _pinocchio_poses(path, tip, robot, joints):
    # The independent implementation (test-only); CI's lowest-versions run cannot install it (its wheels need numpy 2).
    pinocchio = pytest.importorskip("pinocchio", reason="pinocchio (pip install pin) is not installed")
    model = pinocchio.buildModelFromUrdf(str(path))
    data = model.createData()
    frame = model.getFrameId(tip)
    rotations, positions = [], []
    for sample in joints:
        configuration = pinocchio.neutral(model)
        for index, name in enumerate(robot.joint_names):
            configuration[model.joints[model.getJointId(name)].idx_q] = sample[index]
        pinocchio.framesForwardKinematics(model, data, configuration)
        rotations.append(data.oMf[frame].rotation.copy())
        positions.append(data.oMf[frame].translation.copy())
    return np.array(rotations), np.array(positions)


@pytest.mark.parametrize(("file", "tip"), PUBLISHED)
def test_published_urdf_matches_pinocchio(file, tip):
    robot = load_urdf(DATA / file, tip_link=tip)
    tip = tip or read_urdf(DATA / file).leaves[0]
    joints = np.random.default_rng(4).uniform(robot.joint_limits[:, 0], robot.joint_limits[:, 1], (20, robot.n_joints))
    pose = forward_kinematics(robot, joints)
    rotation, position = _pinocchio_poses(DATA / file, tip, robot, joints)
    np.testing.assert_allclose(pose.position, position, rtol=0, atol=1e-12)
    np.testing.assert_allclose(pose.rotation, rotation, rtol=0, atol=1e-12)


def test_ur5_urdf_and_dh_table_give_the_same_tool_point():
    urdf = load_urdf(DATA / "ur5_robot.urdf", tip_link="tool0")
    dh = load_robot("ur5")
    joints = np.random.default_rng(5).uniform(-np.pi, np.pi, (50, 6))
    # ROS's base_link is the DH base frame turned half a turn about z (the file's base_link-base_fixed_joint).
    turn = rotations_from_rpy(0.0, 0.0, np.pi)
    np.testing.assert_allclose(
        forward_kinematics(urdf, joints).position,
        forward_kinematics(dh, joints).position @ turn.T,
        rtol=0,
        atol=1e-9,
    )


def test_merged_fixed_joints_and_leaves():
    tree = read_urdf(DATA / "ur5_robot.urdf")
    assert tree.root == "world"
    with pytest.raises(RobotFileError, match=r"3 leaf links \(ee_link, base, tool0\)"):
        load_urdf(DATA / "ur5_robot.urdf")
    with pytest.raises(RobotFileError, match="base_link 'nowhere' is not a link of the file"):
        load_urdf(DATA / "ur5_robot.urdf", base_link="nowhere")
    with pytest.raises(RobotFileError, match="link 'tool0' is not an ancestor of link 'base_link'"):
        load_urdf(DATA / "ur5_robot.urdf", base_link="tool0", tip_link="base_link")
    robot = load_urdf(DATA / "ur5_robot.urdf", base_link="base_link", tip_link="ee_link")
    assert robot.joint_names[0] == "shoulder_pan_joint" and robot.n_joints == 6
    np.testing.assert_allclose(robot.tool[:3, 3], [0.0, 0.0823, 0.0])
    in_millimetres = load_urdf(DATA / "ur5_robot.urdf", tip_link="tool0", length_unit="mm")
    joints = np.full(6, 0.3)
    np.testing.assert_allclose(
        forward_kinematics(in_millimetres, joints).position,
        1000 * forward_kinematics(load_urdf(DATA / "ur5_robot.urdf", tip_link="tool0"), joints).position,
        atol=1e-9,
    )


def _finite_differences(robot, joints, step=1e-6):
    steps = np.eye(robot.parameter_count) * step
    nominal = forward_kinematics(robot, joints)
    plus, minus = forward_kinematics(robot, joints, steps), forward_kinematics(robot, joints, -steps)
    position = ((plus.position - minus.position) / (2 * step)).T
    d_rotation = (plus.rotation - minus.rotation) / (2 * step) @ nominal.rotation.T
    return position, np.stack([d_rotation[:, 2, 1], d_rotation[:, 0, 2], d_rotation[:, 1, 0]])


PRISMATIC_URDF = """<robot name="slide">
  <link name="a"/><link name="b"/><link name="c"/><link name="d"/>
  <joint name="turn" type="continuous"><parent link="a"/><child link="b"/>
    <origin xyz="0.1 0.2 0.3" rpy="0.3 -0.4 0.5"/><axis xyz="0.6 0 0.8"/></joint>
  <joint name="slide" type="prismatic"><parent link="b"/><child link="c"/>
    <origin xyz="0 0.4 0" rpy="0 1.2 0"/><axis xyz="0 1 0"/><limit lower="-0.2" upper="0.5"/></joint>
  <joint name="flange" type="fixed"><parent link="c"/><child link="d"/><origin xyz="0.05 0 0.1" rpy="0.1 0 0"/></joint>
</robot>"""


@pytest.mark.parametrize(
    "robot",
    [load_urdf(DATA / "panda.urdf", tip_link="panda_hand_tcp"), parse_urdf(PRISMATIC_URDF, origin="slide")],
    ids=["panda", "prismatic"],
)
def test_urdf_jacobian_matches_finite_differences(robot):
    if not hasattr(robot, "n_joints"):
        from robotol.kinematics.urdf import robot_from_urdf

        robot = robot_from_urdf(robot)
    joints = np.random.default_rng(6).uniform(robot.joint_limits[:, 0], robot.joint_limits[:, 1])
    jacobian = parameter_jacobian(robot, joints)
    position, rotation = _finite_differences(robot, joints)
    np.testing.assert_allclose(jacobian.position, position, atol=1e-8)
    np.testing.assert_allclose(jacobian.rotation, rotation, atol=1e-8)
    assert jacobian.names == robot.parameter_names()
    assert [jacobian.names[column] for column in jacobian.joint_columns][:1] == [f"{robot.joint_names[0]}.offset_deg"]


def test_urdf_deviations_broadcast_and_chunk():
    robot = load_urdf(DATA / "panda.urdf", tip_link="panda_hand_tcp")
    rng = np.random.default_rng(7)
    joints = rng.uniform(-1, 1, (4, 7))
    deviations = rng.normal(0, 1e-3, (3, 1, robot.parameter_count))
    batched = forward_kinematics(robot, joints, deviations, chunk_size=1)
    assert batched.shape == (3, 4)
    for sample in range(3):
        for pose in range(4):
            single = forward_kinematics(robot, joints[pose], deviations[sample, 0])
            np.testing.assert_allclose(batched.position[sample, pose], single.position, atol=1e-15)
            np.testing.assert_allclose(batched.rotation[sample, pose], single.rotation, atol=1e-15)


def test_inverse_kinematics_of_a_urdf_arm():
    robot = load_urdf(DATA / "ur5_robot.urdf", tip_link="tool0")
    target = forward_kinematics(robot, np.array([0.3, -1.0, 1.2, -0.5, 0.8, 0.1]))
    solution = inverse_kinematics(robot, target.position, target.rotation, seed=1)
    reached = forward_kinematics(robot, solution)
    np.testing.assert_allclose(reached.position, target.position, atol=1e-6)
    np.testing.assert_allclose(reached.rotation, target.rotation, atol=1e-5)


def _write(tmp_path, text, name="robot.urdf"):
    path = tmp_path / name
    path.write_text(text)
    return path


ARM = """<robot name="arm"><link name="a"/><link name="b"/>
<joint name="j" type="{type}"><parent link="{parent}"/><child link="b"/><origin xyz="{xyz}"/>
<axis xyz="0 0 1"/><limit lower="-1" upper="1"/>{extra}</joint></robot>"""


def _arm(type="revolute", parent="a", xyz="0 0 0.1", extra=""):
    return ARM.format(type=type, parent=parent, xyz=xyz, extra=extra)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        (
            '<?xml version="1.0"?><!DOCTYPE r [<!ENTITY a "aaaaaaaaaa"><!ENTITY b "&a;&a;&a;&a;&a;&a;">]>'
            "<robot name='&b;'/>",
            "declares a DTD",
        ),
        ('<?xml version="1.0"?><!DOCTYPE r [<!ENTITY x SYSTEM "file:///etc/passwd">]><robot name="&x;"/>', "DTD"),
        (_arm(xyz="nan 0 0"), r"joint 'j': origin xyz: expected finite numbers, got 'nan 0 0'"),
        (_arm(parent="ghost"), "joint 'j': parent link 'ghost' is not declared"),
        (_arm(type="hinge"), "joint 'j': unknown joint type 'hinge'"),
        (_arm(type="floating"), "joint 'j': a floating joint is on the chain"),
        (_arm(type="planar"), "joint 'j': a planar joint is on the chain"),
        (_arm(extra='<mimic joint="k"/>'), "joint 'j': mimics joint 'k'"),
        (
            """<robot name="loop"><link name="a"/><link name="b"/><link name="c"/>
            <joint name="j" type="fixed"><parent link="b"/><child link="c"/></joint>
            <joint name="k" type="fixed"><parent link="c"/><child link="b"/></joint></robot>""",
            "the joints form a loop",
        ),
        ("<robot name='x'><link name='a'>", "invalid XML"),
        (
            "<robot xmlns:xacro='http://wiki.ros.org/xacro'><xacro:macro name='m'/><link name='a'/></robot>",
            "expand it first",
        ),
    ],
    ids=[
        "entity-expansion",
        "external-entity",
        "nan-origin",
        "missing-parent",
        "unknown-type",
        "floating",
        "planar",
        "mimic",
        "loop",
        "broken-xml",
        "xacro-macro",
    ],
)
def test_hostile_urdf_is_a_one_line_error(tmp_path, text, message):
    path = _write(tmp_path, text)
    with pytest.raises(RobotFileError, match=message) as caught:
        load_urdf(path)
    assert "\n" not in str(caught.value) and str(path) in str(caught.value)


def test_huge_and_xacro_files_are_refused(tmp_path):
    huge = tmp_path / "huge.urdf"
    with huge.open("wb") as stream:
        stream.truncate(100 * 2**20)  # sparse: 100 MB on paper; only the bound plus one byte is read
    with pytest.raises(RobotFileError, match="larger than 16 MiB"):
        load_urdf(huge)
    with pytest.raises(RobotFileError, match="is a xacro file; expand it first"):
        load_urdf(_write(tmp_path, _arm(), name="arm.urdf.xacro"))


def test_mesh_paths_are_never_opened(tmp_path):
    text = _arm().replace(
        '<link name="b"/>', '<link name="b"><visual><geometry><mesh filename="/dev/zero"/></geometry></visual></link>'
    )
    robot = load_urdf(_write(tmp_path, text))
    assert robot.joint_names == ("j",)
