"""Allocation for a yield target: a closed form on the planar arm, the two readings, the CLI and its errors."""

import json
import math

import numpy as np
import pytest
from scipy import special

from robotol.cli import main
from robotol.design.factors import tolerance_factor
from robotol.evaluate.poses import joint_poses
from robotol.kinematics import load_robot
from robotol.optimize.costs import FactorCost, ReciprocalCost
from robotol.optimize.model import Target
from robotol.optimize.run import OptimizationSettings, optimize_tolerances
from robotol.optimize.yield_target import YieldTarget

SETTINGS = OptimizationSettings(method="continuous", confirmation_samples=40_000, confirmation_seed=5, sobol_samples=0)


def _planar_one_factor(min_yield, limit):
    robot = load_robot("planar2")
    poses = joint_poses(robot, [[0.0, 0.0]])
    factors = [tolerance_factor("a1", [0.01, 0.05])]
    costs = [FactorCost("a1", ReciprocalCost(1.0, 0.1), np.array([0.001, 0.1]), (0.001, 0.1))]
    target = YieldTarget(min_yield=min_yield, limit=limit, spec_poses=np.array([True]))
    unused = Target("max_rms_error", 1.0, "worst")
    return optimize_tolerances(robot, poses, factors, costs, unused, SETTINGS, yield_target=target)


def test_one_length_factor_reaches_the_closed_form_tolerance():
    # error = |delta|, delta ~ N(0, t^2): yield = erf(limit / (t sqrt 2)), so the loosest t meeting y is
    # limit / (sqrt 2 erfinv(y)).
    limit, min_yield = 0.05, 0.99
    result = _planar_one_factor(min_yield, limit)
    expected = limit / (math.sqrt(2.0) * special.erfinv(min_yield))
    assert result.feasible
    assert result.allocation.tolerances[0] == pytest.approx(expected, rel=1e-4)
    assert result.yield_allocation.first_order_yield == pytest.approx(min_yield, abs=1e-5)
    assert result.yield_allocation.first_order_yield >= min_yield
    confirmation = result.yield_confirmation
    assert confirmation.yield_low <= min_yield + 1e-4 and confirmation.yield_high >= min_yield - 1e-4
    assert confirmation.status in ("consistent", "confirmed")


def test_an_unreachable_yield_is_infeasible():
    result = _planar_one_factor(0.999999, 0.001)  # the tightest t = 0.001 cm gives erf(1 / sqrt 2) = 0.68
    assert not result.feasible
    assert result.yield_allocation.best_yield == pytest.approx(math.erf(1 / math.sqrt(2)), abs=1e-6)


def _two_pose_result(reading):
    robot = load_robot("planar2")
    poses = joint_poses(robot, [[0.0, 0.0], [30.0, 60.0]], degrees=True)
    factors = [tolerance_factor(name, [0.01, 0.05]) for name in ("a1", "a2")]
    costs = [FactorCost(name, ReciprocalCost(1.0, 0.1), np.array([0.001, 0.1]), (0.001, 0.1)) for name in ("a1", "a2")]
    target = YieldTarget(min_yield=0.99, limit=0.05, spec_poses=np.array([True, True]), reading=reading)
    unused = Target("max_rms_error", 1.0, "worst")
    return optimize_tolerances(robot, poses, factors, costs, unused, SETTINGS, yield_target=target)


def test_every_pose_at_once_is_stricter_than_the_worst_pose():
    worst = _two_pose_result("worst-pose")
    every = _two_pose_result("every-pose")
    assert worst.feasible and every.feasible
    assert np.min(worst.yield_allocation.pose_yield) == pytest.approx(0.99, abs=1e-4)
    assert 1 - np.sum(1 - every.yield_allocation.pose_yield) == pytest.approx(0.99, abs=1e-4)
    assert every.allocation.cost > worst.allocation.cost
    assert every.yield_confirmation.every_pose_yield >= 0.99 - 0.003


STUDY = """\
schema_version = 1
[study]
name = "yield-target"
[robot]
builtin = "planar2"
[[poses]]
name = "stretched"
joints_deg = [0.0, 0.0]
[[factors]]
parameter = "a1"
tolerances = [0.01, 0.02]
[[factors]]
parameter = "theta1"
tolerances_deg = [0.05, 0.1]
[estimators.montecarlo]
samples = 1000
[optimize]
target = TARGET
[optimize.costs.a1]
model = "table"
tolerances = [0.005, 0.01, 0.02, 0.04]
costs = [8.0, 4.0, 2.0, 1.0]
[optimize.costs.theta1]
model = "table"
tolerances = [0.025, 0.05, 0.1, 0.2]
costs = [8.0, 4.0, 2.0, 1.0]
[optimize.montecarlo]
samples = 20000
[optimize.sobol]
enabled = false
"""


def test_cli_reports_the_yield_and_its_confirmation(tmp_path, capsys):
    path = tmp_path / "study.toml"
    path.write_text(
        STUDY.replace("TARGET", "{ min_yield = 0.95 }") + '[spec]\nposition = { max = 0.5, unit = "mm" }\n',
        encoding="utf-8",
    )
    assert main(["optimize", str(path), "--format", "json"]) == 0
    data = json.loads(capsys.readouterr().out)
    found = data["yield"]
    assert found["min_yield"] == 0.95 and found["at"] == "worst-pose" and found["unit"] == "mm"
    assert found["first_order_yield"] >= 0.95
    montecarlo = found["montecarlo"]
    assert montecarlo["status"] in ("confirmed", "consistent", "missed")
    assert montecarlo["yield_low"] <= montecarlo["yield"] <= montecarlo["yield_high"]
    assert main(["optimize", str(path)]) == 0
    text = capsys.readouterr().out
    assert "target: min_yield = 0.95 (position error within 0.5 mm at the worst spec pose, first order)" in text
    assert "yield (Monte Carlo, 20000 robots, worst spec pose)" in text


@pytest.mark.parametrize(
    ("target", "spec", "message"),
    [
        ("{ min_yield = 0.95 }", "", "a yield target needs a [spec] limit on the position error"),
        ("{ min_yield = 1.5 }", '[spec]\nposition = { max = 0.5, unit = "mm" }\n', "min_yield"),
        ('{ min_yield = 0.9, unit = "cm" }', '[spec]\nposition = { max = 0.5, unit = "mm" }\n', "unit applies"),
        ("{ min_sn_db = 20.0, min_yield = 0.9 }", "", "give exactly one of"),
    ],
)
def test_bad_yield_targets_are_one_line_errors(target, spec, message, tmp_path, capsys):
    path = tmp_path / "study.toml"
    path.write_text(STUDY.replace("TARGET", target) + spec, encoding="utf-8")
    assert main(["optimize", str(path)]) == 2
    error = capsys.readouterr().err.strip()
    assert message in error and "\n" not in error
