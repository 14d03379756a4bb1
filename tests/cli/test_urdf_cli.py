"""End to end: ``robotol robots show FILE.urdf``, ``robotol fk FILE.urdf``, ``robotol init --robot FILE.urdf`` and
hostile URDF files (one line, exit 2, no traceback)."""

import json
import subprocess
import sys
import tomllib
from pathlib import Path

import numpy as np
import pytest

from robotol.cli import main
from robotol.kinematics import forward_kinematics, load_urdf

DATA = Path(__file__).parents[1] / "data" / "urdf"
UR5 = DATA / "ur5_robot.urdf"
PANDA = DATA / "panda.urdf"


def test_robots_show_prints_the_chain(capsys):
    assert main(["robots", "show", str(UR5), "--base", "base_link", "--tip", "tool0"]) == 0
    output = capsys.readouterr().out
    assert "convention: URDF chain" in output
    row = next(line for line in output.splitlines() if line.startswith("shoulder_lift_joint"))
    assert row.split() == [
        "shoulder_lift_joint",
        "revolute",
        "0",
        "0.13585",
        "0",
        "0",
        "90",
        "0",
        "0",
        "1",
        "0",
        "[-360,",
        "360]",
        "deg",
    ]
    assert "chain base_link to tool0" in output
    assert main(["robots", "show", str(PANDA), "--tip", "panda_hand_tcp", "--format", "json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert [joint["joint"] for joint in data["joints"]] == [f"panda_joint{index}" for index in range(1, 8)]
    assert data["joints"][3]["limits_deg"][0] == pytest.approx(np.degrees(-3.0718))
    assert "panda_joint4.offset_deg" in data["parameters"]


def test_fk_of_a_urdf_file_equals_the_library(capsys):
    joints = [10.0, -80.0, 45.0, -60.0, 30.0, 15.0]
    assert main(["fk", str(UR5), "--tip", "tool0", "--joints-deg", *map(str, joints), "--format", "json"]) == 0
    data = json.loads(capsys.readouterr().out)
    pose = forward_kinematics(load_urdf(UR5, tip_link="tool0"), np.radians(joints))
    np.testing.assert_allclose(data["p"], pose.position, atol=1e-15)
    np.testing.assert_allclose(data["R"], pose.rotation, atol=1e-15)


def test_fk_names_the_urdf_joint_outside_its_limits(capsys):
    assert main(["fk", str(UR5), "--tip", "tool0", "--joints-deg", "0", "0", "200", "0", "0", "0"]) == 2
    error = capsys.readouterr().err
    assert "joint 3 (elbow_joint) of robot 'ur5'" in error and "outside its limits [-180, 180] deg" in error


def test_init_writes_a_urdf_starter_that_validates_and_runs(tmp_path, capsys):
    study = tmp_path / "arm" / "study.toml"
    study.parent.mkdir()
    assert main(["init", "--robot", str(PANDA), "--tip", "panda_hand_tcp", "--out", str(study)]) == 0
    config = tomllib.loads(study.read_text())
    assert (study.parent / config["robot"]["urdf"]).resolve() == PANDA.resolve()
    assert config["robot"]["base_link"] == "panda_link0" and config["robot"]["tip_link"] == "panda_hand_tcp"
    parameters = [factor["parameter"] for factor in config["factors"]]
    assert parameters[:2] == ["panda_joint1.offset_deg", "panda_joint1.z"]
    capsys.readouterr()
    assert main(["validate", str(study)]) == 0
    output = capsys.readouterr().out
    assert output.startswith("OK ")
    assert "note: No effect: panda_joint7.offset_deg cannot move the position" in output
    assert main(["validate", str(study), "--format", "json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["no_effect"] == ["panda_joint7.offset_deg"] and isinstance(summary["redundant"], list)
    assert main(["run", str(study), "--out", str(tmp_path / "report")]) == 0
    report = (tmp_path / "report" / "report.md").read_text()
    assert "No effect: panda_joint7.offset_deg" in report


def test_init_refuses_chain_options_for_a_builtin(tmp_path):
    assert main(["init", "--robot", "ur5", "--tip", "tool0", "--out", str(tmp_path / "s.toml")]) == 2
    assert not (tmp_path / "s.toml").exists()


HOSTILE = {
    "entity-expansion": '<?xml version="1.0"?><!DOCTYPE r [<!ENTITY a "aa"><!ENTITY b "&a;&a;">]><robot name="&b;"/>',
    "external-entity": '<?xml version="1.0"?><!DOCTYPE r [<!ENTITY x SYSTEM "file:///etc/passwd">]><robot name="&x;"/>',
    "loop": """<robot name="loop"><link name="a"/><link name="b"/><link name="c"/>
        <joint name="j" type="fixed"><parent link="b"/><child link="c"/></joint>
        <joint name="k" type="fixed"><parent link="c"/><child link="b"/></joint></robot>""",
    "nan-origin": """<robot name="n"><link name="a"/><link name="b"/><joint name="j" type="continuous">
        <parent link="a"/><child link="b"/><origin xyz="0 nan 0"/></joint></robot>""",
    "missing-parent": """<robot name="m"><link name="b"/><joint name="j" type="continuous">
        <parent link="a"/><child link="b"/></joint></robot>""",
    "unknown-type": """<robot name="u"><link name="a"/><link name="b"/><joint name="j" type="ball">
        <parent link="a"/><child link="b"/></joint></robot>""",
}


@pytest.mark.parametrize("case", [*HOSTILE, "huge"])
def test_hostile_urdf_is_one_line_and_exit_2(tmp_path, case):
    path = tmp_path / "robot.urdf"
    if case == "huge":
        with path.open("wb") as stream:
            stream.truncate(100 * 2**20)
    else:
        path.write_text(HOSTILE[case])
    completed = subprocess.run(
        [sys.executable, "-m", "robotol", "robots", "show", str(path)], capture_output=True, text=True, check=False
    )
    assert completed.returncode == 2
    assert completed.stdout == ""
    lines = completed.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("robotol: error: ") and str(path) in lines[0]
    assert "Traceback" not in completed.stderr
