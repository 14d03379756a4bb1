"""The commented starter study that ``robotol init`` writes: valid, runnable, and a tour of the schema.

Public names: ``starter_study(robot_name="planar2", *, file_name="study.toml", study_directory=None) -> str``,
``report_directory_name(file_name) -> str``.
"""

from __future__ import annotations

import json
import os
from pathlib import Path, PurePath

from robotol.kinematics import builtin_robot_names, load_robot

_HEADER = """\
# A robotol study file (schema_version 1). Run it with:  robotol run {file} --out {report}
# Check it with:  robotol validate {file}      The schema, key by key: docs/study-files.md
# Units are in the keys: *_deg are degrees; lengths (tolerances of d/a, positions) are in the robot's
# length unit ({unit} for {robot}).
schema_version = 1

[study]
name = "{name}"
description = "Which joint tolerances of the {robot} matter for its position accuracy?"

[robot]
{robot_line}

# Nominal poses: joint values (degrees for revolute joints, {unit} for prismatic ones), or a Cartesian target
# solved by inverse kinematics: position = [x, y, z] ({unit}) with optional rpy_deg = [roll, pitch, yaw].
"""

_FACTOR = """
[[factors]]
parameter = "{parameter}"            # theta<i>, d<i>, a<i> or alpha<i> of link i
{key} = [{tight}, {loose}]   # candidate tolerances ({unit}), tightest first (required)
"""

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
        return (
            f'builtin = "{robot_name}"            # a built-in robot (robotol robots list); or file = "my_arm.toml"\n'
            "                               # (relative to this file); or [robot.inline] with the robot-file keys"
        )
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
        '# builtin = "planar2" (robotol robots list), or [robot.inline] with the robot-file keys'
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
    unit = robot.length_unit
    name = f"{robot.name}-tolerances"
    text = _HEADER.format(
        file=file_name,
        report=report_directory_name(file_name),
        name=name,
        robot=robot.name,
        unit=unit,
        robot_line=_robot_line(robot_name, study_directory),
    )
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
    length_scale = max(float(abs(robot.dh[:, 1:3]).max()), 1e-9)
    factors = 0
    for joint, kind in enumerate(robot.joint_types):
        factors += 1
        if kind == "revolute":
            text += _FACTOR.format(
                parameter=f"theta{joint + 1}", key="tolerances_deg", tight=0.05, loose=0.1, unit="deg"
            )
        else:
            tight = float(f"{length_scale * 1e-4:.2g}")
            text += _FACTOR.format(
                parameter=f"d{joint + 1}", key="tolerances", tight=_format(tight), loose=_format(2 * tight), unit=unit
            )
    if robot.n_joints <= 3:
        # A small arm: its link lengths are factors too (as in the paper's two-link study).
        for joint in range(robot.n_joints):
            length = float(robot.dh[joint, 2])
            if length != 0.0:
                factors += 1
                tight = float(f"{abs(length) * 1.5e-3:.2g}")
                text += _FACTOR.format(
                    parameter=f"a{joint + 1}",
                    key="tolerances",
                    tight=_format(tight),
                    loose=_format(2 * tight),
                    unit=unit,
                )
    inner = "full-factorial" if factors <= 4 else "L16"
    columns_line = ""
    if inner != "full-factorial":
        columns_line = "# columns = [1, 2, ...]   # optional: the 1-based column of each factor\n"
    text += _TAIL.format(inner=inner, columns_line=columns_line, unit=unit)
    return text
