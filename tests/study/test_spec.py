"""The study's [spec]: limits converted to the robot's unit, the results.json contract, closed-form yields, errors."""

import json
import math

import pytest

from robotol.cli import main
from robotol.errors import StudyFileError
from robotol.study import load_study, result_from_json_data, result_to_json_data, run_study, study_from_text

PLANAR = """\
schema_version = 1
[study]
name = "spec"
[robot]
builtin = "planar2"
[[poses]]
name = "home"
joints_deg = [0.0, 0.0]
[[poses]]
name = "bent"
joints_deg = [30.0, 60.0]
[[factors]]
parameter = "a1"
tolerances = [0.01, 0.02]
[[factors]]
parameter = "d1"
tolerances = [0.01, 0.02]
[estimators.montecarlo]
samples = 20000
seed = 4
confidence = 0.999
[estimators.analytic]
"""


def _study(spec: str, text: str = PLANAR):
    return study_from_text(text + "[spec]\n" + spec, origin="spec.toml", base_directory=".")


def test_limits_convert_from_the_spec_unit():
    resolved = load_study(_study('position = { max = 0.2, unit = "mm" }'))  # planar2 is in cm
    (limit,) = resolved.spec_limits
    assert limit.limit == pytest.approx(0.02) and limit.unit == "mm" and limit.maximum == 0.2
    assert limit.spec_poses.tolist() == [True, True]
    named = load_study(_study('position = { max = 0.02, poses = ["bent"] }')).spec_limits[0]
    assert named.unit == "cm" and named.spec_poses.tolist() == [False, True] and named.pose_names == ("bent",)


def test_the_results_json_contract_and_closed_form_rayleigh_yield():
    # At "home" the a1 and d1 deviations move the tool along x and z: a Rayleigh error, yield 1 - exp(-r^2 / 2).
    sigma_mm = 0.1  # case 1: both tolerances 0.01 cm, sigma = tolerance (k = 1)
    limit_mm = 0.2
    result = run_study(_study(f'position = {{ max = {limit_mm}, unit = "mm", poses = ["home"] }}'))
    data = json.loads(json.dumps(result_to_json_data(result), allow_nan=False))
    spec = data["spec"]["position"]
    assert spec["limit"] == limit_mm and spec["unit"] == "mm" and "orientation" not in data["spec"]
    case = spec["cases"][0]
    assert set(case) >= {
        "case",
        "yield",
        "yield_low",
        "yield_high",
        "samples",
        "ppm_out",
        "per_pose",
        "quantiles",
        "worst_pose_quantiles",
        "capability",
    }
    assert case["case"] == 1 and case["samples"] == 20000 and list(case["per_pose"]) == ["home"]
    assert set(case["per_pose"]["home"]) >= {"yield", "yield_low", "yield_high", "analytic_yield"}
    assert list(case["quantiles"]) == ["0.5", "0.9", "0.95", "0.99", "0.9973", "max"]
    assert list(case["worst_pose_quantiles"]) == ["0.5", "0.9", "0.95", "0.99", "0.9973", "max"]
    exact = 1.0 - math.exp(-0.5 * (limit_mm / sigma_mm) ** 2)
    assert case["yield_low"] <= exact <= case["yield_high"]
    assert abs(case["per_pose"]["home"]["analytic_yield"] - exact) < 1e-6
    assert case["ppm_out"] == pytest.approx(1e6 * (1 - case["yield"]))
    # Rayleigh median sigma sqrt(2 ln 2), in mm; the sampled one is within 3 %.
    assert case["quantiles"]["0.5"] == pytest.approx(sigma_mm * math.sqrt(2 * math.log(2)), rel=0.03)
    assert result_from_json_data(data).spec == result.spec


@pytest.mark.parametrize(
    ("spec", "message"),
    [
        ("position = { max = -0.1 }", "spec.position.max"),
        ("position = { max = nan }", "spec.position.max"),
        ('position = { max = 0.1, unit = "deg" }', "a position limit takes a length unit"),
        ('position = { max = 0.1, unit = "furlong" }', "a position limit takes a length unit"),
        ('orientation = { max = 0.1, unit = "mm" }', "does not measure orientation"),
        ('position = { max = 0.1, poses = ["nowhere"] }', 'no pose named "nowhere"'),
        ("", "give a position and/or an orientation limit"),
    ],
)
def test_bad_specs_are_one_line_errors(spec, message, tmp_path, capsys):
    path = tmp_path / "bad.toml"
    path.write_text(PLANAR + "[spec]\n" + spec + "\n", encoding="utf-8")
    out = tmp_path / "out"
    assert main(["run", str(path), "--out", str(out)]) == 2
    error = capsys.readouterr().err.strip()
    assert message in error and "\n" not in error and "Traceback" not in error
    assert not out.exists()


def test_orientation_unit_must_be_degrees():
    text = PLANAR.replace("[estimators.montecarlo]", '[responses]\nmeasure = "both"\n[estimators.montecarlo]')
    with pytest.raises(StudyFileError, match='an orientation limit is in "deg"'):
        load_study(_study('orientation = { max = 0.1, unit = "rad" }', text))


def test_a_spec_needs_monte_carlo():
    text = PLANAR.replace("[estimators.montecarlo]\nsamples = 20000\nseed = 4\nconfidence = 0.999\n", "")
    with pytest.raises(StudyFileError, match=r"needs the Monte Carlo estimator"):
        load_study(_study("position = { max = 0.1 }", text))


def test_orientation_limit_in_degrees_reproduces_the_closed_form():
    # theta1 alone turns the planar hand about z: the orientation error is |d theta1| in degrees, sigma = 0.02 deg.
    text = PLANAR.replace(
        '[[factors]]\nparameter = "a1"\ntolerances = [0.01, 0.02]\n'
        '[[factors]]\nparameter = "d1"\ntolerances = [0.01, 0.02]\n',
        '[[factors]]\nparameter = "theta1"\ntolerances_deg = [0.02, 0.04]\n',
    ).replace("[estimators.montecarlo]", '[responses]\nmeasure = "orientation"\n[estimators.montecarlo]')
    result = run_study(_study("orientation = { max = 0.03 }", text))
    spec = result.spec.response("orientation")
    assert spec.unit == "deg" and spec.limit == 0.03
    case = spec.cases[0]
    exact = math.erf(1.5 / math.sqrt(2.0))
    assert case.yield_low <= exact <= case.yield_high
    assert abs(case.per_pose[0].analytic_yield - exact) < 1e-6
