"""Pose sets ([[pose_sets]]): generation, stable names, unreachable points, bad sets, and equality with [[poses]]."""

import json

import numpy as np
import pytest

from robotol.cli import main
from robotol.design.pose_sets import grid_points, grid_weights, pose_set_names, sample_points
from robotol.study import load_study, run_study

HEAD = """\
schema_version = 1
[study]
name = "sets"
[robot]
builtin = "planar2"
"""
FACTORS = """\
[[factors]]
parameter = "a1"
tolerances = [0.01, 0.02]
[[factors]]
parameter = "theta2"
tolerances_deg = [0.1, 0.2]
[estimators.montecarlo]
samples = 300
seed = 4
[estimators.analytic]
"""


def _write(tmp_path, body, name="study.toml"):
    path = tmp_path / name
    path.write_text(HEAD + body + FACTORS, encoding="utf-8")
    return path


def test_names_are_stable_and_padded():
    assert pose_set_names("grid", 3) == ("grid-0001", "grid-0002", "grid-0003")
    assert pose_set_names("s", 12345)[-1] == "s-12345"


def test_grid_points_and_weights():
    points = grid_points([0.0, -1.0], [2.0, 1.0], (3, 2))
    assert points.tolist() == [[0, -1], [0, 1], [1, -1], [1, 1], [2, -1], [2, 1]]
    # The trapezoid shares sum to the box's area; an axis of one point takes the middle of its range.
    assert grid_weights([0.0, -1.0], [2.0, 1.0], (3, 2)).sum() == pytest.approx(4.0)
    assert grid_points([0.0], [4.0], 1).tolist() == [[2.0]]


def test_sobol_sample_is_seeded_and_within_the_box():
    first = sample_points([-1.0, 0.0], [1.0, 5.0], 64, method="sobol", seed=7)
    again = sample_points([-1.0, 0.0], [1.0, 5.0], 64, method="sobol", seed=7)
    other = sample_points([-1.0, 0.0], [1.0, 5.0], 64, method="sobol", seed=8)
    assert np.array_equal(first, again) and not np.array_equal(first, other)
    assert first.min(axis=0).tolist() >= [-1.0, 0.0] and first.max(axis=0).tolist() <= [1.0, 5.0]
    hypercube = sample_points([0.0], [1.0], 10, method="latin-hypercube", seed=1)
    # A Latin hypercube has one point in each tenth of the range.
    assert sorted(np.floor(hypercube[:, 0] * 10).astype(int).tolist()) == list(range(10))


def test_joint_grid_and_hand_poses_together(tmp_path):
    body = """\
[[poses]]
name = "home"
joints_deg = [0, 0]
[[pose_sets]]
method = "grid"
points = [3, 2]
ranges_deg = [[-90, 90], [10, 50]]
"""
    resolved = load_study(_write(tmp_path, body))
    assert resolved.poses.names == ("home", *(f"grid-000{index}" for index in range(1, 7)))
    degrees = np.degrees(resolved.poses.joints[1:])
    assert np.allclose(degrees, [[-90, 10], [-90, 50], [0, 10], [0, 50], [90, 10], [90, 50]])
    assert resolved.pose_sets[0].count == 6


def test_cartesian_grid_lists_unreachable_points(tmp_path):
    # planar2 reaches 2..18 cm from its base: the box's corners at the origin and at (14, 14) are out of reach.
    body = """\
[[pose_sets]]
name = "box"
space = "cartesian"
method = "grid"
points = [3, 3, 1]
box_low = [0, 0, 0]
box_high = [14, 14, 0]
"""
    resolved = load_study(_write(tmp_path, body))
    pose_set = resolved.pose_sets[0]
    assert pose_set.generated == 9
    assert pose_set.unreachable_names == ("box-0001", "box-0009")
    assert pose_set.unreachable_positions.tolist() == [[0.0, 0.0, 0.0], [14.0, 14.0, 0.0]]
    assert "cannot reach" in pose_set.unreachable_reasons[1]
    assert resolved.poses.names[0] == "box-0002" and len(resolved.poses.names) == 7
    assert np.allclose(resolved.poses.position[:, :2], pose_set.coordinates[:, :2], atol=1e-5)


def test_validate_lists_the_unreachable_points(tmp_path, capsys):
    body = """\
[[pose_sets]]
name = "box"
space = "cartesian"
method = "grid"
points = [3, 3, 1]
box_low = [0, 0, 0]
box_high = [14, 14, 0]
"""
    path = _write(tmp_path, body)
    assert main(["validate", str(path)]) == 0
    lines = capsys.readouterr().out.splitlines()
    expected = "  pose set 'box': cartesian grid, 9 points, 7 poses, 2 unreachable left out (box-0001, box-0009)"
    assert lines[1] == expected
    assert main(["validate", str(path), "--format", "json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["unreachable_points"] == 2
    assert summary["pose_sets"] == [
        {
            "name": "box",
            "space": "cartesian",
            "method": "grid",
            "points": 9,
            "poses": 7,
            "unreachable": ["box-0001", "box-0009"],
        }
    ]


def test_csv_pose_set(tmp_path):
    (tmp_path / "poses.csv").write_text("theta1,theta2\n0,10\n# a comment\n\n30,-20\n", encoding="utf-8")
    body = """\
[[pose_sets]]
name = "measured"
method = "csv"
file = "poses.csv"
"""
    resolved = load_study(_write(tmp_path, body))
    assert resolved.poses.names == ("measured-0001", "measured-0002")
    assert np.allclose(np.degrees(resolved.poses.joints), [[0, 10], [30, -20]])


def _per_pose_sn(result, response="position"):
    return {estimator: result.estimate(response, estimator).sn for estimator in ("montecarlo", "analytic")}


def test_generated_pose_sn_equals_hand_written(tmp_path):
    generated = load_study(_write(tmp_path, '[[pose_sets]]\nmethod = "sobol"\nsamples = 8\nseed = 2\n', "a.toml"))
    hand = "".join(
        f'[[poses]]\nname = "{name}"\njoints_deg = [{float(values[0])!r}, {float(values[1])!r}]\n'
        for name, values in zip(generated.poses.names, np.degrees(generated.poses.joints), strict=True)
    )
    first = _per_pose_sn(run_study(generated.study))
    second = _per_pose_sn(run_study(_write(tmp_path, hand, "b.toml")))
    for estimator in first:
        assert np.allclose(first[estimator], second[estimator], rtol=0.0, atol=1e-12)


def test_cartesian_pose_sn_equals_hand_written_target(tmp_path):
    body = """\
[[pose_sets]]
space = "cartesian"
method = "grid"
points = [2, 1, 1]
box_low = [5, 3, 0]
box_high = [12, 3, 0]
"""
    generated = run_study(_write(tmp_path, body, "a.toml"))
    hand = "[[poses]]\nposition = [5, 3, 0]\n[[poses]]\nposition = [12, 3, 0]\n"
    written = run_study(_write(tmp_path, hand, "b.toml"))
    first, second = _per_pose_sn(generated), _per_pose_sn(written)
    for estimator in first:
        assert np.allclose(first[estimator], second[estimator], rtol=0.0, atol=1e-12)


BAD_SETS = [
    ('method = "grid"\npoints = 0\n', "points"),
    ('method = "sobol"\nsamples = 0\n', "samples"),
    ('method = "grid"\npoints = [3, 3]\nranges_deg = [[-90, 90], [0, 200]]\n', "outside the joint limits"),
    ('method = "grid"\npoints = 2\nranges_deg = [[10, -10], [0, 20]]\n', "low must be <= high"),
    ('method = "grid"\n', "needs the key points"),
    ('method = "sobol"\nsamples = 4\npoints = 3\n', 'applies to method "grid" only'),
    ('method = "grid"\npoints = [2, 2, 2]\n', "one per joint"),
    (
        'space = "cartesian"\nmethod = "grid"\npoints = 2\nbox_low = [30, 30, 0]\nbox_high = [40, 40, 0]\n',
        "none of the 8 Cartesian points",
    ),
    ('method = "csv"\nfile = "ragged.csv"\n', "line 3: 1 cells, expected 2"),
    ('method = "csv"\nfile = "nan.csv"\n', "line 2: column 2: 'nan' is not a finite number"),
    ('method = "csv"\nfile = "empty.csv"\n', "no data rows"),
    ('method = "csv"\nfile = "outside.csv"\n', "line 1: joint 2 = 270 deg is outside the joint limits"),
]


@pytest.mark.parametrize(("body", "expected"), BAD_SETS, ids=[item[1] for item in BAD_SETS])
def test_bad_pose_set_is_one_line_exit_2(body, expected, tmp_path, capsys):
    (tmp_path / "ragged.csv").write_text("1,2\n3,4\n5\n", encoding="utf-8")
    (tmp_path / "nan.csv").write_text("a,b\n1,nan\n", encoding="utf-8")
    (tmp_path / "empty.csv").write_text("a,b\n", encoding="utf-8")
    (tmp_path / "outside.csv").write_text("0,270\n", encoding="utf-8")
    path = _write(tmp_path, "[[pose_sets]]\n" + body)
    out = tmp_path / "out"
    code = main(["run", str(path), "--out", str(out)])
    captured = capsys.readouterr()
    assert code == 2
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and expected in lines[0] and "Traceback" not in captured.err
    assert "pose_sets" in lines[0] and not out.exists()


def test_study_without_any_pose_is_refused(tmp_path, capsys):
    assert main(["validate", str(_write(tmp_path, ""))]) == 2
    assert "the study has no poses" in capsys.readouterr().err


def test_repeated_prefix_and_name_clash_are_refused(tmp_path, capsys):
    twice = '[[pose_sets]]\nmethod = "sobol"\nsamples = 2\n[[pose_sets]]\nmethod = "sobol"\nsamples = 2\n'
    assert main(["validate", str(_write(tmp_path, twice))]) == 2
    assert "name prefix 'sobol' of pose set 1" in capsys.readouterr().err
    clash = '[[poses]]\nname = "sobol-0001"\njoints_deg = [0, 0]\n[[pose_sets]]\nmethod = "sobol"\nsamples = 2\n'
    assert main(["validate", str(_write(tmp_path, clash))]) == 2
    assert "already the name of a [[poses]] entry" in capsys.readouterr().err
