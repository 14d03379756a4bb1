"""Sobol indices of the pose error and their agreement with the ANOVA ranking."""

import math

import numpy as np
import pytest

from robotol.analysis import anova
from robotol.analysis.sensitivity import anova_importance, rank_agreement, sobol_indices
from robotol.design import noise_plan
from robotol.design.factors import tolerance_factor
from robotol.design.inner import inner_design
from robotol.errors import RobotolError, UnknownNameError
from robotol.evaluate.poses import joint_poses
from robotol.evaluate.taguchi import taguchi_estimate
from robotol.kinematics import load_robot

RHINO_JOINTS_DEG = [22.881, 70.350, 100.075, -228.676, 126.276]
JOINTS = tuple(f"theta{i}" for i in range(1, 6))


@pytest.fixture(scope="module")
def rhino():
    robot = load_robot("rhino")
    return robot, joint_poses(robot, [RHINO_JOINTS_DEG], degrees=True)


@pytest.fixture(scope="module")
def rhino_sobol(rhino):
    robot, poses = rhino
    return sobol_indices(robot, poses, JOINTS, np.radians([0.1] * 5), samples=2048, seed=3)


def test_theta5_has_no_effect_on_rhino_position(rhino_sobol):
    # The tool point lies on joint 5's axis: theta5 cannot move it, so both indices vanish exactly.
    assert abs(rhino_sobol.total[0, 4]) < 1e-12
    assert abs(rhino_sobol.first_order[0, 4]) < 1e-12
    assert np.all(rhino_sobol.total[0, :4] > 0.01)
    assert rhino_sobol.evaluations == 2048 * 7
    assert rhino_sobol.unit == "in"


def test_anova_and_sobol_agree_on_theta4_for_the_rhino_position_study(rhino, rhino_sobol):
    robot, poses = rhino
    inner = inner_design([tolerance_factor(name, [0.05, 0.10], degrees=True) for name in JOINTS])
    estimate = taguchi_estimate(robot, inner, poses, noise=noise_plan(5, array="L16", columns=[0, 1, 3, 7, 14]))
    table = anova(inner.levels, estimate.sn[:, 0], JOINTS, [("theta2", "theta4")])
    agreement = rank_agreement(JOINTS, rhino_sobol.total_mean, anova_importance(table, JOINTS))
    assert agreement.most_significant_sobol == "theta4"
    assert agreement.most_significant_anova == "theta4"
    assert agreement.agree_on_most_significant
    assert agreement.sobol_rank[4] == 5 and agreement.anova_rank[4] == 5  # theta5 last in both
    assert agreement.anova[4] < 1e-12 * agreement.anova[3]
    assert agreement.tau > 0.5


def test_the_only_effective_factor_explains_everything(rhino):
    robot, poses = rhino
    result = sobol_indices(robot, poses, ("theta4", "theta5"), np.radians([0.1, 0.1]), samples=4096, seed=1)
    assert result.first_order[0, 0] == pytest.approx(1.0, abs=0.05)
    assert result.total[0, 0] == pytest.approx(1.0, abs=0.05)
    single = sobol_indices(robot, poses, ("theta4",), np.radians([0.1]), samples=64)
    np.testing.assert_array_equal(single.total, [[1.0]])


def test_several_poses_and_distributions(rhino):
    robot = load_robot("planar2")
    poses = joint_poses(robot, [[0.0, 0.0], [10.0, 170.0]], degrees=True)
    parameters = ("a1", "theta1")
    tolerances = np.array([0.03, math.radians(0.3)])
    normal = sobol_indices(robot, poses, parameters, tolerances, samples=1024, seed=5)
    assert normal.first_order.shape == (2, 2) and normal.total_mean.shape == (2,)
    again = sobol_indices(robot, poses, parameters, tolerances, samples=1024, seed=5)
    np.testing.assert_array_equal(normal.total, again.total)
    uniform = sobol_indices(robot, poses, parameters, tolerances, distribution="uniform", samples=1024, seed=5)
    assert not np.allclose(uniform.total, normal.total)
    # At the folded pose theta1 moves the tip little (the arm reaches back): the link length dominates there.
    assert normal.total[1, 0] > normal.total[0, 0]


def test_bad_inputs_are_refused(rhino):
    robot, poses = rhino
    with pytest.raises(UnknownNameError, match="normal, uniform, truncated-normal"):
        sobol_indices(robot, poses, JOINTS, np.radians([0.1] * 5), distribution="cauchy", samples=64)
    with pytest.raises(RobotolError, match="power of two"):
        sobol_indices(robot, poses, JOINTS, np.radians([0.1] * 5), samples=1000)
    with pytest.raises(RobotolError, match="finite values > 0"):
        sobol_indices(robot, poses, JOINTS, np.radians([0.1, 0.1, 0.0, 0.1, 0.1]), samples=64)


def test_rank_agreement_extremes():
    names = ("A", "B", "C", "D")
    same = rank_agreement(names, [0.4, 0.3, 0.2, 0.1], [40.0, 30.0, 20.0, 10.0])
    assert same.tau == pytest.approx(1.0) and same.agree_on_most_significant
    reverse = rank_agreement(names, [0.4, 0.3, 0.2, 0.1], [1.0, 2.0, 3.0, 4.0])
    assert reverse.tau == pytest.approx(-1.0) and not reverse.agree_on_most_significant
    np.testing.assert_array_equal(reverse.anova_rank, [4, 3, 2, 1])
    tied = rank_agreement(names, [0.4, 0.0, 0.0, 0.1], [4.0, 0.0, 0.0, 1.0])
    np.testing.assert_array_equal(tied.sobol_rank, [1, 3, 3, 2])
    assert tied.tau == pytest.approx(1.0)
    assert math.isnan(rank_agreement(names, [1.0] * 4, [1.0, 2.0, 3.0, 4.0]).tau)
    round_off = rank_agreement(names, [0.3, 0.3, 0.2, 0.1], [5.0, 5.0 + 1e-14, 1.0, 0.5])
    np.testing.assert_array_equal(round_off.anova_rank, [1, 1, 3, 4])
    assert round_off.tau == pytest.approx(1.0)
    with pytest.raises(RobotolError, match="one value per factor"):
        rank_agreement(names, [1.0, 2.0], [1.0, 2.0, 3.0, 4.0])
