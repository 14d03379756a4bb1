"""Properties of allocation on random quadratic models: exhaustive = brute force, continuous <= any grid point."""

import itertools

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from robotol.optimize.allocation import allocate
from robotol.optimize.costs import ExponentialCost, FactorCost, ReciprocalCost
from robotol.optimize.model import MeanSquareModel, Target


@st.composite
def problems(draw):
    factors = draw(st.integers(2, 4))
    poses = draw(st.integers(1, 3))
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    coefficients = rng.uniform(0.0, 10.0, size=(poses, factors)) * (rng.random((poses, factors)) > 0.2)
    coefficients[:, 0] += 0.1  # at least one effective factor everywhere
    names = tuple(f"theta{i + 1}" for i in range(factors))
    costs = []
    for index, name in enumerate(names):
        grades = np.sort(rng.uniform(0.01, 1.0, size=draw(st.integers(2, 4))))
        grades = np.unique(np.round(grades, 6))
        if len(grades) < 2:
            grades = np.array([0.01, 1.0])
        if index % 2:
            model = ExponentialCost(a=rng.uniform(0, 2), b=rng.uniform(0.5, 5), c=rng.uniform(0.5, 5))
        else:
            model = ReciprocalCost(a=rng.uniform(0, 2), b=rng.uniform(0.05, 2))
        costs.append(FactorCost(name, model, grades, (grades[0], grades[-1])))
    aggregate = draw(st.sampled_from(["worst", "pooled"]))
    model = MeanSquareModel(names, coefficients, "position", "m")
    # A target between the tightest and the loosest design, so that the search has something to do.
    tight = model.aggregate_mean_square(np.array([cost.grades[0] for cost in costs]), aggregate)
    loose = model.aggregate_mean_square(np.array([cost.grades[-1] for cost in costs]), aggregate)
    fraction = draw(st.floats(0.05, 0.95))
    ceiling = float(tight + fraction * (loose - tight))
    return model, costs, Target("max_rms_error", ceiling**0.5, aggregate)


def _grid(model, costs, target):
    points = []
    for combination in itertools.product(*(cost.grades for cost in costs)):
        t = np.array(combination)
        value = sum(float(cost.model.cost(x)) for cost, x in zip(costs, t, strict=True))
        feasible = float(model.aggregate_mean_square(t, target.aggregate)) <= target.max_mean_square
        points.append((value, feasible))
    return points


@settings(max_examples=40, deadline=None)
@given(problems())
def test_exhaustive_is_the_brute_force_optimum(problem):
    model, costs, target = problem
    result = allocate(model, costs, target, method="exhaustive")
    feasible_costs = [value for value, feasible in _grid(model, costs, target) if feasible]
    assert result.feasible == bool(feasible_costs)
    if feasible_costs:
        assert abs(result.cost - min(feasible_costs)) <= 1e-9 * max(1.0, abs(result.cost))
        assert float(model.aggregate_mean_square(result.tolerances, target.aggregate)) <= target.max_mean_square


@settings(max_examples=25, deadline=None)
@given(problems())
def test_continuous_is_feasible_and_no_worse_than_any_feasible_grid_point(problem):
    model, costs, target = problem
    result = allocate(model, costs, target, method="continuous", pareto_points=3, starts=4)
    assert result.feasible  # the tightest design meets the target by construction
    assert float(model.aggregate_mean_square(result.tolerances, target.aggregate)) <= target.max_mean_square
    lower = np.array([cost.bounds[0] for cost in costs])
    upper = np.array([cost.bounds[1] for cost in costs])
    assert np.all(result.tolerances >= lower) and np.all(result.tolerances <= upper)
    best_grid = min(value for value, feasible in _grid(model, costs, target) if feasible)
    assert result.cost <= best_grid + 1e-7 * max(1.0, best_grid)
