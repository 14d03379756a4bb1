"""The whole optimisation on the paper's Rhino position study: allocation, confirmation, Sobol and ANOVA."""

import math

import numpy as np
import pytest

from robotol.design import noise_plan
from robotol.design.factors import tolerance_factor
from robotol.design.inner import inner_design
from robotol.evaluate.poses import joint_poses
from robotol.kinematics import load_robot
from robotol.optimize.costs import FactorCost, ReciprocalCost
from robotol.optimize.model import Target
from robotol.optimize.run import OptimizationSettings, optimize_tolerances

JOINTS = tuple(f"theta{i}" for i in range(1, 6))
DEG = math.pi / 180.0


@pytest.fixture(scope="module")
def rhino_result():
    robot = load_robot("rhino")
    poses = joint_poses(robot, [[22.881, 70.350, 100.075, -228.676, 126.276]], degrees=True)
    factors = [tolerance_factor(name, [0.05, 0.10], degrees=True) for name in JOINTS]
    grades = np.array([0.025, 0.05, 0.1, 0.2]) * DEG
    costs = [FactorCost(name, ReciprocalCost(1.0, 0.1 * DEG), grades, (grades[0], grades[-1])) for name in JOINTS]
    settings = OptimizationSettings(confirmation_samples=20_000, confirmation_seed=3, sobol_samples=1024)
    target = Target("min_sn_db", 35.0, "worst")
    result = optimize_tolerances(
        robot,
        poses,
        factors,
        costs,
        target,
        settings,
        inner=inner_design(factors),
        noise=noise_plan(5, array="L16", columns=[0, 1, 3, 7, 14]),
    )
    return result


def test_rhino_allocation_is_exhaustive_feasible_and_confirmed(rhino_result):
    allocation = rhino_result.allocation
    assert allocation.method == "exhaustive" and allocation.evaluated == 4**5
    assert allocation.feasible and allocation.sn_db >= 35.0
    confirmation = rhino_result.confirmation
    assert confirmation.samples == 20_000 and confirmation.evaluations == 20_000
    # First order against 20,000 samples at 0.1 deg: agreement to a few hundredths of a dB.
    assert confirmation.sn_db == pytest.approx(allocation.sn_db, abs=0.1)
    assert rhino_result.pose_names == ("pose1",)


def test_theta5_is_left_at_its_loosest_grade(rhino_result):
    allocation = rhino_result.allocation
    user = rhino_result.user_tolerances
    assert user["theta5"] == pytest.approx(0.2)
    assert "theta5" in allocation.no_effect and "theta5" not in allocation.widenable
    assert math.isinf(allocation.widening_limits[4])
    assert allocation.contribution[4] == 0.0
    # theta4 has the longest lever arm at this pose: it gets the tightest tolerance.
    assert user["theta4"] == min(user.values())


def test_rhino_rankings_agree_on_theta4_and_theta5(rhino_result):
    ranking = rhino_result.ranking
    assert ranking.most_significant_sobol == "theta4" == ranking.most_significant_anova
    assert ranking.sobol_rank[4] == 5 and ranking.anova_rank[4] == 5
    assert abs(rhino_result.sobol.total_mean[4]) < 1e-12
    assert rhino_result.tolerance_units == dict.fromkeys(JOINTS, "deg")
