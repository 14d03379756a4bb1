"""``robotol fk NAME --joints-deg ...``: the end-effector pose of a robot at given joint values."""

from __future__ import annotations

import argparse

import numpy as np

from robotol.cli._arguments import number
from robotol.cli._output import add_format_option, print_json
from robotol.errors import KinematicsError
from robotol.kinematics import forward_kinematics, load_robot, rpy_angles


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``fk`` subcommand."""
    parser = subparsers.add_parser(
        "fk",
        help="forward kinematics: the end-effector pose at given joint values",
        description="Print the end-effector pose (rotation matrix, position in the robot's length unit, roll-pitch-yaw "
        "angles in degrees) of a built-in robot or a robot file at the given joint values. Revolute joints take "
        "degrees, prismatic joints the robot's length unit; values outside the joint limits are refused.",
    )
    parser.add_argument("robot", metavar="NAME", help="built-in robot name or path to a robot TOML file")
    parser.add_argument(
        "--joints-deg",
        dest="joints",
        metavar="J",
        type=number,
        nargs="+",
        required=True,
        help="one value per joint: degrees for a revolute joint, the robot's length unit (robotol robots show NAME) "
        "for a prismatic joint",
    )
    add_format_option(parser)
    parser.set_defaults(handler=_run)


def _run(arguments: argparse.Namespace) -> int:
    robot = load_robot(arguments.robot)
    values = np.array(arguments.joints, dtype=float)
    if values.shape != (robot.n_joints,):
        raise KinematicsError(
            f"robot {robot.name!r} has {robot.n_joints} joints; --joints-deg got {values.size} values"
        )
    joints = robot.joints_from_degrees(values)
    robot.check_joints(joints)  # NaN or infinite values: one line, not a NaN pose
    outside = robot.joints_outside_limits(joints)
    if outside.size:
        index = int(outside[0])
        low, high = robot.joint_limits[index]
        unit = robot.length_unit if robot.prismatic[index] else "deg"
        if not robot.prismatic[index]:
            low, high = np.degrees(low), np.degrees(high)
        raise KinematicsError(
            f"joint {index + 1} of robot {robot.name!r}: --joints-deg value {float(values[index])!r} is outside its "
            f"limits [{low:.10g}, {high:.10g}] {unit}"
        )
    pose = forward_kinematics(robot, joints)
    rpy_deg = np.degrees(rpy_angles(pose.rotation))
    if arguments.format == "json":
        print_json(
            {
                "robot": robot.name,
                "length_unit": robot.length_unit,
                "R": pose.rotation.tolist(),
                "p": pose.position.tolist(),
                "rpy_deg": rpy_deg.tolist(),
            }
        )
        return 0
    lines = [f"robot: {robot.name}", "R:"]
    lines += ["  " + " ".join(f"{value:10.6f}" for value in row) for row in pose.rotation]
    lines.append(f"p ({robot.length_unit}): " + " ".join(f"{value:.6f}" for value in pose.position))
    lines.append("rpy (deg): " + " ".join(f"{value:.6f}" for value in rpy_deg) + "  (R = Rz(phi) Ry(Gamma) Rx(psi))")
    print("\n".join(lines))
    return 0
