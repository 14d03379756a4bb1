"""End to end: ``robotol optimize`` on the two-link example and on broken or infeasible variants."""

import contextlib
import io
import json
import re
from pathlib import Path

import pytest

from robotol.cli import main

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "two_link_optimize.toml"
REQUIRED = {"tolerances", "cost", "sn_db", "rms_error", "feasible", "confirmed_by_montecarlo", "pareto"}


def _run(capsys, *argv):
    code = main(list(argv))
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def _variant(tmp_path, **replacements):
    text = EXAMPLE.read_text(encoding="utf-8")
    text = text.replace("samples = 200000", "samples = 2000").replace("samples = 4096", "samples = 256")
    for old, new in replacements.items():
        assert old in text, old
        text = text.replace(old, new)
    path = tmp_path / "study.toml"
    path.write_text(text, encoding="utf-8")
    return path


@pytest.fixture(scope="module")
def example_json():
    stream = io.StringIO()
    with contextlib.redirect_stdout(stream):
        code = main(["optimize", str(EXAMPLE), "--format", "json"])
    assert code == 0
    return json.loads(stream.getvalue())


def test_json_has_the_documented_shape(example_json):
    data = example_json
    assert set(data) >= REQUIRED
    assert set(data["tolerances"]) == {"a1", "a2", "theta1", "theta2"}
    assert all(isinstance(value, float) for value in data["tolerances"].values())
    assert isinstance(data["cost"], float) and isinstance(data["feasible"], bool)
    assert set(data["confirmed_by_montecarlo"]) >= {"sn_db", "samples"}
    assert data["confirmed_by_montecarlo"]["samples"] == 200000
    assert all(set(point) >= {"cost", "sn_db"} for point in data["pareto"])
    assert data["units"] == {"a1": "cm", "a2": "cm", "theta1": "deg", "theta2": "deg"}


def test_example_meets_its_target_and_monte_carlo_confirms_it(example_json):
    data = example_json
    assert data["feasible"] is True
    assert data["sn_db"] >= 22.0 - 1e-9
    assert data["rms_error"] == pytest.approx(10 ** (-22.0 / 20), rel=1e-6)
    # 200,000 samples: the standard error of the S/N is about 0.01 dB.
    assert data["confirmed_by_montecarlo"]["sn_db"] == pytest.approx(22.0, abs=0.05)
    # Tolerances in degrees for the joints, inside the stated bounds.
    assert 0.02 <= data["tolerances"]["theta1"] <= 1.0 and 0.005 <= data["tolerances"]["a1"] <= 0.1
    # theta1 (lever arm 18 cm) must be held tighter than theta2 (8 cm) at the same cost model.
    assert data["tolerances"]["theta1"] < data["tolerances"]["theta2"]
    assert data["tolerances"]["a1"] == pytest.approx(data["tolerances"]["a2"], rel=1e-6)  # symmetric links
    expected_cost = sum(
        a + b / data["tolerances"][name]
        for name, a, b in (("a1", 2.0, 0.03), ("a2", 2.0, 0.03), ("theta1", 5.0, 0.6), ("theta2", 5.0, 0.6))
    )
    assert data["cost"] == pytest.approx(expected_cost, rel=1e-12)


def test_pareto_front_is_monotone_and_contains_a_design_near_the_optimum(example_json):
    costs = [point["cost"] for point in example_json["pareto"]]
    sn = [point["sn_db"] for point in example_json["pareto"]]
    assert len(costs) >= 10
    assert costs == sorted(costs) and sn == sorted(sn)
    assert min(abs(value - example_json["cost"]) for value in costs) < 1e-9
    assert example_json["ranking"]["most_significant_sobol"] == "theta1"
    assert example_json["ranking"]["most_significant_anova"] == "theta1"


def test_text_output(capsys, tmp_path):
    code, out, err = _run(capsys, "optimize", str(_variant(tmp_path)))
    assert code == 0 and err == ""
    assert "cost:" in out and "theta1" in out and "dB" in out
    assert "rank agreement with the Taguchi ANOVA (its S/N worst over poses, as the target)" in out


def test_infeasible_target_is_one_line_exit_2(capsys, tmp_path):
    code, out, err = _run(capsys, "optimize", str(_variant(tmp_path, **{"min_sn_db = 22.0": "min_sn_db = 45.0"})))
    assert code == 2 and out == ""
    assert err.count("\n") == 1
    assert "min_sn_db = 45 dB" in err
    best = float(re.search(r"best achievable is ([0-9.]+) dB", err).group(1))
    assert best == pytest.approx(40.12, abs=0.01)  # every tolerance at its lower bound


def test_study_without_optimize_section(capsys, tmp_path):
    text = EXAMPLE.read_text(encoding="utf-8").split("[optimize]")[0]
    path = tmp_path / "plain.toml"
    path.write_text(text, encoding="utf-8")
    code, out, err = _run(capsys, "optimize", str(path))
    assert code == 2 and out == "" and err.count("\n") == 1
    assert "no [optimize] section" in err


@pytest.mark.parametrize(
    ("old", "new", "message"),
    [
        ("[optimize.costs.theta2]", "[optimize.costs.theta3]", "theta3"),
        ("target = { min_sn_db = 22.0 }", 'target = { max_rms_error = 0.08, unit = "mm" }', "'mm'"),
        ('model = "reciprocal"\na = 2.0', 'model = "eval(1)"\na = 2.0', "reciprocal"),
        ("b = 0.03\nbounds = [0.005, 0.1]", "b = -0.03\nbounds = [0.005, 0.1]", "b"),
        ('method = "continuous"', 'method = "genetic"', "continuous"),
    ],
)
def test_bad_optimize_sections_are_one_line_errors(capsys, tmp_path, old, new, message):
    code, out, err = _run(capsys, "optimize", str(_variant(tmp_path, **{old: new})))
    assert code == 2 and out == ""
    assert err.startswith("robotol: error: ") and err.count("\n") == 1
    assert message in err


def test_rms_target_in_the_robot_unit(capsys, tmp_path):
    path = _variant(tmp_path, **{"target = { min_sn_db = 22.0 }": 'target = { max_rms_error = 0.05, unit = "cm" }'})
    code, out, err = _run(capsys, "optimize", str(path), "--format", "json")
    assert code == 0, err
    data = json.loads(out)
    assert data["rms_error"] <= 0.05 * (1 + 1e-9)
    assert data["target"]["kind"] == "max_rms_error"


RHINO_OPTIMIZE = """
[optimize]
response = "position"
aggregate = "worst"
target = { min_sn_db = 35.0 }
montecarlo = { samples = 5000, seed = 1 }
sobol = { samples = 1024, seed = 2 }
"""


def test_rhino_position_study_ranks_theta4_first_and_widens_theta5(capsys, tmp_path):
    # The paper's Rhino study file with grades 0.05 / 0.10 / 0.20 deg per joint at cost 1 + 0.1 / t.
    text = (EXAMPLE.parent / "paper_rhino.toml").read_text(encoding="utf-8") + RHINO_OPTIMIZE
    for joint in range(1, 6):
        text += f'\n[optimize.costs.theta{joint}]\nmodel = "reciprocal"\na = 1.0\nb = 0.1\ngrades = [0.05, 0.1, 0.2]\n'
    path = tmp_path / "rhino.toml"
    path.write_text(text, encoding="utf-8")
    code, out, err = _run(capsys, "optimize", str(path), "--format", "json")
    assert code == 0, err
    data = json.loads(out)
    assert data["method"] == "exhaustive" and data["evaluated"] == 3**5
    assert data["feasible"] and data["sn_db"] >= 35.0
    assert data["ranking"]["most_significant_sobol"] == "theta4"
    assert data["ranking"]["most_significant_anova"] == "theta4"
    assert abs(data["sobol"]["total"]["theta5"]) < 1e-12  # theta5 cannot move the tool point
    assert data["ranking"]["anova_rank"]["theta5"] == 5 and data["ranking"]["sobol_rank"]["theta5"] == 5
    assert (
        data["tolerances"]["theta5"] == pytest.approx(0.2)
        and "theta5" in data["no_effect"]
        and "theta5" not in data["widenable"]
    )
    assert data["widening_limits"]["theta5"] == "inf"  # no limit: an infinity, written as results.json writes it


def test_auto_with_bounds_and_no_grades_searches_within_the_bounds(tmp_path, capsys):
    study = _variant(tmp_path, **{'method = "continuous"': 'method = "auto"'})
    code, out, err = _run(capsys, "optimize", str(study), "--format", "json")
    assert code == 0, err
    data = json.loads(out)
    # The continuous optimum of the example (the grade corners cost 22.0).
    assert data["method"] == "continuous"
    assert data["cost"] == pytest.approx(21.58, abs=0.005)


def test_auto_says_when_it_searched_the_grades_only(tmp_path, capsys):
    study = _variant(
        tmp_path,
        **{
            'method = "continuous"': 'method = "auto"',
            "b = 0.6\nbounds = [0.02, 1.0]\n\n[optimize.costs.theta2]": "b = 0.6\ngrades = [0.15, 0.3]\n"
            "bounds = [0.02, 1.0]\n\n[optimize.costs.theta2]",
        },
    )
    text = study.read_text(encoding="utf-8")
    text = text.replace(
        '[optimize.costs.a1]\nmodel = "reciprocal"\na = 2.0\nb = 0.03\nbounds = [0.005, 0.1]',
        '[optimize.costs.a1]\nmodel = "table"\ntolerances = [0.015, 0.03]\ncosts = [4.0, 3.0]',
    )
    study.write_text(text, encoding="utf-8")
    code, out, err = _run(capsys, "optimize", str(study))
    assert code == 0, err
    assert "method: exhaustive over the grades only (" in out


def test_pooled_aggregate_says_pooled_everywhere(capsys, tmp_path):
    study = _variant(tmp_path, **{'aggregate = "worst"': 'aggregate = "pooled"'})
    code, out, err = _run(capsys, "optimize", str(study))
    assert code == 0, err
    assert "(position S/N of the mean square pooled over the poses)" in out
    assert "(share: of the mean square pooled over the poses)" in out
    assert "binding pose" not in out and "largest error at pose" in out
    assert "its S/N pooled over poses" in out and "mean over poses" not in out
    code, out, err = _run(capsys, "optimize", str(study), "--format", "json")
    data = json.loads(out)
    assert data["binding_pose"] is None and data["largest_error_pose"] == "stretched"
    assert data["contribution_of"] == "the mean square pooled over the poses" and data["converged"] is True


def test_worst_aggregate_names_the_binding_pose(example_json):
    assert example_json["binding_pose"] == example_json["largest_error_pose"]
    assert example_json["contribution_of"] == "the binding pose's mean square"
