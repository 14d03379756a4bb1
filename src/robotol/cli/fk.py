"""``robotol fk NAME --joints-deg ...``: the end-effector pose of a robot at given joint values."""

from __future__ import annotations

import argparse

from robotol.cli._arguments import number
from robotol.cli._output import add_format_option, print_json
from robotol.cli.robots import add_chain_options, load_cli_robot
from robotol.errors import KinematicsError


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``fk`` subcommand."""
    parser = subparsers.add_parser(
        "fk",
        help="forward kinematics: the end-effector pose at given joint values",
        description="Print the end-effector pose (rotation matrix, position in the robot's length unit, roll-pitch-yaw "
        "angles in degrees) of a built-in robot, a robot TOML file or a URDF chain at the given joint values. "
        "Revolute joints take degrees, prismatic joints the robot's length unit; values outside the joint limits are "
        "refused.",
    )
    parser.add_argument("robot", metavar="NAME", help="built-in robot name, or path to a robot TOML or URDF file")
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
    add_chain_options(parser)
    add_format_option(parser)
    parser.set_defaults(handler=_run)


def _joint_label(robot, index: int) -> str:
    return f"{index + 1} ({robot.joint_names[index]})" if robot.joint_names else str(index + 1)


def _run(arguments: argparse.Namespace) -> int:
    import numpy as np

    from robotol.kinematics import forward_kinematics, rpy_angles

    robot = load_cli_robot(arguments)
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
            f"joint {_joint_label(robot, index)} of robot {robot.name!r}: --joints-deg value "
            f"{float(values[index])!r} is outside its limits [{low:.10g}, {high:.10g}] {unit}"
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
