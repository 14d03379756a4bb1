"""Identifiability: no-effect parameters, duplicates and longer dependencies over the poses, on arms where the
answer is known in closed form."""

import numpy as np

from robotol.analysis.identifiability import identifiability
from robotol.evaluate import joint_poses
from robotol.kinematics import load_robot
from robotol.kinematics.urdf import parse_urdf, robot_from_urdf

# One revolute joint about z whose axis passes through (1, 0, 0), and a tip 0.5 further along x.
SWING = """<robot name="swing"><link name="a"/><link name="b"/><link name="tip"/>
<joint name="j" type="continuous"><parent link="a"/><child link="b"/><origin xyz="1 0 0"/><axis xyz="0 0 1"/></joint>
<joint name="flange" type="fixed"><parent link="b"/><child link="tip"/><origin xyz="0.5 0 0"/></joint></robot>"""


def _swing_poses():
    robot = robot_from_urdf(parse_urdf(SWING, origin="swing"))
    return robot, joint_poses(robot, np.radians([[0.0], [40.0], [100.0], [-70.0]]))


def test_a_rotation_difference_is_a_translation():
    # Rotations about z through the origin (base yaw) and through (1, 0, 0) (the joint) differ by a constant
    # translation along z x (1, 0, 0) = y: {base.y, base.yaw_deg, j.offset_deg} is dependent, no two parallel.
    robot, poses = _swing_poses()
    found = identifiability(robot, ["base.y", "base.yaw_deg", "j.offset_deg", "base.x"], poses)
    assert found.no_effect == ()
    assert found.redundant == (("base.y", "base.yaw_deg", "j.offset_deg"),)
    assert found.rank == 3 and found.equations == 12 and not found.underdetermined


def test_duplicates_and_no_effect():
    robot, poses = _swing_poses()
    found = identifiability(robot, ["j.offset_deg", "j.yaw_deg", "tool.roll_deg", "j.z", "base.z"], poses)
    assert found.no_effect == ("tool.roll_deg",)
    assert found.redundant == (("j.offset_deg", "j.yaw_deg"), ("j.z", "base.z"))
    assert found.flagged == ("j.offset_deg", "j.yaw_deg", "tool.roll_deg", "j.z", "base.z")
    # The tool's roll turns the tool frame: it matters for the orientation.
    both = identifiability(robot, ["tool.roll_deg", "j.x"], poses, ["position", "orientation"])
    assert both.no_effect == () and both.redundant == ()


def test_dh_base_yaw_duplicates_the_first_joint_and_rhino_theta5_has_no_effect():
    planar = load_robot("planar2")
    poses = joint_poses(planar, np.radians([[0.0, 0.0], [30.0, 60.0], [-45.0, 90.0]]))
    found = identifiability(planar, ["theta1", "a1", "theta2", "base.yaw_deg"], poses)
    assert found.redundant == (("theta1", "base.yaw_deg"),)
    rhino = load_robot("rhino")
    poses = joint_poses(rhino, np.radians([[0.0, 10.0, 20.0, 30.0, 40.0], [10.0, -20.0, 50.0, 10.0, -30.0]]))
    assert identifiability(rhino, ["theta4", "theta5"], poses).no_effect == ("theta5",)


def test_too_few_poses_say_so_instead_of_calling_everything_redundant():
    robot = load_robot("puma560")
    poses = joint_poses(robot, np.radians([[0.0, 10.0, 20.0, 30.0, 40.0, 50.0]]))
    parameters = ["theta1", "theta2", "theta3", "d2", "a2", "a3"]
    found = identifiability(robot, parameters, poses)
    assert found.redundant == () and found.underdetermined and found.equations == 3
    assert "add poses for a full check" in found.lines()[-1]


def test_memory_stays_linear_in_the_poses():
    # The full SVD of the (3P, F) Jacobian stack built a 3P x 3P matrix: 14 GB of peak memory at 10,000 poses.
    import tracemalloc

    puma = load_robot("puma560")
    joints = np.random.default_rng(0).uniform(-1.0, 1.0, size=(3000, puma.n_joints))
    poses = joint_poses(puma, joints)
    tracemalloc.start()
    try:
        found = identifiability(puma, ["theta1", "theta2", "a2", "d3", "base.yaw_deg"], poses)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert found.redundant == (("theta1", "base.yaw_deg"),)
    assert peak < 64 * 2**20, f"peak {peak / 2**20:.0f} MiB for 3,000 poses"
