"""End to end: ``robotol robots list`` and ``robotol robots show``."""

import json
import subprocess
import sys

from robotol.cli import main
from robotol.kinematics import builtin_robot_names


def test_list_names_every_builtin_robot(capsys):
    assert main(["robots", "list"]) == 0
    output = capsys.readouterr().out
    lines = output.splitlines()
    assert lines[0].split()[:4] == ["NAME", "JOINTS", "CONVENTION", "UNIT"]
    assert [line.split()[0] for line in lines[1:]] == list(builtin_robot_names())
    assert any(line.startswith("rhino") and " in " in line for line in lines)


def test_list_json(capsys):
    assert main(["robots", "list", "--format", "json"]) == 0
    records = json.loads(capsys.readouterr().out)
    by_name = {record["name"]: record for record in records}
    assert by_name["stanford"]["joint_types"][2] == "prismatic"
    assert by_name["panda"]["convention"] == "modified"
    assert by_name["planar2"]["length_unit"] == "cm"


def test_show_prints_table_with_units_and_source(capsys):
    assert main(["robots", "show", "rhino"]) == 0
    output = capsys.readouterr().out
    assert "length unit: in; angles in degrees" in output
    assert "source: 'Tolerance specification of robot kinematic parameters" in output
    assert "d (in)" in output and "alpha (deg)" in output
    row4 = next(line for line in output.splitlines() if line.startswith("4 "))
    assert row4.split()[:6] == ["4", "revolute", "0", "0", "9.375", "-90"]


def test_show_modified_labels_previous_link_columns(capsys):
    assert main(["robots", "show", "panda"]) == 0
    output = capsys.readouterr().out
    assert "a(i-1) (m)" in output and "alpha(i-1) (deg)" in output
    assert "tool (4x4 rows, m): 1 0 0 0; 0 1 0 0; 0 0 1 0.107; 0 0 0 1" in output


def test_show_json_round_trips_the_table(capsys):
    assert main(["robots", "show", "stanford", "--format", "json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["length_unit"] == "m"
    assert data["source"]
    third = data["links"][2]
    assert third["type"] == "prismatic"
    assert third["limits"] == [0.3048, 1.27]
    assert third["theta_offset_deg"] == -90.0
    assert data["tool"] == [[1.0, 0, 0, 0], [0, 1.0, 0, 0], [0, 0, 1.0, 0], [0, 0, 0, 1.0]]


def test_show_accepts_a_toml_path(tmp_path, capsys):
    path = tmp_path / "arm.toml"
    path.write_text(
        'name = "arm"\nconvention = "standard"\nlength_unit = "mm"\n'
        '[[links]]\njoint = "prismatic"\nd = 0\na = 5\nalpha_deg = 0\nlimits = [0, 100]\n'
    )
    assert main(["robots", "show", str(path)]) == 0
    output = capsys.readouterr().out
    assert "robot: arm" in output and "[0, 100] mm" in output


def test_show_unknown_robot_is_one_line_exit_2():
    completed = subprocess.run(
        [sys.executable, "-m", "robotol", "robots", "show", "nosuch"], capture_output=True, text=True, check=False
    )
    assert completed.returncode == 2
    assert completed.stdout == ""
    lines = completed.stderr.strip().splitlines()
    assert len(lines) == 1
    assert lines[0].startswith("robotol: error: unknown robot 'nosuch'; built-in robots are ")


def test_show_malformed_file_is_one_line_exit_2(tmp_path, capsys):
    path = tmp_path / "bad.toml"
    path.write_text('name = "bad"\nconvention = "standard"\nlength_unit = "m"\n[[links]]\njoint = "revolute"\n')
    assert main(["robots", "show", str(path)]) == 2
    error = capsys.readouterr().err
    assert error == f"robotol: error: {path}:4: links[1].d: is required\n"


def test_robots_without_action_exits_2(capsys):
    assert main(["robots"]) == 2
    assert "usage: robotol robots" in capsys.readouterr().err
