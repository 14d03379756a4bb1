"""The commented starter study that ``robotol init`` writes: valid, runnable, and a tour of the schema.

Public names: ``starter_study(robot_name="planar2", *, file_name="study.toml", study_directory=None) -> str``,
``starter_urdf_study(urdf, *, reference, base_link=None, tip_link=None, file_name="study.toml") -> str``,
``report_directory_name(file_name) -> str``.
"""

from __future__ import annotations

import json
import os
from pathlib import Path, PurePath

from robotol.kinematics import builtin_robot_names, load_robot, load_urdf, read_urdf

_HEADER = """\
# A robotol study file (schema_version 1). Run it with:  robotol run {file} --out {report}
# Check it with:  robotol validate {file}      The schema, key by key: docs/study-files.md
# Units are in the keys: *_deg are degrees; lengths (length tolerances, positions) are in the robot's
# length unit ({unit} for {robot}).
schema_version = 1

[study]
name = "{name}"
description = "Which joint tolerances of the {robot} matter for its position accuracy?"

[robot]
{robot_section}
# Nominal poses: joint values (degrees for revolute joints, {unit} for prismatic ones), or a Cartesian target
# solved by inverse kinematics: position = [x, y, z] ({unit}) with optional rpy_deg = [roll, pitch, yaw].
"""

_BUILTIN_ROBOT = """\
builtin = "{robot}"            # a built-in robot (robotol robots list); or file = "my_arm.toml" (relative to
                               # this file); or an inline robot table: [robot.inline] with the robot-file keys;
                               # or urdf = "arm.urdf" with base_link and tip_link (docs/urdf.md)
"""

_URDF_ROBOT = """\
urdf = "{reference}"   # a URDF file, relative to this file (docs/urdf.md); xacro must be expanded first
base_link = "{base}"       # the chain from this link ...
tip_link = "{tip}"         # ... to this one (robotol robots show {reference} lists its joints)
length_unit = "m"          # the study's length unit; the URDF's metres are converted
# tool = {{ xyz = [0.0, 0.0, 0.1], rpy_deg = [0.0, 0.0, 0.0] }}   # an optional tool after tip_link
"""

_FACTOR = """
[[factors]]
parameter = "{parameter}"            # {comment}
{key} = [{tight}, {loose}]   # candidate tolerances ({unit}), tightest first (required)
"""
_DH_COMMENT = "theta<i>, d<i>, a<i> or alpha<i> of link i"
_URDF_COMMENT = "<joint>.x/.y/.z/.roll_deg/.pitch_deg/.yaw_deg/.offset_deg, base.*, tool.*"

_TAIL = """
[design.inner]
array = "{inner}"   # "full-factorial" or an orthogonal array (robotol arrays list)
{columns_line}# interactions = [["theta1", "theta2"]]   # changes the DESIGN: the columns are assigned so that these
#   interactions stay off the main effects, and the ANOVA fits them. Use it with an orthogonal array for each
#   interaction you want estimated. A full factorial keeps every interaction free: use [analysis] interactions.

[design.outer]
array = "auto"      # the noise array: "auto" (smallest fitting two-level array) or a name with columns = [...]
levels = 2          # 2: nominal -/+ tolerance (the paper), 3: -t, 0, +t

[responses]
measure = "position"        # "position" ({unit}), "orientation" (deg) or "both"
orientation_metric = "geodesic"  # the rotation angle, or "rpy" (the paper's roll-pitch-yaw differences,
                                 # which overstate the error near pitch = +-90 deg)
sn = "smaller"              # smaller-the-better: S/N = -10 log10(mean y^2), dB

# Each estimator table present is run; remove one to skip it.
[estimators.taguchi]        # the outer orthogonal array

[estimators.montecarlo]
samples = 2000              # per case and pose (100 .. 100000000)
distribution = "normal"     # "normal" (sigma = tolerance / k), "uniform" (+-tolerance), "truncated-normal"
k = 1.0
common_random_numbers = true
seed = 1
confidence = 0.95

[estimators.analytic]       # first-order propagation through the parameter Jacobian

[analysis]
estimator = "taguchi"       # whose S/N the response table and ANOVA use
aggregate = "mean"          # over poses: "mean" of the per-pose S/N, "worst", or "pooled"
interactions = []           # changes only the ANOVA: further interactions it fits, e.g. [["theta1", "theta2"]].
                            # Use it with a full factorial, or for an interaction the array leaves free anyway;
                            # validate refuses one the design aliases (list that in [design.inner] instead)
pool = []                   # terms pooled into the error, e.g. ["theta3"]
auto_pool = false
reference_case = "loosest"  # improvements are measured against this case (or a case number)
# Per-response settings, when position and orientation need different ones: any key of [analysis] in a table
# [analysis.position] or [analysis.orientation] overrides it for that response only, e.g.
# [analysis.orientation]
# pool = []
"""


def _format(value: float) -> str:
    return f"{value:.6g}" if "e" not in f"{value:.6g}" else repr(value)


def report_directory_name(file_name: str) -> str:
    """The report directory the starter suggests for the study file ``file_name``: its stem plus ``-report``.

    ``robotol init`` prints the same name in its next step, so the file's header and the command agree.
    """
    return f"{PurePath(file_name).stem}-report"


def _robot_line(robot_name: str, study_directory: str | os.PathLike[str] | None) -> str:
    """The ``[robot]`` key: ``builtin = NAME``, or ``file = PATH`` relative to the study file's directory."""
    if robot_name in builtin_robot_names():
        return _BUILTIN_ROBOT.format(robot=robot_name).rstrip("\n")
    robot_file = Path(robot_name).absolute()
    directory = Path(study_directory if study_directory is not None else ".").absolute()
    try:
        shown = Path(os.path.relpath(robot_file, directory)).as_posix()
    except ValueError:
        # Another drive (Windows): no relative path exists.
        shown = robot_file.as_posix()
    # A JSON string is a valid TOML basic string (same escapes for quotes, backslashes and control characters).
    return (
        f"file = {json.dumps(shown, ensure_ascii=False)}   # the robot file, relative to this study file; or\n"
        '# builtin = "planar2" (robotol robots list), [robot.inline] with the robot-file keys, or urdf = "arm.urdf"'
    )


def starter_study(
    robot_name: str = "planar2",
    *,
    file_name: str = "study.toml",
    study_directory: str | os.PathLike[str] | None = None,
) -> str:
    """A commented study file for the robot ``robot_name`` (built-in name or robot file) that validates and runs.

    It has two poses, a factor per joint (angle tolerances 0.05 / 0.10 deg, prismatic ones in the length unit)
    plus the link lengths of arms with up to three joints, the full factorial for up to four factors and L16
    otherwise, and all three estimators.

    A robot file is named by ``file = ...`` relative to ``study_directory``, the directory the study file goes to
    (default: the working directory), so the starter finds the same file wherever it is run from.

    Raises
    ------
    UnknownNameError
        If ``robot_name`` is neither a built-in robot nor a path to a robot file.
    RobotFileError
        If the robot file cannot be read or is invalid.
    """
    robot = load_robot(robot_name)
    text = _header(robot, file_name, _robot_line(robot_name, study_directory) + "\n") + _poses(robot)
    length_scale = max(float(abs(robot.dh[:, 1:3]).max()), 1e-9)
    factors = 0
    for joint, kind in enumerate(robot.joint_types):
        factors += 1
        parameter = f"theta{joint + 1}" if kind == "revolute" else f"d{joint + 1}"
        text += _joint_factor(parameter, kind, length_scale, robot.length_unit, _DH_COMMENT)
    if robot.n_joints <= 3:
        # A small arm: its link lengths are factors too (as in the paper's two-link study).
        for joint in range(robot.n_joints):
            length = float(robot.dh[joint, 2])
            if length != 0.0:
                factors += 1
                text += _length_factor(f"a{joint + 1}", abs(length) * 1.5e-3, robot.length_unit, _DH_COMMENT)
    return text + _tail(factors, robot.length_unit)


def starter_urdf_study(
    urdf: str | os.PathLike[str],
    *,
    reference: str,
    base_link: str | None = None,
    tip_link: str | None = None,
    file_name: str = "study.toml",
) -> str:
    """A commented study file for the chain of a URDF file that validates and runs.

    Its factors are joint-placement parameters: every joint's zero offset (0.05 / 0.10 deg, prismatic ones in
    the length unit) and, per joint, the largest component of its origin translation (the link length it
    carries, 0.15 % / 0.3 % of it), in an orthogonal array that holds them.

    Parameters
    ----------
    urdf : path
        The URDF file, read now to list the joints.
    reference : str
        The path written into the study file (relative to the study file's directory).
    base_link, tip_link : str, optional
        The chain (defaults as in :func:`robotol.kinematics.urdf.robot_from_urdf`).
    """
    robot = load_urdf(urdf, base_link=base_link, tip_link=tip_link)
    chain = read_urdf(urdf).chain(base_link, tip_link)
    section = _URDF_ROBOT.format(reference=reference, base=chain[0].parent, tip=chain[-1].child)
    text = _header(robot, file_name, section) + _poses(robot)
    length_scale = max(float(abs(robot.lengths).max()), 1e-9)
    factors = 0
    for joint, (name, kind) in enumerate(zip(robot.joint_names, robot.joint_types, strict=True)):
        factors += 1
        parameter = f"{name}.offset_deg" if kind == "revolute" else f"{name}.offset"
        text += _joint_factor(parameter, kind, length_scale, robot.length_unit, _URDF_COMMENT)
        translation = robot.lengths[joint]
        axis = int(abs(translation).argmax())
        if abs(translation[axis]) > 1e-9 * length_scale and factors < _MAX_STARTER_FACTORS:
            factors += 1
            parameter = f"{name}.{'xyz'[axis]}"
            text += _length_factor(parameter, abs(float(translation[axis])) * 1.5e-3, robot.length_unit, _URDF_COMMENT)
    return text + _tail(factors, robot.length_unit)


_MAX_STARTER_FACTORS = 31
"""The largest two-level catalogue array used by the starter, L32, holds 31 factors."""


def _header(robot, file_name: str, robot_section: str) -> str:
    return _HEADER.format(
        file=file_name,
        report=report_directory_name(file_name),
        name=f"{robot.name}-tolerances",
        robot=robot.name,
        unit=robot.length_unit,
        robot_section=robot_section,
    )


def _joint_factor(parameter: str, kind: str, length_scale: float, unit: str, comment: str) -> str:
    """The factor of a joint variable's zero: 0.05 / 0.10 deg for a revolute joint, 1e-4 of the arm's largest
    length for a prismatic one."""
    if kind == "revolute":
        return _FACTOR.format(
            parameter=parameter, comment=comment, key="tolerances_deg", tight=0.05, loose=0.1, unit="deg"
        )
    return _length_factor(parameter, length_scale * 1e-4, unit, comment)


def _length_factor(parameter: str, size: float, unit: str, comment: str) -> str:
    tight = float(f"{size:.2g}")
    return _FACTOR.format(
        parameter=parameter,
        comment=comment,
        key="tolerances",
        tight=_format(tight),
        loose=_format(2 * tight),
        unit=unit,
    )


def _tail(factors: int, unit: str) -> str:
    inner = "full-factorial" if factors <= 4 else "L16" if factors <= 15 else "L32"
    columns_line = ""
    if inner != "full-factorial":
        columns_line = "# columns = [1, 2, ...]   # optional: the 1-based column of each factor\n"
    return _TAIL.format(inner=inner, columns_line=columns_line, unit=unit)


def _poses(robot) -> str:
    """Two poses inside the joint limits: zero (or the middle of the range), and 30 deg (or three quarters)."""
    text = ""
    limits = robot.joint_limits
    first, second = [], []
    for joint, kind in enumerate(robot.joint_types):
        low, high = (float(value) for value in limits[joint])
        if kind == "revolute":
            first.append(0.0 if low <= 0.0 <= high else round(0.5 * (low + high) * 57.29577951308232, 3))
            second.append(min(max(30.0, low * 57.29577951308232), high * 57.29577951308232))
        else:
            middle = 0.5 * (low + high)
            first.append(middle)
            second.append(low + 0.75 * (high - low))
    for index, joints in enumerate((first, second), start=1):
        values = ", ".join(_format(value) for value in joints)
        text += f'\n[[poses]]\nname = "pose{index}"\njoints_deg = [{values}]\n'
    return text
