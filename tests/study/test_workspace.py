"""The workspace view: shares, volume weights, regions, rankings on the worst pose, the mean and per region, and
the report's maps with their CSV data."""

import json

import numpy as np
import pytest

from robotol.cli import main
from robotol.study import load_results, run_study

PLANAR = """\
schema_version = 1
[study]
name = "planar-workspace"
[robot]
builtin = "planar2"
[[factors]]
parameter = "a1"
tolerances = [0.01, 0.02]
[[factors]]
parameter = "theta1"
tolerances_deg = [0.05, 0.1]
[estimators.analytic]
"""
# theta1's deviation moves the tool by its distance from the base (18 cm stretched out, 2 cm folded back), a1's
# by itself: the stretched arm is the least accurate, and there theta1 matters most, folded back a1 does.
JOINT_GRID = """\
[[pose_sets]]
method = "grid"
points = [1, 5]
ranges_deg = [[0, 0], [0, 180]]
[workspace]
sn_threshold_db = 31
region_bins = 2
"""


@pytest.fixture
def joint_result(tmp_path):
    path = tmp_path / "study.toml"
    path.write_text(PLANAR + JOINT_GRID, encoding="utf-8")
    return run_study(path)


def test_per_pose_values_and_share(joint_result):
    view = joint_result.workspace.response("position")
    estimate = joint_result.estimate("position", "analytic")
    assert view.case == joint_result.analysis("position").improvement.reference
    assert view.pose_names == tuple(f"grid-000{index}" for index in range(1, 6))
    assert np.array_equal(view.sn, estimate.sn[view.case])
    assert np.allclose(view.rms, 10 ** (-view.sn / 20))
    assert view.share_poses == pytest.approx(np.mean(view.sn >= 31.0))
    assert 0.0 < view.share_poses < 1.0 and view.share_volume is None
    # The S/N rises as the arm folds (joint 2 from 0 to 180 deg).
    assert np.all(np.diff(view.sn) > 0) and view.worst_pose == "grid-0001"


def test_regions_and_rankings_disagree(joint_result):
    view = joint_result.workspace.response("position")
    labels = [region.label for region in view.regions]
    assert labels == ["grid: joint 2 0..90 deg", "grid: joint 2 90..180 deg"]
    # Ranges are half-open but the last: 90 deg belongs to the second region.
    assert view.worst_region == 0 and (view.regions[0].poses, view.regions[1].poses) == (2, 3)
    assert view.ranking_worst_pose.factors == ("theta1", "a1")
    assert view.regions[0].ranking.factors == ("theta1", "a1")
    assert view.regions[1].ranking.factors == view.ranking_mean.factors == ("a1", "theta1")
    assert not view.rankings_agree
    assert view.disagreements() == (view.ranking_worst_pose, view.regions[0].ranking)


def test_cartesian_volume_share(tmp_path):
    body = """\
[[pose_sets]]
space = "cartesian"
method = "grid"
points = [5, 1, 1]
box_low = [4, 0, 0]
box_high = [16, 0, 0]
[workspace]
sn_threshold_db = 31
"""
    path = tmp_path / "study.toml"
    path.write_text(PLANAR + body, encoding="utf-8")
    result = run_study(path)
    view = result.workspace.response("position")
    pose_set = result.workspace.pose_sets[0]
    # Trapezoid shares along x: the end points stand for half a spacing (1.5 cm), the inner ones for 3 cm.
    assert pose_set.weights.tolist() == [1.5, 3.0, 3.0, 3.0, 1.5]
    # The S/N falls with the distance from the base: the three nearest points (x = 4, 7, 10 cm) are above.
    assert (view.sn >= 31.0).tolist() == [True, True, True, False, False]
    assert view.share_poses == pytest.approx(0.6)
    assert view.share_volume == pytest.approx(7.5 / 12.0)


def test_results_json_round_trip_and_report(tmp_path, capsys):
    path = tmp_path / "study.toml"
    two_joints = JOINT_GRID.replace("points = [1, 5]", "points = [2, 5]").replace("[0, 0]", "[0, 90]")
    path.write_text(PLANAR + two_joints + "map_joints = [1, 2]\n", encoding="utf-8")
    out = tmp_path / "out"
    assert main(["run", str(path), "--out", str(out)]) == 0
    assert "Workspace, position (analytic S/N at case" in capsys.readouterr().out
    data = json.loads((out / "results.json").read_text(encoding="utf-8"))
    view = data["workspace"]["responses"][0]
    assert {"sn", "rms", "share_poses", "share_volume", "regions", "worst_region", "ranking_mean"} <= set(view)
    again = load_results(out / "results.json").workspace.response("position")
    assert again.regions[0].label == "grid: joint 1 0..45 deg, joint 2 0..90 deg" and not again.rankings_agree
    csv_lines = (out / "workspace_poses_position.csv").read_text(encoding="utf-8").splitlines()
    assert len(csv_lines) == 11 and csv_lines[0].startswith("pose,pose set,joint 1")
    for name in ("workspace_positions_position", "workspace_joints_position", "workspace_histogram_position"):
        assert (out / "figures" / f"{name}.png").stat().st_size > 1000
    html = (out / "report.html").read_text(encoding="utf-8")
    assert "Workspace maps of the position S/N" in html and "workspace_poses_position.csv" in html


def test_workspace_keys_are_checked(tmp_path, capsys):
    path = tmp_path / "study.toml"
    path.write_text(PLANAR + JOINT_GRID + "map_joints = [1, 3]\n", encoding="utf-8")
    assert main(["validate", str(path)]) == 2
    assert "workspace.map_joints[2]: got 3; robot 'planar2' has joints 1..2" in capsys.readouterr().err
    path.write_text(PLANAR + JOINT_GRID + "case = 9\n", encoding="utf-8")
    assert main(["validate", str(path)]) == 2
    assert "workspace.case" in capsys.readouterr().err
    without_sets = "[[poses]]\njoints_deg = [0, 0]\n[workspace]\nsn_threshold_db = 30\n"
    path.write_text(PLANAR + without_sets, encoding="utf-8")
    assert main(["validate", str(path)]) == 2
    assert "summarises the poses of [[pose_sets]], and the study has none" in capsys.readouterr().err


def test_sn_per_pose_figure_labels_at_most_forty_poses(tmp_path, monkeypatch):
    from robotol.report import figures

    path = tmp_path / "study.toml"
    path.write_text(PLANAR + '[[pose_sets]]\nmethod = "sobol"\nsamples = 200\n', encoding="utf-8")
    result = run_study(path)
    drawn = []
    monkeypatch.setattr(figures, "png_bytes", lambda figure: drawn.append(figure) or b"")
    figures.sn_per_pose_figure(result, "position", "analytic")
    labels = [label.get_text() for label in drawn[0].axes[0].get_xticklabels()]
    assert 20 <= len(labels) <= 40 and labels[:2] == ["sobol-0001", "sobol-0006"]
