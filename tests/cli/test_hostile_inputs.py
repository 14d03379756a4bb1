"""Hostile input at every boundary: one ``robotol: error:`` line, exit 2, no traceback, nothing written or lost.

Each CLI case runs ``robotol.cli.main`` in-process and checks the whole contract: exit code 2, exactly one line on
stderr starting ``robotol: error:`` that names the bad value, nothing on stdout, and no file created or changed in
the working directory. The Python API cases check that bad arguments raise a ``RobotolError`` subclass (never a
bare numpy/scipy/Python exception). A few subprocess runs check that no traceback reaches a real terminal.
"""

from __future__ import annotations

import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from robotol.analysis import anova
from robotol.cli import main
from robotol.design import choose_array, full_factorial, get_array, interaction_columns
from robotol.design.factors import tolerance_factor
from robotol.errors import (
    DesignError,
    KinematicsError,
    RobotFileError,
    RobotolError,
    UnknownNameError,
    UnreachablePoseError,
)
from robotol.evaluate.sn import signal_to_noise
from robotol.kinematics import forward_kinematics, inverse_kinematics, load_robot, robot_from_mapping
from study_samples import ORTHOGONAL_STUDY, TWO_FACTOR_STUDY

BIG_INTEGER = "1" + "0" * 400  # a valid TOML integer for tomllib, beyond the float range

STUDY = TWO_FACTOR_STUDY + "[estimators.analytic]\n"

OPTIMIZE = """
[optimize]
response = "position"
aggregate = "worst"
method = "continuous"
target = { min_sn_db = 22.0 }
[optimize.costs.a1]
model = "reciprocal"
a = 2.0
b = 0.03
bounds = [0.005, 0.1]
[optimize.costs.theta1]
model = "reciprocal"
a = 5.0
b = 0.6
bounds = [0.02, 1.0]
[optimize.montecarlo]
samples = 200
[optimize.sobol]
enabled = false
"""

ROBOT = """\
name = "one-link"
convention = "standard"
length_unit = "m"
[[links]]
joint = "revolute"
d = 0.0
a = {a}
alpha_deg = 0.0
"""


def _snapshot(directory: Path) -> dict[str, bytes | None]:
    return {
        str(path.relative_to(directory)): (path.read_bytes() if path.is_file() else None)
        for path in sorted(directory.rglob("*"))
    }


def assert_one_line_error(capsys, argv, *fragments, directory: Path | None = None) -> str:
    """Run the CLI; assert exit 2, one ``robotol: error:`` line containing ``fragments``, no stdout, no writes."""
    before = _snapshot(directory) if directory is not None else None
    code = main([str(item) for item in argv])
    captured = capsys.readouterr()
    lines = captured.err.splitlines()
    assert code == 2, captured
    assert len(lines) == 1, captured.err
    assert lines[0].startswith("robotol: error: "), captured.err
    assert "Traceback" not in captured.err
    for fragment in fragments:
        assert fragment in lines[0], (fragment, lines[0])
    assert captured.out == ""
    if directory is not None:
        assert _snapshot(directory) == before, "the failed command created or changed files"
    return lines[0]


@pytest.fixture
def work(tmp_path, monkeypatch):
    """A working directory with a valid study, a user file and a non-empty directory, as the current directory."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "study.toml").write_text(STUDY, encoding="utf-8")
    (tmp_path / "optimize.toml").write_text(STUDY + OPTIMIZE, encoding="utf-8")
    (tmp_path / "precious.txt").write_text("the user's data", encoding="utf-8")
    (tmp_path / "full").mkdir()
    (tmp_path / "full" / "keep.txt").write_text("keep", encoding="utf-8")
    (tmp_path / "empty.toml").write_bytes(b"")
    (tmp_path / "binary.toml").write_bytes(bytes(range(256)))
    (tmp_path / "latin1.toml").write_bytes('name = "caf\xe9"\n'.encode("latin-1"))
    (tmp_path / "folder.toml").mkdir()
    (tmp_path / "loop_a.toml").symlink_to("loop_b.toml")
    (tmp_path / "loop_b.toml").symlink_to("loop_a.toml")
    return tmp_path


def _write(directory: Path, name: str, text: str) -> Path:
    path = directory / name
    path.write_text(text, encoding="utf-8")
    return path


# --- robot files: robots show, fk ----------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("target", "fragment"),
    [
        ("nosuch", "unknown robot 'nosuch'; built-in robots are"),
        ("", "unknown robot ''"),
        ("ロボット", "unknown robot 'ロボット'"),
        ("empty.toml", "name: is required"),
        ("binary.toml", "cannot read robot file"),
        ("latin1.toml", "cannot read robot file"),
        ("folder.toml", "Is a directory"),
        ("missing.toml", "No such file or directory"),
        ("loop_a.toml", "Too many levels of symbolic links"),
        # Devices never end (an unbounded read of /dev/zero used to end in MemoryError): only regular files are read.
        ("/dev/null", "is a character device, not a regular file"),
        ("/dev/zero", "is a character device, not a regular file"),
        ("/dev/urandom", "is a character device, not a regular file"),
    ],
)
def test_robots_show_bad_robot(work, capsys, target, fragment):
    assert_one_line_error(capsys, ["robots", "show", target], fragment, directory=work)


@pytest.mark.parametrize(
    ("value", "fragment"),
    [("nan", "expected a finite number, got nan"), (BIG_INTEGER, "an integer of 401 digits"), ('"1"', "got '1'")],
)
def test_robot_file_bad_number(work, capsys, value, fragment):
    path = _write(work, "robot.toml", ROBOT.format(a=value))
    assert_one_line_error(capsys, ["robots", "show", path], "links[1].a", fragment, directory=work)


def test_robots_without_action_is_one_line(work, capsys):
    assert_one_line_error(capsys, ["robots"], "robots needs an action: list or show", directory=work)


@pytest.mark.parametrize(
    ("joints", "fragment"),
    [
        (["0"], "has 2 joints; --joints-deg got 1 values"),
        (["720", "0"], "joint 1 of robot 'planar2': --joints-deg value 720.0 is outside its limits [-180, 180] deg"),
        (["0", "-180.5"], "joint 2"),
    ],
)
def test_fk_bad_joints(work, capsys, joints, fragment):
    assert_one_line_error(capsys, ["fk", "planar2", "--joints-deg", *joints], fragment, directory=work)


def test_fk_prismatic_limits_in_length_unit(work, capsys):
    assert_one_line_error(
        capsys,
        ["fk", "stanford", "--joints-deg", "0", "0", "2", "0", "0", "0"],
        "joint 3 of robot 'stanford'",
        "[0.3048, 1.27] m",
    )


def test_fk_at_the_limits_still_works(capsys):
    assert main(["fk", "planar2", "--joints-deg", "180", "-180"]) == 0
    assert capsys.readouterr().err == ""


# --- arrays --------------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("argv", "fragment"),
    [
        (["arrays"], "arrays needs an action"),
        (["arrays", "show", "L7"], "unknown orthogonal array 'L7'; valid names: L4"),
        (["arrays", "show", ""], "unknown orthogonal array ''"),
        (["arrays", "interactions", "L99999999999999999999"], "unknown orthogonal array"),
        (["arrays", "choose", "--levels", ""], "expected comma-separated integers >= 2"),
        (["arrays", "choose", "--levels", "1,2"], "--levels '1,2'"),
        (["arrays", "choose", "--levels", "2.5"], "--levels '2.5'"),
        (["arrays", "choose", "--levels", "nan"], "--levels 'nan'"),
        (["arrays", "choose", "--levels", "1000"], "no catalogue array fits levels [1000]"),
        (["arrays", "choose", "--levels", "2,2", "--interactions", "1x3"], "factors must be two different numbers"),
        (["arrays", "choose", "--levels", "2,2,2", "--interactions", "1x2x3"], "expected IxJ"),
        (["arrays", "choose", "--levels", "2,3,4,5,7"], "no array has a column with 7 levels"),
    ],
)
def test_arrays_bad_input(work, capsys, argv, fragment):
    assert_one_line_error(capsys, argv, fragment, directory=work)


# --- analyze: measured-data CSV and flags ---------------------------------------------------------------------

CSV_CASES = {
    "empty": (b"", "empty file"),
    "binary": (bytes(range(256)), "is a binary file, not a measured-data CSV"),
    "utf16": ("1,2\n3,4\n".encode("utf-16"), "is a binary file, not a measured-data CSV"),
    "nan": (b"1,2\n3,nan\n5,6\n7,8\n", "'nan' is not a finite number"),
    "inf": (b"1,2\n3,inf\n5,6\n7,8\n", "'inf' is not a finite number"),
    "ragged": (b"1,2\n3\n5,6\n7,8\n", "line 2: 1 cells, expected 2"),
    "text": (b"1,2\n3,abc\n5,6\n7,8\n", "'abc' is not a number"),
    "too few rows": (b"1,2\n3,4\n", "2 data rows, expected 4"),
    "semicolons": (b"1;2\n3;4\n5;6\n7;8\n", "'3;4' is not a number"),
    "trailing comma": (b"1,2,\n3,4,\n5,6,\n7,8,\n", "column 3 is empty"),
    "header only": (b"a,b\n", "only a header row"),
    "all zero": (b"0,0\n0,0\n0,0\n0,0\n", "S/N is not finite"),
    # y^2 overflows: numpy's RuntimeWarning lines used to come before the one-line error.
    "overflowing value": (b"1e200,2\n3,4\n5,6\n7,8\n", "run 1: the 'smaller' S/N is not finite (-inf)"),
}


@pytest.mark.parametrize("case", sorted(CSV_CASES))
def test_analyze_bad_csv(work, capsys, case):
    content, fragment = CSV_CASES[case]
    (work / "data.csv").write_bytes(content)
    assert_one_line_error(
        capsys, ["analyze", "data.csv", "--array", "L4", "--factors", "A,B"], fragment, directory=work
    )


@pytest.mark.parametrize(
    ("target", "fragment"),
    [
        ("missing.csv", "No such file"),
        ("folder.toml", "Is a directory"),
        ("loop_a.toml", "Too many levels"),
        ("/dev/zero", "is a character device, not a regular file"),
    ],
)
def test_analyze_unreadable_data(work, capsys, target, fragment):
    assert_one_line_error(
        capsys, ["analyze", target, "--array", "L4", "--factors", "A"], target, fragment, directory=work
    )


@pytest.mark.parametrize("content", ["1,2\n3,-4\n5,6\n7,8\n", "1,2\n3,4\n5,6\n7,0\n"])
def test_analyze_larger_the_better_needs_positive_values(work, capsys, content):
    # -10 log10 mean(1/y^2) used to rate -4 as good as 4; a zero ended in a non-finite S/N.
    (work / "data.csv").write_text(content, encoding="utf-8")
    assert_one_line_error(
        capsys,
        ["analyze", "data.csv", "--array", "L4", "--factors", "A,B", "--sn", "larger"],
        "the 'larger' S/N needs positive measurements (> 0)",
        directory=work,
    )


@pytest.mark.parametrize(
    ("flags", "fragment"),
    [
        (["--array", "L4", "--factors", "A,B,C,D"], "column 4 is not a column of L4(2^3) (1 .. 3)"),
        (["--array", "L5", "--factors", "A"], "unknown orthogonal array 'L5'"),
        (["--array", "L4", "--factors", "A,A"], "names must be unique"),
        (["--array", "L4", "--factors", ","], "--factors is empty"),
        (["--array", "L4", "--factors", "A", "--columns", "0"], "column 0 is not a column"),
        (["--array", "L4", "--factors", "A,B", "--columns", "1,1"], "assigns one column to two factors"),
        (["--array", "full-factorial", "--factors", "A,B", "--levels", "1,4"], "counts >= 2, got [1, 4]"),
        (["--array", "full-factorial", "--factors", "A,B", "--levels", "100000,100000"], "10000000000 runs"),
        (["--array", "full-factorial", "--factors", ",".join(f"F{i}" for i in range(64))], "runs, more than"),
        (["--array", "L4", "--factors", "A,B", "--interactions", "AxZ"], "factors: A, B"),
        (["--array", "L4", "--factors", "A,B,C", "--interactions", "AxB"], "aliased"),
        (["--array", "L4", "--factors", "A,B", "--pool", "A,B"], "every term would be pooled"),
        (["--array", "L4", "--factors", "A,B", "--alpha", "0"], "alpha 0.0"),
        (["--array", "L4", "--factors", "A,B", "--alpha", "1"], "alpha 1.0"),
        (["--array", "L4", "--factors", "A,B", "--alpha", "-0.05"], "alpha -0.05"),
    ],
)
def test_analyze_bad_flags(work, capsys, flags, fragment):
    (work / "data.csv").write_text("1,2\n3,4\n5,6\n7,8\n", encoding="utf-8")
    assert_one_line_error(capsys, ["analyze", "data.csv", *flags], fragment, directory=work)


# --- study files: validate, run, optimize ---------------------------------------------------------------------


@pytest.mark.parametrize("command", ["validate", "optimize"])
@pytest.mark.parametrize(
    ("target", "fragment"),
    [
        ("missing.toml", "No such file or directory"),
        ("folder.toml", "is a directory"),
        ("loop_a.toml", "Too many levels of symbolic links"),
        ("empty.toml", "is empty"),
        ("binary.toml", "is a binary file"),
        ("/dev/null", "is a character device, not a regular file"),
    ],
)
def test_study_file_unreadable(work, capsys, command, target, fragment):
    assert_one_line_error(capsys, [command, target], fragment, directory=work)


STUDY_EDITS = {
    # A NUL in a robot file name (a TOML escape) used to escape as a bare ValueError from the path.
    "robot file with NUL": (
        ('builtin = "planar2"', 'file = "arm\\u0000.toml"'),
        "cannot read robot file: embedded null byte",
    ),
    # tomllib reads integers of any size; float() of one used to raise OverflowError.
    "inline robot with huge integer": (
        (
            '[robot]\nbuiltin = "planar2"',
            '[robot.inline]\nname = "r"\nconvention = "standard"\nlength_unit = "cm"\n'
            f'[[robot.inline.links]]\njoint = "revolute"\nd = 0\na = {BIG_INTEGER}\nalpha_deg = 0\n'
            '[[robot.inline.links]]\njoint = "revolute"\nd = 0\na = 1\nalpha_deg = 0\n',
        ),
        "robot.inline.links[1].a: expected a finite number, got an integer of 401 digits",
    ),
    # A target at 1e308 used to overflow the solver's residuals (scipy ValueError).
    "target far beyond reach": (
        ("joints_deg = [0.0, 0.0]", "position = [1e308, 0.0, 0.0]"),
        "beyond the arm's reach bound 18 cm",
    ),
    "target just beyond reach": (("joints_deg = [0.0, 0.0]", "position = [18.5, 0.0, 0.0]"), "cannot reach"),
    "negative tolerance": (("tolerances = [0.015, 0.03]", "tolerances = [-0.015, 0.03]"), "must be > 0"),
    "nan tolerance": (("tolerances = [0.015, 0.03]", "tolerances = [nan, 0.03]"), "finite"),
    "zero tolerance": (("tolerances = [0.015, 0.03]", "tolerances = [0.0, 0.03]"), "must be > 0"),
    "string tolerance": (("tolerances = [0.015, 0.03]", 'tolerances = ["0.015", 0.03]'), "expected a number"),
    "huge integer tolerance": (("tolerances = [0.015, 0.03]", f"tolerances = [0.015, {BIG_INTEGER}]"), "integer"),
    "duplicate key": (('name = "two-factor"', 'name = "two-factor"\nname = "again"'), "malformed TOML"),
    "more factors than columns": (
        (
            "[estimators.taguchi]",
            '[design.inner]\narray = "L4"\n[[factors]]\nparameter = "a2"\n'
            'tolerances = [0.01, 0.02]\n[[factors]]\nparameter = "theta2"\ntolerances_deg = [0.1, 0.2]\n'
            "[estimators.taguchi]",
        ),
        "L4(2^3) has 3 columns but the study has 4 factors",
    ),
    "unknown robot": (('builtin = "planar2"', 'builtin = "wall-e"'), "unknown robot 'wall-e'"),
    "unicode factor name": (('parameter = "a1"', 'parameter = "a1"\nname = "θ1"'), "θ1"),
}


@pytest.mark.parametrize("case", sorted(STUDY_EDITS))
def test_validate_bad_study(work, capsys, case):
    (old, new), fragment = STUDY_EDITS[case]
    assert old in STUDY
    _write(work, "case.toml", STUDY.replace(old, new, 1))
    assert_one_line_error(capsys, ["validate", "case.toml"], fragment, directory=work)


def test_validate_noperm_file_as_root_is_still_read(work, capsys):
    # chmod 000 does not stop root (these tests run as root in CI); as another user the read error is one line.
    path = work / "study.toml"
    path.chmod(0)
    try:
        code = main(["validate", str(path)])
        captured = capsys.readouterr()
        if os.geteuid() == 0:
            assert code == 0, captured.err
        else:
            assert code == 2
            assert captured.err.startswith("robotol: error: ") and captured.err.count("\n") == 1
    finally:
        path.chmod(0o644)


def _with_nesting(text: str, kind: str, depth: int, *, table: str = "") -> str:
    """``text`` with ``depth`` levels of ``kind`` added at its top level, or inside ``[table]`` when given."""
    if kind == "table header":
        return text + "\n[" + ".".join([*([table] if table else []), *["deep"] * depth]) + "]\n"
    line = {
        "arrays": "deep = " + "[" * depth + "]" * depth,
        "inline tables": "deep = " + "{ a = " * depth + "1" + " }" * depth,
        "dotted keys": "deep" + ".a" * depth + " = 1",
    }[kind]
    if table:
        return text.replace(f"[{table}]\n", f"[{table}]\n{line}\n", 1)
    return line + "\n" + text


@pytest.mark.parametrize("depth", [500, 5000])
@pytest.mark.parametrize("kind", ["arrays", "inline tables", "dotted keys", "table header"])
@pytest.mark.parametrize("where", ["study", "study's robot table", "robot file of a study", "robot file"])
def test_deeply_nested_toml_is_one_line(work, capsys, where, kind, depth):
    # tomllib (arrays, inline tables) or the schema's walk of the parsed tables used to end in RecursionError.
    fragment = "nested more than 64 levels deep"
    robot = ROBOT.format(a="1.0")
    if where == "robot file":
        _write(work, "arm.toml", _with_nesting(robot, kind, depth))
        assert_one_line_error(capsys, ["robots", "show", "arm.toml"], fragment, directory=work)
        return
    if where == "robot file of a study":
        _write(work, "arm.toml", _with_nesting(robot, kind, depth))
        text = (STUDY + OPTIMIZE).replace('builtin = "planar2"', 'file = "arm.toml"')
    elif where == "study's robot table":
        text = _with_nesting(STUDY + OPTIMIZE, kind, depth, table="robot")
    else:
        text = _with_nesting(STUDY + OPTIMIZE, kind, depth)
    _write(work, "case.toml", text)
    for command in ("validate", "optimize"):
        assert_one_line_error(capsys, [command, "case.toml"], fragment, directory=work)


OPTIMIZE_EDITS = {
    # 10 ** (4000 / 10) used to raise OverflowError out of TargetSection.max_mean_square.
    "target -4000 dB": (("min_sn_db = 22.0", "min_sn_db = -4000.0"), "optimize.target.min_sn_db: got -4000.0"),
    "target -1e308 dB": (("min_sn_db = 22.0", "min_sn_db = -1e308"), "must be >= -300"),
    "target 1e308 dB": (("min_sn_db = 22.0", "min_sn_db = 1e308"), "must be <= 300"),
    "target nan": (("min_sn_db = 22.0", "min_sn_db = nan"), "finite"),
    # A bound of 1e308 used to overflow the continuous optimiser: a vague error after a screen of RuntimeWarnings.
    "length bound 1e308": (("bounds = [0.005, 0.1]", "bounds = [0.005, 1e308]"), "optimize.costs.a1.bounds: 1e+308"),
    "angle bound 1e6 deg": (("bounds = [0.02, 1.0]", "bounds = [0.02, 1e6]"), "at most 180 deg"),
    "reversed bounds": (("bounds = [0.005, 0.1]", "bounds = [0.1, 0.005]"), "lower < upper"),
    "zero bound": (("bounds = [0.005, 0.1]", "bounds = [0.0, 0.1]"), "must be > 0"),
    "negative cost": (("a = 2.0", "a = -2.0"), "must be >= 0"),
    "unknown method": (('method = "continuous"', 'method = "genetic"'), "allowed: 'auto', 'exhaustive'"),
    "wrong target unit": (("min_sn_db = 22.0", 'max_rms_error = 0.1, unit = "mm"'), "units are not converted"),
    "cost of a non-factor": (
        ("[optimize.costs.a1]", '[optimize.costs.d9]\nmodel = "reciprocal"\nb = 1.0\n[optimize.costs.a1]'),
        "optimize.costs.d9 is not a factor of the study",
    ),
    "infeasible target": (("min_sn_db = 22.0", "min_sn_db = 250.0"), "cannot be met"),
}


@pytest.mark.parametrize("case", sorted(OPTIMIZE_EDITS))
def test_optimize_bad_section(work, capsys, case):
    (old, new), fragment = OPTIMIZE_EDITS[case]
    text = STUDY + OPTIMIZE
    assert old in text
    _write(work, "case.toml", text.replace(old, new, 1))
    assert_one_line_error(capsys, ["optimize", "case.toml"], fragment, directory=work)


def test_optimize_without_section(work, capsys):
    assert_one_line_error(capsys, ["optimize", "study.toml"], "has no [optimize] section", directory=work)


# --- output locations: run, init, paper ------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("argv", "fragment"),
    [
        (["run", "study.toml", "--out", "precious.txt"], "exists and is not a directory"),
        (["run", "study.toml", "--out", "precious.txt", "--force"], "exists and is not a directory"),
        (["run", "study.toml", "--out", "full"], "directory exists and is not empty (use --force"),
        # --force used to replace any directory: only one robotol wrote (its marker file) is replaced.
        (["run", "study.toml", "--out", "full", "--force"], "replaces only a directory robotol wrote"),
        (["paper", "--out", "full", "--force"], "replaces only a directory robotol wrote"),
        (["init", "--out", "precious.txt", "--force"], "overwrites only a file robotol wrote"),
        (["run", "study.toml", "--out", "."], "directory exists and is not empty"),
        (["run", "study.toml", "--out", ""], "directory exists and is not empty"),
        (["run", "study.toml", "--out", "no/such/dir"], "the parent directory no/such does not exist"),
        (["run", "study.toml", "--out", "precious.txt/sub"], "does not exist"),
        (["run", "empty.toml", "--out", "full", "--force"], "is empty"),
        (["run", "missing.toml", "--out", "new"], "No such file or directory"),
        (["init", "--out", "precious.txt"], "already exists (use --force"),
        (["init", "--out", "full", "--force"], "is a directory, expected a file path"),
        (["init", "--out", "no/such/study.toml"], "the directory no/such does not exist"),
        (["init", "--out", "new.toml", "--robot", "wall-e"], "unknown robot 'wall-e'"),
        (["paper", "--out", "precious.txt"], "exists and is not a directory"),
        (["paper", "--out", "full"], "directory exists and is not empty"),
        (["paper", "--out", "no/such/dir"], "does not exist"),
        (["paper", "--out", "fresh", "--seed", "-1"], "Monte Carlo seed -1"),
    ],
)
def test_output_refused_and_nothing_changed(work, capsys, argv, fragment):
    assert_one_line_error(capsys, argv, fragment, directory=work)


# --- the Python API boundaries ---------------------------------------------------------------------------------

PLANAR = load_robot("planar2")
ONE_LINK = {
    "name": "r",
    "convention": "standard",
    "length_unit": "m",
    "links": [{"joint": "revolute", "d": 0, "a": 1, "alpha_deg": 0}],
}
L4_TWO = get_array("L4").table[:, :2]

API_CASES = {
    "load_robot NUL in a path": (lambda: load_robot("arm\x00/x.toml"), RobotFileError, "embedded null byte"),
    "load_robot None": (lambda: load_robot(None), UnknownNameError, "unknown robot 'None'"),
    "robot_from_mapping list": (lambda: robot_from_mapping([], origin="o"), RobotFileError, "expected a table"),
    "robot_from_mapping huge int": (
        lambda: robot_from_mapping({**ONE_LINK, "links": [{**ONE_LINK["links"][0], "a": 10**400}]}, origin="o"),
        RobotFileError,
        "o: links[1].a: expected a finite number",
    ),
    "robot_from_mapping inf": (
        lambda: robot_from_mapping({**ONE_LINK, "links": [{**ONE_LINK["links"][0], "d": math.inf}]}, origin="o"),
        RobotFileError,
        "finite",
    ),
    "fk wrong joint count": (lambda: forward_kinematics(PLANAR, np.zeros(3)), KinematicsError, "has 2 joints"),
    "fk NaN joint": (lambda: forward_kinematics(PLANAR, [np.nan, 0.0]), KinematicsError, "finite numbers; got nan"),
    "fk infinite joint": (lambda: forward_kinematics(PLANAR, [0.0, -np.inf]), KinematicsError, "got -inf"),
    "fk text joints": (lambda: forward_kinematics(PLANAR, ["a", "b"]), KinematicsError, "must be real numbers"),
    "fk ragged joints": (lambda: forward_kinematics(PLANAR, [[0, 0], [0]]), KinematicsError, "must be real numbers"),
    "fk complex joints": (lambda: forward_kinematics(PLANAR, [1j, 0]), KinematicsError, "must be real numbers"),
    "fk deviation shape": (
        lambda: forward_kinematics(PLANAR, [0, 0], np.zeros((2, 3))),
        KinematicsError,
        "deviations must have shape (..., 2, 4)",
    ),
    "fk deviation text": (lambda: forward_kinematics(PLANAR, [0, 0], "x"), KinematicsError, "must be real numbers"),
    "fk batches that do not broadcast": (
        lambda: forward_kinematics(PLANAR, np.zeros((3, 2)), np.zeros((4, 2, 4))),
        KinematicsError,
        "do not broadcast",
    ),
    "ik far target": (
        lambda: inverse_kinematics(PLANAR, [1e308, 0.0, 0.0]),
        UnreachablePoseError,
        "beyond the arm's reach bound",
    ),
    "ik NaN target": (lambda: inverse_kinematics(PLANAR, [np.nan, 0, 0]), KinematicsError, "3 finite numbers"),
    "get_array None": (lambda: get_array(None), UnknownNameError, "valid names"),
    "full_factorial 2.5": (lambda: full_factorial([2.5, 2]), DesignError, "got [2.5, 2]"),
    "full_factorial NaN": (lambda: full_factorial([math.nan]), DesignError, "counts >= 2"),
    "full_factorial inf": (lambda: full_factorial([math.inf]), DesignError, "counts >= 2"),
    "full_factorial text": (lambda: full_factorial("23"), DesignError, "got '23'"),
    "full_factorial None": (lambda: full_factorial(None), DesignError, "got None"),
    "full_factorial bool": (lambda: full_factorial([True, 2]), DesignError, "counts >= 2"),
    # numpy's int64 product of 64 two-level factors wraps to 0 and used to slip past the size check.
    "full_factorial 2^64": (lambda: full_factorial([2] * 64), DesignError, "18446744073709551616 runs"),
    "anova text values": (lambda: anova(L4_TWO, ["a"] * 4, ["A", "B"]), DesignError, "expected real numbers"),
    "anova NaN value": (lambda: anova(L4_TWO, [1, np.nan, 2, 3], ["A", "B"]), DesignError, "not finite"),
    "anova run count": (lambda: anova(L4_TWO, np.ones(3), ["A", "B"]), DesignError, "expected (4,)"),
    "anova 3-d values": (lambda: anova(L4_TWO, np.ones((4, 2, 2)), ["A", "B"]), DesignError, "(4, 2, 2)"),
    "anova name count": (lambda: anova(L4_TWO, np.ones(4), ["A"]), DesignError, "1 factor names"),
    "anova alpha NaN": (
        lambda: anova(L4_TWO, np.arange(4.0), ["A", "B"], alpha=math.nan),
        DesignError,
        "alpha nan",
    ),
    "anova alpha 2": (lambda: anova(L4_TWO, np.arange(4.0), ["A", "B"], alpha=2), DesignError, "alpha 2"),
    "anova alpha bool": (lambda: anova(L4_TWO, np.arange(4.0), ["A", "B"], alpha=True), DesignError, "alpha True"),
    "significant alpha": (
        lambda: anova(L4_TWO, np.arange(4.0), ["A", "B"]).significant(1.5),
        DesignError,
        "alpha 1.5",
    ),
    "choose_array empty": (lambda: choose_array([], []), DesignError, "counts >= 2"),
    "tolerance_factor text": (lambda: tolerance_factor("a1", ["x", 1]), DesignError, "a list of finite numbers"),
    "tolerance_factor 2-d": (lambda: tolerance_factor("a1", [[1, 2]]), DesignError, "a flat list of numbers"),
    "tolerance_factor NaN": (lambda: tolerance_factor("a1", [math.nan, 1]), DesignError, "finite and > 0"),
    "tolerance_factor parameter": (lambda: tolerance_factor("beta1", [1, 2]), UnknownNameError, "theta<i>"),
    "interaction_columns float": (
        lambda: interaction_columns(get_array("L8"), 0.5, 2),
        DesignError,
        "column 0.5 of L8(2^7): expected a whole 0-based column number",
    ),
    "interaction_columns range": (lambda: interaction_columns(get_array("L8"), 0, 9), DesignError, "1 .. 7"),
    "signal_to_noise text": (lambda: signal_to_noise(["a"], "smaller"), DesignError, "must be real numbers"),
    "signal_to_noise kind": (lambda: signal_to_noise([1.0], "medium"), UnknownNameError, "valid kinds: smaller"),
}


@pytest.mark.parametrize("case", sorted(API_CASES))
def test_api_boundary(case):
    call, error_type, fragment = API_CASES[case]
    with pytest.raises(error_type) as raised:
        call()
    message = str(raised.value)
    assert fragment in message
    assert "\n" not in message


def test_study_api_bad_config_raises_robotol_error(tmp_path):
    from robotol.study import run_study

    path = _write(tmp_path, "case.toml", STUDY.replace("tolerances = [0.015, 0.03]", "tolerances = [0.015, -1.0]"))
    with pytest.raises(RobotolError, match="must be > 0"):
        run_study(path)
    with pytest.raises(RobotolError, match="No such file"):
        run_study(tmp_path / "missing.toml")
    for bad in (None, 3, {"schema_version": 1}):
        with pytest.raises(RobotolError, match="takes a study file path"):
            run_study(bad)


@pytest.mark.parametrize("bad", [None, 5, b"study.toml"])
def test_optimize_study_api_refuses_other_types(bad):
    from robotol.study.optimization import optimize_study

    with pytest.raises(RobotolError, match="optimize_study takes a study file path or a StudyFile"):
        optimize_study(bad)


# --- subprocess: no traceback reaches a terminal ----------------------------------------------------------------


@pytest.mark.parametrize(
    ("argv", "fragment"),
    [
        (["fk", "planar2", "--joints-deg", "nan", "0"], "finite"),
        (["analyze", "binary.toml", "--array", "L4", "--factors", "A"], "is a binary file, not a measured-data CSV"),
        (["validate", "case.toml"], "embedded null byte"),
    ],
)
def test_subprocess_one_line_no_traceback(work, argv, fragment):
    _write(work, "case.toml", STUDY.replace('builtin = "planar2"', 'file = "arm\\u0000.toml"'))
    completed = subprocess.run(
        [sys.executable, "-m", "robotol", *argv], capture_output=True, text=True, cwd=work, timeout=60, check=False
    )
    assert completed.returncode == 2
    assert completed.stdout == ""
    assert completed.stderr.count("\n") == 1 and completed.stderr.startswith("robotol: error: "), completed.stderr
    assert fragment in completed.stderr


# Bad flags and a missing command: argparse's errors, reworded to one line.


@pytest.mark.parametrize(
    "argv",
    [
        ["frobnicate"],
        ["--bogus"],
        ["fk", "planar2", "--joints-deg", "abc", "0"],
        ["robots", "show", "--format", "xml", "planar2"],
        ["analyze", "data.csv", "--array", "full-factorial", "--factors", "A,B", "--levels", "-2,-2"],
        ["paper", "--seed", "abc"],
    ],
)
def test_flag_errors_are_one_line(capsys, argv):
    with pytest.raises(SystemExit) as raised:
        main(argv)
    error = capsys.readouterr().err
    assert raised.value.code == 2
    assert error.count("\n") == 1 and error.startswith("robotol: error: "), error


def test_flag_errors_exit_2_today(capsys):
    # What already holds for bad flags: exit status 2 and no traceback.
    with pytest.raises(SystemExit) as raised:
        main(["fk", "planar2", "--joints-deg", "abc", "0"])
    assert raised.value.code == 2
    error = capsys.readouterr().err
    assert "argument --joints-deg: 'abc' is not a number" in error and "Traceback" not in error


def test_no_command_prints_help_and_exits_2(capsys):
    assert main([]) == 2
    assert "usage: robotol" in capsys.readouterr().err


FAST_RUN_STUDY = STUDY.replace("[estimators.analytic]\n", "")


def test_run_force_into_the_studys_directory_keeps_user_files(tmp_path, monkeypatch, capsys):
    project = tmp_path / "project"
    project.mkdir()
    _write(project, "study.toml", FAST_RUN_STUDY)
    _write(project, "notes.txt", "the user's notes")
    monkeypatch.chdir(tmp_path)
    main(["run", "project/study.toml", "--out", "project", "--force"])
    assert (project / "study.toml").read_text(encoding="utf-8") == FAST_RUN_STUDY
    assert (project / "notes.txt").exists()


def test_run_force_into_the_current_directory_is_refused(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    _write(tmp_path, "study.toml", FAST_RUN_STUDY)
    assert main(["run", "study.toml", "--out", ".", "--force"]) == 2
    assert capsys.readouterr().err.startswith("robotol: error: ")
    assert sorted(path.name for path in tmp_path.iterdir()) == ["study.toml"]


def test_init_file_honours_the_umask(tmp_path):
    previous = os.umask(0o022)
    try:
        assert main(["init", "--out", str(tmp_path / "study.toml")]) == 0
    finally:
        os.umask(previous)
    assert (tmp_path / "study.toml").stat().st_mode & 0o777 == 0o644


def test_init_out_with_trailing_slash_is_refused(work, capsys):
    assert_one_line_error(capsys, ["init", "--out", "newdir/"], "newdir", directory=work)


STUDY_FINDINGS = {
    "tolerance 1e308 (run then fails: 'position error is exactly zero', after RuntimeWarnings)": (
        "tolerances = [0.015, 0.03]",
        "tolerances = [0.015, 1e308]",
    ),
    "angle tolerance 1e6 deg": ("tolerances_deg = [0.15, 0.3]", "tolerances_deg = [0.15, 1e6]"),
    "tolerances loosest first (reference_case 'loosest' then picks the tightest)": (
        "tolerances_deg = [0.15, 0.3]",
        "tolerances_deg = [0.3, 0.15]",
    ),
    "joints_deg outside the joint limits": ("joints_deg = [0.0, 0.0]", "joints_deg = [720.0, 0.0]"),
}


@pytest.mark.parametrize("case", sorted(STUDY_FINDINGS))
def test_validate_refuses_meaningless_values(work, capsys, case):
    old, new = STUDY_FINDINGS[case]
    assert old in STUDY
    _write(work, "case.toml", STUDY.replace(old, new, 1))
    assert_one_line_error(capsys, ["validate", "case.toml"], directory=work)


@pytest.mark.parametrize(
    ("levels", "interactions"),
    [([2.5, 2], []), ("22", []), ([math.nan], []), (None, []), ([2, 2, 2], [(0, 1, 2)]), ([2, 2], ["AxB"])],
)
def test_choose_array_refuses_bad_levels(levels, interactions):
    with pytest.raises(DesignError) as raised:
        choose_array(levels, interactions)
    assert "\n" not in str(raised.value)


def test_study_file_read_is_bounded(tmp_path):
    import resource

    def limit_memory():
        resource.setrlimit(resource.RLIMIT_AS, (2 * 2**30, 2 * 2**30))

    completed = subprocess.run(
        [sys.executable, "-m", "robotol", "validate", "/dev/zero"],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        timeout=60,
        check=False,
        preexec_fn=limit_memory,
    )
    assert completed.returncode == 2, completed.stderr[-300:]
    assert completed.stderr.count("\n") == 1 and completed.stderr.startswith("robotol: error: ")


def test_init_with_a_non_utf8_file_name(tmp_path, capsys):
    target = tmp_path / "\udcff.toml"
    code = main(["init", "--out", str(target)])
    captured = capsys.readouterr()
    assert code in (0, 2)
    if code == 2:
        assert captured.err.startswith("robotol: error: ") and captured.err.count("\n") == 1
    assert sorted(path.name for path in tmp_path.iterdir() if path.name.startswith(".")) == []


# --- typos read as numbers, non-regular files, robot-file bounds, checks that validate runs before a run -----------


def _usage_error(capsys, argv) -> str:
    with pytest.raises(SystemExit) as raised:
        main([str(item) for item in argv])
    error = capsys.readouterr().err
    assert raised.value.code == 2
    assert error.count("\n") == 1 and error.startswith("robotol: error: "), error
    return error


@pytest.mark.parametrize(
    ("argv", "fragment"),
    [
        (["fk", "planar2", "--joints-deg", "1_0", "0"], "argument --joints-deg: '1_0' is not a number"),
        (["fk", "planar2", "--joints-deg", "nan", "0"], "argument --joints-deg: 'nan' is not a finite number"),
        (["fk", "planar2", "--joints-deg", "1e999", "0"], "'1e999' is not a finite number"),
        (["analyze", "data.csv", "--array", "L4", "--factors", "A", "--alpha", "0_1"], "'0_1' is not a number"),
        (["analyze", "data.csv", "--array", "L4", "--factors", "A", "--alpha", "inf"], "'inf' is not a finite"),
        (["arrays", "choose", "--levels", "2,2", "--search-limit", "1_0"], "expected a whole number >= 1"),
        (["run", "study.toml", "--out", "report", "--seed", "1_0"], "expected a whole number in 0 .. 2**63 - 1"),
    ],
)
def test_numbers_on_the_command_line_are_parsed_strictly(work, capsys, argv, fragment):
    before = _snapshot(work)
    assert fragment in _usage_error(capsys, argv)
    assert _snapshot(work) == before


@pytest.mark.parametrize(
    ("argv", "fragment"),
    [
        (["analyze", "data.csv", "--array", "L4", "--factors", "A", "--columns", "1_0"], "--columns '1_0'"),
        (["arrays", "choose", "--levels", "2,1_0"], "--levels '2,1_0'"),
        (["arrays", "choose", "--levels", "2,2", "--interactions", "1x0_2"], "--interactions '1x0_2'"),
    ],
)
def test_number_lists_on_the_command_line_are_parsed_strictly(work, capsys, argv, fragment):
    (work / "data.csv").write_text("1,2\n3,4\n5,6\n7,8\n", encoding="utf-8")
    assert_one_line_error(capsys, argv, fragment, directory=work)


def test_a_digit_separator_in_a_csv_cell_is_an_error_not_ten(work, capsys):
    # float("1_0") is 10: the S/N of run 2 used to change from 18.05 dB to -16.99 dB without a word.
    (work / "data.csv").write_text("0.1,0.2\n1_0,0.2\n0.1,0.2\n0.1,0.2\n", encoding="utf-8")
    assert_one_line_error(
        capsys,
        ["analyze", "data.csv", "--array", "L4", "--factors", "A,B"],
        "data.csv: line 2: column 1: '1_0' is not a number",
        directory=work,
    )


@pytest.mark.parametrize(
    ("content", "fragment"),
    [
        (b"\xef\xbb\xbf1,2\n3,4\n5,6\n7,8\n", None),
        (b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR", "data.csv: is a binary file, not a measured-data CSV"),
        ("y1,y2\n1,2\n3,4\n5,6\n7,caf\xe9\n".encode("latin-1"), "data.csv: is not UTF-8 text (byte 23: b'\\xe9')"),
    ],
)
def test_csv_input_follows_the_study_file_rules(work, capsys, content, fragment):
    (work / "data.csv").write_bytes(content)
    argv = ["analyze", "data.csv", "--array", "L4", "--factors", "A,B"]
    if fragment is None:
        assert main(argv) == 0, capsys.readouterr().err
        return
    assert_one_line_error(capsys, argv, fragment, directory=work)


@pytest.mark.parametrize(
    ("argv", "fragment"),
    [
        (
            ["validate", "pipe.toml"],
            "pipe.toml: cannot read the study file: is a FIFO (named pipe), not a regular file",
        ),
        (["robots", "show", "pipe.toml"], "pipe.toml: cannot read robot file: is a FIFO (named pipe), not a regular"),
        (["analyze", "pipe.toml", "--array", "L4", "--factors", "A"], "pipe.toml: cannot read the file: is a FIFO"),
    ],
)
def test_a_fifo_is_refused_at_once(work, capsys, argv, fragment):
    # Reading a FIFO without a writer used to block forever.
    os.mkfifo(work / "pipe.toml")
    assert_one_line_error(capsys, argv, fragment, directory=work)


@pytest.mark.parametrize(
    ("link", "fragment"),
    [
        ("a = 1e308\nalpha_deg = 0.0", "robot.toml:7: links[1].a: got 1e+308; a robot length is at most 1e+100"),
        ("a = 1.0\nalpha_deg = 1e308", "robot.toml:8: links[1].alpha_deg: got 1e+308; a fixed angle is at most 360"),
    ],
)
def test_robot_file_magnitudes_are_bounded(work, capsys, link, fragment):
    # fk used to print inf (with a numpy RuntimeWarning) or a meaningless pose, and exit 0.
    text = ROBOT.format(a="A").replace("a = A\nalpha_deg = 0.0", link)
    (work / "robot.toml").write_text(text, encoding="utf-8")
    assert_one_line_error(capsys, ["fk", "robot.toml", "--joints-deg", "0"], fragment, directory=work)


def test_robot_file_with_a_byte_order_mark_is_read(work, capsys):
    (work / "robot.toml").write_bytes(b"\xef\xbb\xbf" + ROBOT.format(a="1.0").encode("utf-8"))
    assert main(["fk", "robot.toml", "--joints-deg", "0"]) == 0
    assert "p (m): 1.000000 0.000000 0.000000" in capsys.readouterr().out


def test_a_factor_name_that_reads_as_an_interaction_is_refused_by_validate(work, capsys):
    # validate said OK and run failed at the end with "term ... is ambiguous" and no FILE:LINE.
    text = STUDY.replace('parameter = "a1"\n', 'parameter = "a1"\nname = "theta1xtheta2"\n').replace(
        "[estimators.taguchi]", '[[factors]]\nparameter = "theta2"\ntolerances_deg = [0.15, 0.3]\n[estimators.taguchi]'
    )
    _write(work, "named.toml", text)
    for command in (["validate", "named.toml"], ["run", "named.toml", "--out", "report"]):
        assert_one_line_error(
            capsys,
            command,
            'named.toml:11: factors[1].name: got "theta1xtheta2"; it reads as the interaction theta1 x theta2',
            directory=work,
        )


@pytest.mark.parametrize(
    ("old", "new", "fragment"),
    [
        (
            "tolerances = [0.015, 0.03]",
            "tolerances = [1e-300, 0.03]",
            "study.toml:11: factors[1].tolerances[1]: got 1e-300; a length tolerance must be at least 1.8e-11 cm",
        ),
        (
            "tolerances_deg = [0.15, 0.3]",
            "tolerances_deg = [1e-300, 0.3]",
            "study.toml:14: factors[2].tolerances_deg[1]: got 1e-300; an angle tolerance must be at least 5.73e-11 deg",
        ),
    ],
)
def test_tolerances_too_small_to_represent_are_refused_by_validate(work, capsys, old, new, fragment):
    # run used to fail at the end with "S/N ... is not finite".
    (work / "study.toml").write_text(STUDY.replace(old, new), encoding="utf-8")
    for command in (["validate", "study.toml"], ["run", "study.toml", "--out", "report"]):
        assert_one_line_error(capsys, command, fragment, directory=work)


SEVEN_FACTORS = [f"theta{index}" for index in range(1, 7)] + ["a2"]


def test_the_array_search_limit_is_a_study_key_named_in_study_words(work, capsys):
    factors = "".join(
        f'[[factors]]\nparameter = "{name}"\n{"tolerances" if name == "a2" else "tolerances_deg"} = [0.01, 0.02]\n'
        for name in SEVEN_FACTORS
    )
    pairs = ", ".join(f'["{a}", "{b}"]' for index, a in enumerate(SEVEN_FACTORS) for b in SEVEN_FACTORS[index + 1 :])
    text = (
        'schema_version = 1\n[study]\nname = "limit"\n[robot]\nbuiltin = "puma560"\n[[poses]]\n'
        f'joints_deg = [0, 10, 20, 0, 30, 0]\n{factors}[design.inner]\narray = "auto"\nsearch_limit = 10\n'
        f"interactions = [{pairs}]\n[estimators.analytic]\n"
    )
    _write(work, "limit.toml", text)
    error = assert_one_line_error(
        capsys, ["validate", "limit.toml"], "hit the limit of 10 placements", "search_limit = 100", directory=work
    )
    assert "on_limit" not in error and "search_limit=" not in error
    _write(work, "named.toml", text.replace('array = "auto"', 'array = "L64"'))
    assert_one_line_error(
        capsys, ["validate", "named.toml"], 'design.inner.search_limit: applies to array = "auto"', directory=work
    )


def test_arrays_choose_names_its_flag_when_the_search_limit_is_hit(work, capsys):
    interactions = ",".join(f"{a}x{b}" for a in range(1, 8) for b in range(a + 1, 8))
    error = assert_one_line_error(
        capsys,
        ["arrays", "choose", "--levels", "2,2,2,2,2,2,2", "--interactions", interactions, "--search-limit", "10"],
        "hit the limit of 10 placements",
        "raise it with --search-limit",
        directory=work,
    )
    assert "on_limit" not in error and "search_limit=" not in error


# --- study, optimize and analysis defects: tracebacks, overflow, unconverged solver, wrong defaults -----------------

ORTHOGONAL_INNER = ORTHOGONAL_STUDY + "[analysis]\nreference_case = 8\n"


@pytest.mark.parametrize(
    "estimators",
    [
        "[estimators.taguchi]\n",
        "[estimators.montecarlo]\nsamples = 100\n",
        "[estimators.taguchi]\n[estimators.montecarlo]\nsamples = 100\n",
    ],
    ids=["taguchi", "montecarlo", "taguchi+montecarlo"],
)
def test_orthogonal_inner_array_without_analytic_runs(work, capsys, estimators):
    _write(work, "case.toml", ORTHOGONAL_INNER + estimators)
    assert main(["run", "case.toml", "--out", "report"]) == 0
    captured = capsys.readouterr()
    assert "Traceback" not in captured.err and (work / "report" / "results.json").is_file()


def test_exponential_cost_coefficients_that_overflow_are_refused(work, capsys):
    text = (STUDY + OPTIMIZE).replace(
        'model = "reciprocal"\na = 2.0\nb = 0.03', 'model = "exponential"\na = 2.0\nb = 1e200\nc = 1e200'
    )
    _write(work, "case.toml", text)
    for command in ("validate", "optimize"):
        assert_one_line_error(
            capsys, [command, "case.toml"], "optimize.costs.a1.exponential.b: got 1e+200", "<= 1e+100", directory=work
        )


def test_optimize_aggregate_mean_is_refused_with_its_new_name(work, capsys):
    _write(work, "case.toml", (STUDY + OPTIMIZE).replace('aggregate = "worst"', 'aggregate = "mean"'))
    assert_one_line_error(capsys, ["optimize", "case.toml"], "optimize.aggregate", '"pooled"', directory=work)


def test_optimize_refuses_an_unconverged_search(work, capsys, monkeypatch):
    import scipy.optimize

    real = scipy.optimize.minimize

    def stalled(*arguments, **keywords):
        outcome = real(*arguments, **keywords)
        outcome.success, outcome.message = False, "Iteration limit reached"
        return outcome

    monkeypatch.setattr(scipy.optimize, "minimize", stalled)
    assert_one_line_error(
        capsys, ["optimize", "optimize.toml"], "did not converge (Iteration limit reached)", directory=work
    )


def test_exponential_cost_with_huge_coefficients_leaks_no_warning(work, capsys):
    text = (STUDY + OPTIMIZE).replace(
        'model = "reciprocal"\na = 2.0\nb = 0.03', 'model = "exponential"\na = 2.0\nb = 1e99\nc = 1e99'
    )
    _write(work, "case.toml", text)
    completed = subprocess.run(
        [sys.executable, "-W", "error::RuntimeWarning", "-m", "robotol", "optimize", "case.toml", "--format", "json"],
        capture_output=True,
        text=True,
        cwd=work,
        timeout=300,
        check=False,
    )
    assert completed.returncode == 0, completed.stderr[-500:]
    assert "Warning" not in completed.stderr
    assert '"converged": true' in completed.stdout


def test_init_with_a_robot_file_writes_a_starter_that_validates(work, capsys):
    robot = Path(__file__).resolve().parents[2] / "src" / "robotol" / "kinematics" / "robots" / "ur5.toml"
    _write(work, "my_arm.toml", robot.read_text(encoding="utf-8"))
    assert main(["init", "--robot", "my_arm.toml", "--out", "starter.toml"]) == 0
    assert 'file = "my_arm.toml"' in (work / "starter.toml").read_text(encoding="utf-8")
    capsys.readouterr()
    assert main(["validate", "starter.toml"]) == 0


def test_rpy_metric_at_the_ur5_singularity_is_flagged(work, capsys):
    text = (
        'schema_version = 1\n[study]\nname = "ur5"\n[robot]\nbuiltin = "ur5"\n[[poses]]\nname = "singular"\n'
        "joints_deg = [0, -90, 90, -90, 0, 0]\n"
        + "".join(f'[[factors]]\nparameter = "theta{joint}"\ntolerances_deg = [0.05, 0.1]\n' for joint in range(1, 7))
        + '[design.inner]\narray = "L8"\n[responses]\nmeasure = "orientation"\norientation_metric = "rpy"\n'
        "[estimators.taguchi]\n"
    )
    _write(work, "case.toml", text)
    assert main(["validate", "case.toml"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[1].startswith('warning: Orientation metric "rpy" at pose singular: pitch 90.00 deg')
