"""The RPY orientation metric near pitch = +-90 deg: geodesic is the default, and an "rpy" study is told which poses
are near the singularity and how much the metric inflates there (the UR5 at joints (0, -90, 90, -90, 0, 0))."""

import json
import tomllib

import numpy as np
import pytest

from robotol.cli import main
from robotol.kinematics.metrics import rotation_from_rpy, rpy_inflation, rpy_pitch_margin_deg
from robotol.study import StudyConfig, load_results, load_study, run_study
from robotol.study.rpy_check import inflated_rpy_poses

UR5 = """\
schema_version = 1
[study]
name = "ur5-singular"
[robot]
builtin = "ur5"
[[poses]]
name = "singular"
joints_deg = [0, -90, 90, -90, 0, 0]
[[poses]]
name = "near"
joints_deg = [0, -90, 90, -89.7, 0, 0]
[[poses]]
name = "away"
joints_deg = [0, -90, 90, -45, 30, 0]
{factors}
[responses]
measure = "orientation"
{metric}
[estimators.taguchi]
"""
FACTORS = "".join(f'[[factors]]\nparameter = "theta{joint}"\ntolerances_deg = [0.05, 0.1]\n' for joint in range(1, 7))


def _text(metric: str) -> str:
    return UR5.format(factors=FACTORS, metric=metric)


def test_geodesic_is_the_default_orientation_metric():
    config = StudyConfig.from_mapping(tomllib.loads(_text("")))
    assert config.responses.orientation_metric == "geodesic"
    assert load_study(config).rpy_inflation is None


def test_ur5_singular_pose_rpy_inflates_the_error_and_geodesic_does_not():
    rpy = run_study(StudyConfig.from_mapping(tomllib.loads(_text('orientation_metric = "rpy"'))))
    geodesic = run_study(StudyConfig.from_mapping(tomllib.loads(_text(""))))
    loosest = int(np.flatnonzero((rpy.design.levels == 1).all(axis=1))[0])  # every joint at 0.1 deg
    rms_rpy = np.sqrt(rpy.estimate("orientation", "taguchi").mean_square[loosest])
    rms_geodesic = np.sqrt(geodesic.estimate("orientation", "taguchi").mean_square[loosest])
    # The true rotation error is a fraction of a degree; the RPY distance at the singular pose is tens of degrees.
    assert np.all(rms_geodesic < 0.5)
    assert rms_rpy[0] > 50.0 and rms_rpy[0] / rms_geodesic[0] > 100.0
    inflation = rpy.poses.rpy_inflation
    assert inflation[0] > 100.0 and inflation[1] > 100.0 and inflation[2] < 1.5
    flagged = inflated_rpy_poses(rpy.poses.names, rpy.poses.rpy_deg, inflation)
    assert [item.pose for item in flagged] == ["singular", "near"]
    assert flagged[1].margin_deg == pytest.approx(0.3, abs=1e-6)
    assert geodesic.poses.rpy_inflation is None


def test_validate_and_report_name_the_inflated_poses(tmp_path, capsys):
    study = tmp_path / "ur5.toml"
    study.write_text(_text('orientation_metric = "rpy"'), encoding="utf-8")
    assert main(["validate", str(study)]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].startswith("OK ")
    warnings = [line for line in lines[1:] if line.startswith("warning: ")]
    assert len(warnings) == 2
    assert "pose singular: pitch 90.00 deg (0.00 deg from +90" in warnings[0]
    assert "pose near: pitch 89.70 deg (0.30 deg from +90" in warnings[1]
    assert "times the actual rotation angle" in warnings[1] and 'orientation_metric = "geodesic"' in warnings[1]

    assert main(["validate", str(study), "--format", "json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert [item["pose"] for item in summary["rpy_warnings"]] == ["singular", "near"]
    assert summary["rpy_warnings"][0]["inflation"] > 100.0

    assert main(["run", str(study), "--out", str(tmp_path / "report")]) == 0
    capsys.readouterr()
    markdown = (tmp_path / "report" / "report.md").read_text(encoding="utf-8")
    assert 'Orientation metric "rpy" at pose singular' in markdown
    loaded = load_results(tmp_path / "report" / "results.json")
    assert loaded.poses.rpy_inflation[0] > 100.0


def test_geodesic_study_gets_no_warning(tmp_path, capsys):
    study = tmp_path / "ur5.toml"
    study.write_text(_text(""), encoding="utf-8")
    assert main(["validate", str(study)]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].startswith("OK ") and not any(line.startswith("warning:") for line in lines)


def test_rpy_inflation_is_one_far_from_the_singularity_and_large_near_it():
    rng = np.random.default_rng(0)
    small = rng.normal(scale=1e-4, size=(200, 3))
    for pitch_deg, low, high in [(0.0, 0.9, 1.1), (60.0, 1.0, 2.0), (89.0, 20.0, 200.0)]:
        nominal = rotation_from_rpy(0.3, np.radians(pitch_deg), -0.2)
        perturbed = np.stack([nominal @ rotation_from_rpy(*row) for row in small])[:, np.newaxis]
        ratio = rpy_inflation(nominal[np.newaxis], perturbed)
        assert low < ratio[0] < high, (pitch_deg, ratio)
        assert rpy_pitch_margin_deg(nominal) == pytest.approx(90.0 - pitch_deg)
    nominal = np.eye(3)[np.newaxis]
    assert np.isnan(rpy_inflation(nominal, np.broadcast_to(nominal, (4, 1, 3, 3)))[0])


def test_inflation_in_pose_chunks_equals_one_batch(monkeypatch):
    import robotol.study.rpy_check as rpy_check
    from robotol.design.factors import tolerance_factor
    from robotol.design.noise import noise_plan
    from robotol.evaluate.poses import joint_poses
    from robotol.kinematics import load_robot

    robot = load_robot("ur5")
    joints = [[0, -90, 90, -90 + offset, 0, 0] for offset in (0.0, 0.3, 3.0, 30.0, 60.0)]
    poses = joint_poses(robot, joints, degrees=True)
    factors = [tolerance_factor(f"theta{joint}", [0.05, 0.1], degrees=True) for joint in range(1, 7)]
    whole = rpy_check.rpy_inflation_of_poses(robot, poses, factors, noise_plan(6))
    monkeypatch.setattr(rpy_check, "_BATCH_EVALUATIONS", 1)
    chunked = rpy_check.rpy_inflation_of_poses(robot, poses, factors, noise_plan(6))
    assert np.allclose(whole, chunked, rtol=1e-12) and whole[0] > 100.0 and whole[-1] < 1.5
