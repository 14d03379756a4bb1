"""Allocation on synthetic quadratic models: exhaustive = brute force, continuous = best of a fine grid."""

import itertools
import math

import numpy as np
import pytest

from robotol.errors import DesignError, UnknownNameError
from robotol.optimize.allocation import allocate
from robotol.optimize.costs import ExponentialCost, FactorCost, GradeTable, ReciprocalCost
from robotol.optimize.model import MeanSquareModel, Target

NAMES = ("a1", "a2", "theta1", "theta2")
DEG = math.pi / 180.0
# The planar arm at theta = 0 (L1 = 10, L2 = 8): E[y^2] = s_L1^2 + s_L2^2 + 18^2 s_t1^2 + 8^2 s_t2^2 (sigma = t).
PLANAR = MeanSquareModel(NAMES, np.array([[1.0, 1.0, 18.0**2, 8.0**2]]), "position", "cm")
GRADES = {"a1": [0.01, 0.02, 0.03], "a2": [0.01, 0.02, 0.03], "theta1": [0.1 * DEG, 0.2 * DEG, 0.3 * DEG]}
GRADES["theta2"] = GRADES["theta1"]
SCALE = {"a1": 0.05, "a2": 0.04, "theta1": 0.002, "theta2": 0.0015}


def _costs(names=NAMES, grades=GRADES, scale=SCALE):
    return [
        FactorCost(name, ReciprocalCost(1.0, scale[name]), grades[name], (grades[name][0], grades[name][-1]))
        for name in names
    ]


def _brute_force(model, costs, target):
    best = None
    for combination in itertools.product(*(cost.grades for cost in costs)):
        t = np.array(combination)
        per_pose = [sum(c * x * x for c, x in zip(row, t, strict=True)) for row in model.coefficients]
        aggregate = max(per_pose) if target.aggregate == "worst" else sum(per_pose) / len(per_pose)
        if aggregate <= target.max_mean_square:
            value = sum(float(cost.model.cost(x)) for cost, x in zip(costs, t, strict=True))
            if best is None or value < best[0] - 1e-12:
                best = (value, t)
    return best


@pytest.mark.parametrize("target_db", [19.5, 21.0, 23.0, 25.0])
def test_exhaustive_equals_brute_force(target_db):
    costs = _costs()
    target = Target("min_sn_db", target_db)
    result = allocate(PLANAR, costs, target, method="exhaustive")
    expected = _brute_force(PLANAR, costs, target)
    assert result.feasible and result.method == "exhaustive"
    assert result.cost == pytest.approx(expected[0], rel=1e-12)
    np.testing.assert_allclose(result.tolerances, expected[1])
    assert result.sn_db >= target_db
    assert result.evaluated == 81


def test_auto_picks_exhaustive_for_a_small_grid_and_continuous_for_a_large_one():
    assert allocate(PLANAR, _costs(), Target("min_sn_db", 21.0)).method == "exhaustive"
    assert allocate(PLANAR, _costs(), Target("min_sn_db", 21.0), max_combinations=80).method == "continuous"


def test_continuous_meets_the_target_and_beats_a_fine_grid():
    fine = {name: np.linspace(GRADES[name][0], GRADES[name][-1], 15) for name in NAMES}
    target = Target("min_sn_db", 21.5)
    continuous = allocate(PLANAR, _costs(grades=fine), target, method="continuous")
    grid = allocate(PLANAR, _costs(grades=fine), target, method="exhaustive")
    assert continuous.feasible and grid.feasible
    assert continuous.mean_square <= target.max_mean_square
    assert continuous.cost <= grid.cost + 1e-9
    assert continuous.constraint_active


def test_rms_target_and_worst_versus_mean_over_poses():
    two_poses = MeanSquareModel(NAMES, np.array([[1.0, 1.0, 324.0, 64.0], [1.0, 1.0, 64.0, 64.0]]), "position", "cm")
    worst = allocate(two_poses, _costs(), Target("max_rms_error", 0.08, "worst"), method="continuous")
    mean = allocate(two_poses, _costs(), Target("max_rms_error", 0.08, "pooled"), method="continuous")
    assert worst.feasible and mean.feasible
    assert np.max(two_poses.mean_square(worst.tolerances)) <= 0.08**2
    assert np.mean(two_poses.mean_square(mean.tolerances)) <= 0.08**2
    assert mean.cost < worst.cost  # the average is the easier requirement
    assert worst.limiting_pose == 0
    assert worst.rms_error == pytest.approx(0.08, rel=1e-6)
    for result in (worst, mean):
        assert _brute_force(two_poses, _costs(), result.target)[0] >= result.cost - 1e-9


def test_infeasible_target_reports_the_best_achievable():
    result = allocate(PLANAR, _costs(), Target("min_sn_db", 40.0))
    assert not result.feasible
    np.testing.assert_allclose(result.tolerances, [GRADES[name][0] for name in NAMES])
    tightest = PLANAR.mean_square(np.array([GRADES[name][0] for name in NAMES]))[0]
    assert result.best_sn_db == pytest.approx(-10 * math.log10(tightest))
    assert result.sn_db == pytest.approx(result.best_sn_db)
    continuous = allocate(PLANAR, _costs(), Target("min_sn_db", 40.0), method="continuous")
    assert not continuous.feasible and continuous.best_sn_db == pytest.approx(result.best_sn_db)


def test_factor_without_effect_is_no_effect_not_widenable():
    model = MeanSquareModel(("theta4", "theta5"), np.array([[9.0, 0.0]]), "position", "in")
    grades = [0.05 * DEG, 0.1 * DEG]
    costs = [FactorCost(name, ReciprocalCost(0.0, 1.0), grades, (grades[0], grades[1])) for name in model.parameters]
    result = allocate(model, costs, Target("max_rms_error", 3 * 0.07 * DEG))
    assert result.tolerances[1] == grades[1]
    assert math.isinf(result.widening_limits[1])
    # Its tolerance does not matter: "no effect", not advice to widen it.
    assert result.no_effect == ("theta5",)
    assert "theta5" not in result.widenable and "theta4" not in result.widenable
    assert result.widening_limits[0] == pytest.approx(0.07 * DEG)
    np.testing.assert_allclose(result.contribution, [1.0, 0.0])


def test_pareto_front_is_non_dominated_and_covers_the_grid():
    costs = _costs()
    result = allocate(PLANAR, costs, Target("min_sn_db", 21.0))
    front = result.pareto
    assert np.all(np.diff(front.cost) > 0) and np.all(np.diff(front.sn_db) > 0)
    for combination in itertools.product(*(cost.grades for cost in costs)):
        t = np.array(combination)
        value = sum(float(cost.model.cost(x)) for cost, x in zip(costs, t, strict=True))
        sn = -10 * math.log10(PLANAR.mean_square(t)[0])
        dominating = (front.cost <= value + 1e-12) & (front.sn_db >= sn - 1e-9)
        assert np.any(dominating)
    assert result.cost in front.cost  # the optimum is on the front


def test_continuous_pareto_sweep_is_monotone():
    result = allocate(PLANAR, _costs(), Target("min_sn_db", 21.0), method="continuous", pareto_points=10)
    front = result.pareto
    assert front.points >= 8
    assert np.all(np.diff(front.cost) > 0) and np.all(np.diff(front.sn_db) > 0)
    loosest = np.array([0.03, 0.03, 0.3 * DEG, 0.3 * DEG])
    assert front.sn_db[0] == pytest.approx(-10 * math.log10(PLANAR.mean_square(loosest)[0]))


def test_exponential_and_table_models_mix_in_exhaustive_search():
    costs = [
        FactorCost("a1", GradeTable([0.01, 0.03], [5.0, 1.0])),
        FactorCost("a2", ExponentialCost(1.0, 5.0, 50.0), [0.01, 0.02, 0.03]),
        *_costs(names=("theta1", "theta2")),
    ]
    target = Target("min_sn_db", 22.0)
    result = allocate(PLANAR, costs, target)
    assert result.cost == pytest.approx(_brute_force(PLANAR, costs, target)[0])


def test_bad_methods_are_refused():
    with pytest.raises(UnknownNameError, match="auto, exhaustive, continuous"):
        allocate(PLANAR, _costs(), Target("min_sn_db", 21.0), method="genetic")
    costs = [FactorCost("a1", GradeTable([0.01, 0.03], [5.0, 1.0])), *_costs(names=NAMES[1:])]
    with pytest.raises(DesignError, match="a1 has a grade table"):
        allocate(PLANAR, costs, Target("min_sn_db", 21.0), method="continuous")


def test_costs_must_follow_the_model_factors():
    with pytest.raises(ValueError, match="factors"):
        allocate(PLANAR, _costs()[::-1], Target("min_sn_db", 21.0))


def test_a_continuous_optimum_on_the_constraint_with_a_factor_at_its_bound_is_kept():
    # SLSQP ends on the constraint with theta2 at its lower bound; shrinking theta1 exactly to the goal used to
    # round to a factor of 1, the repair gave up, and the search fell back to the tightest design (cost 16.2
    # against 10.9 for a feasible grid point).
    model = MeanSquareModel(
        ("theta1", "theta2"), np.array([[4.989916775272036, 9.072350737829863], [0.1, 0.0]]), "position", "m"
    )
    costs = [
        FactorCost(
            "theta1",
            ReciprocalCost(a=1.9321070901410147, b=1.6266625694194503),
            np.array([0.142782, 0.266495, 0.723625]),
            (0.142782, 0.723625),
        ),
        FactorCost(
            "theta2",
            ExponentialCost(a=1.615579129330818, b=2.6121106063595265, c=3.6603030355918738),
            np.array([0.199026, 0.911598]),
            (0.199026, 0.911598),
        ),
    ]
    target = Target("max_rms_error", 0.7056429747457309, "pooled")
    result = allocate(model, costs, target, method="continuous", pareto_points=3, starts=4)
    grid = allocate(model, costs, target, method="exhaustive")
    assert result.feasible and result.converged
    assert float(model.aggregate_mean_square(result.tolerances, "pooled")) <= target.max_mean_square
    assert result.cost <= grid.cost and result.cost == pytest.approx(9.40835, rel=1e-5)
    assert result.tolerances[1] == 0.199026


def test_a_search_whose_every_start_fails_is_not_reported_as_converged(monkeypatch):
    from robotol.optimize import allocation as allocation_module

    model = MeanSquareModel(("theta1", "theta2"), np.array([[1.0, 2.0]]), "position", "m")
    costs = [
        FactorCost(name, ReciprocalCost(a=0.0, b=1.0), np.array([0.01, 0.1]), (0.01, 0.1))
        for name in ("theta1", "theta2")
    ]
    target = Target("max_rms_error", 0.1, "worst")  # far looser than the tightest design
    monkeypatch.setattr(allocation_module._Continuous, "_repair", lambda self, t, ceiling: None)
    result = allocate(model, costs, target, method="continuous", pareto_points=3, starts=2)
    assert result.feasible and not result.converged
    assert np.array_equal(result.tolerances, [0.01, 0.01])
