"""``robotol robots list`` and ``robotol robots show NAME``: the built-in robots and their DH tables; ``robotol
robots show FILE.urdf [--base LINK --tip LINK]``: a URDF chain's joints, placements, axes and limits."""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

from robotol.cli._output import add_format_option, print_json
from robotol.errors import UnknownNameError

if TYPE_CHECKING:
    from robotol.kinematics import Robot


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``robots`` subcommand."""
    parser = subparsers.add_parser(
        "robots",
        help="list the built-in robots or show one robot's DH table",
        description="robots list: the built-in robots with their joint counts, conventions and sources. robots show "
        "NAME: one robot's DH table with units, joint limits and provenance (NAME is a built-in robot or a robot "
        "TOML file; docs/robot-files.md describes the format).",
    )
    actions = parser.add_subparsers(dest="robots_action", metavar="ACTION")
    listing = actions.add_parser("list", help="list the built-in robots")
    add_format_option(listing)
    listing.set_defaults(handler=_list)
    show = actions.add_parser("show", help="show a robot's DH table or URDF chain with units and source")
    show.add_argument("robot", metavar="NAME", help="built-in robot name, or path to a robot TOML or URDF file")
    add_chain_options(show)
    add_format_option(show)
    show.set_defaults(handler=_show)
    parser.set_defaults(handler=_missing_action)


def add_chain_options(parser: argparse.ArgumentParser) -> None:
    """The ``--base`` and ``--tip`` links choosing a URDF file's chain."""
    parser.add_argument("--base", metavar="LINK", help="URDF: the chain's base link (default: the root link)")
    parser.add_argument("--tip", metavar="LINK", help="URDF: the chain's tip link (default: the single leaf link)")


def load_cli_robot(arguments: argparse.Namespace) -> Robot:
    """The robot named by ``arguments.robot``, with ``--base`` / ``--tip`` for a URDF file."""
    from robotol.kinematics import load_robot

    return load_robot(arguments.robot, base_link=arguments.base, tip_link=arguments.tip)


def _missing_action(arguments: argparse.Namespace) -> int:
    raise UnknownNameError(
        "robots needs an action: list or show (usage: robotol robots list | robotol robots show NAME)"
    )


def _number(value: float) -> str:
    return f"{value:.10g}"


def _list(arguments: argparse.Namespace) -> int:
    from robotol.kinematics import builtin_robot_names, load_robot

    robots = [load_robot(name) for name in builtin_robot_names()]
    if arguments.format == "json":
        print_json(
            [
                {
                    "name": robot.name,
                    "joints": robot.n_joints,
                    "joint_types": list(robot.joint_types),
                    "convention": robot.convention,
                    "length_unit": robot.length_unit,
                    "description": robot.description,
                }
                for robot in robots
            ]
        )
        return 0
    rows = [("NAME", "JOINTS", "CONVENTION", "UNIT", "DESCRIPTION")]
    for robot in robots:
        kinds = "".join("P" if kind == "prismatic" else "R" for kind in robot.joint_types)
        rows.append((robot.name, f"{robot.n_joints} ({kinds})", robot.convention, robot.length_unit, robot.description))
    print(_table(rows))
    return 0


def _table(rows: Sequence[tuple[str, ...]]) -> str:
    widths = [max(len(row[column]) for row in rows) for column in range(len(rows[0]))]
    lines = ["  ".join(cell.ljust(width) for cell, width in zip(row, widths, strict=True)).rstrip() for row in rows]
    return "\n".join(lines)


def _limits_record(joint_type: str, limits: Any) -> dict[str, list[float]]:
    import numpy as np

    if joint_type == "revolute":
        return {"limits_deg": [float(value) for value in np.degrees(limits)]}
    return {"limits": [float(value) for value in limits]}


def _described(robot: Robot, **fields: Any) -> dict[str, Any]:
    """The JSON of ``robots show``: the robot's description, then ``fields``, then its base and tool."""
    return {
        "name": robot.name,
        "description": robot.description,
        "source": robot.source,
        "convention": robot.convention,
        "length_unit": robot.length_unit,
        **fields,
        "base": robot.base.tolist(),
        "tool": robot.tool.tolist(),
    }


def _link_records(robot: Robot) -> list[dict[str, Any]]:
    import numpy as np

    records = []
    for index, (joint_type, row, limits) in enumerate(
        zip(robot.joint_types, robot.dh, robot.joint_limits, strict=True)
    ):
        record: dict[str, Any] = {
            "joint": index + 1,
            "type": joint_type,
            "theta_offset_deg": float(np.degrees(row[0])),
            "d": float(row[1]),
            "a": float(row[2]),
            "alpha_deg": float(np.degrees(row[3])),
        }
        record.update(_limits_record(joint_type, limits))
        records.append(record)
    return records


def _urdf_records(robot: Robot) -> list[dict[str, Any]]:
    import numpy as np

    assert robot.axes is not None  # a URDF robot has its joint axes (Robot checks it)
    records = []
    for name, joint_type, row, axis, limits in zip(
        robot.joint_names, robot.joint_types, robot.dh, robot.axes, robot.joint_limits, strict=True
    ):
        record: dict[str, Any] = {
            "joint": name,
            "type": joint_type,
            "xyz": [float(value) for value in row[0:3]],
            "rpy_deg": [float(value) for value in np.degrees(row[3:6])],
            "axis": [float(value) for value in axis],
        }
        record.update(_limits_record(joint_type, limits))
        records.append(record)
    return records


def _show_urdf(robot: Robot, arguments: argparse.Namespace) -> int:
    import numpy as np

    joints = _urdf_records(robot)
    if arguments.format == "json":
        print_json(_described(robot, joints=joints, parameters=list(robot.parameter_names())))
        return 0
    unit = robot.length_unit
    rows = [("joint", "type", f"xyz ({unit})", "rpy (deg)", "axis", "limits")]
    for joint in joints:
        if joint["type"] == "revolute":
            limits = "[{}, {}] deg".format(*(_number(value) for value in joint["limits_deg"]))
        else:
            limits = "[{}, {}] {}".format(*(_number(value) for value in joint["limits"]), unit)
        rows.append(
            (
                joint["joint"],
                joint["type"],
                " ".join(_number(value) for value in joint["xyz"]),
                " ".join(_number(value) for value in joint["rpy_deg"]),
                " ".join(_number(value) for value in joint["axis"]),
                limits,
            )
        )
    lines = [
        f"robot: {robot.name}",
        f"description: {robot.description}",
        "convention: URDF chain: T_i = Trans(xyz) Rz(yaw) Ry(pitch) Rx(roll) Rot(axis, q_i) (fixed joints merged)",
        f"length unit: {unit}; angles in degrees",
        f"source: {robot.source}",
        "",
        _table(rows),
    ]
    if not np.array_equal(robot.tool, np.eye(4)):
        rows_text = "; ".join(" ".join(_number(value) for value in row) for row in robot.tool)
        lines.append(f"tool (4x4 rows, {unit}; fixed joints after the last moving one): {rows_text}")
    example = robot.joint_names[0]
    lines.append(
        f"factors: <joint>.x .y .z (length) .roll_deg .pitch_deg .yaw_deg .offset_deg .axis_a_deg .axis_b_deg "
        f"(prismatic: .offset), e.g. {example}.offset_deg; base.* and tool.* (x y z roll_deg pitch_deg yaw_deg)"
    )
    print("\n".join(lines))
    return 0


def _show(arguments: argparse.Namespace) -> int:
    import numpy as np

    robot = load_cli_robot(arguments)
    if robot.convention == "urdf":
        return _show_urdf(robot, arguments)
    links = _link_records(robot)
    if arguments.format == "json":
        print_json(_described(robot, links=links))
        return 0
    unit = robot.length_unit
    previous = "(i-1)" if robot.convention == "modified" else ""
    header = (
        "i",
        "joint",
        "theta_offset (deg)",
        f"d ({unit})",
        f"a{previous} ({unit})",
        f"alpha{previous} (deg)",
        "limits",
    )
    rows = [header]
    for link in links:
        if link["type"] == "revolute":
            low, high = link["limits_deg"]
            limits = f"[{_number(low)}, {_number(high)}] deg"
        else:
            low, high = link["limits"]
            limits = f"[{_number(low)}, {_number(high)}] {unit}"
        rows.append(
            (
                str(link["joint"]),
                link["type"],
                _number(link["theta_offset_deg"]),
                _number(link["d"]),
                _number(link["a"]),
                _number(link["alpha_deg"]),
                limits,
            )
        )
    convention = (
        "standard DH: A_i = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i)"
        if robot.convention == "standard"
        else "modified DH (Craig): A_i = Rx(alpha_(i-1)) Tx(a_(i-1)) Rz(theta_i) Tz(d_i)"
    )
    lines = [
        f"robot: {robot.name}",
        f"description: {robot.description}",
        f"convention: {convention}",
        f"length unit: {unit}; angles in degrees",
        f"source: {robot.source}",
        "",
        _table(rows),
    ]
    for which in ("base", "tool"):
        transform = getattr(robot, which)
        if not np.array_equal(transform, np.eye(4)):
            rows_text = "; ".join(" ".join(_number(value) for value in row) for row in transform)
            lines.append(f"{which} (4x4 rows, {unit}): {rows_text}")
    print("\n".join(lines))
    return 0
