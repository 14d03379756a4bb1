"""The continuous solver on costs whose coefficients overflow in products, and a solver that does not converge:
the result is the optimum, or it is never reported as one."""

import math
import warnings

import numpy as np
import pytest

from robotol.optimize.allocation import allocate
from robotol.optimize.costs import ExponentialCost, FactorCost, ReciprocalCost
from robotol.optimize.model import MeanSquareModel, Target

# Two factors, one pose: E[y^2] = t1^2 + 4 t2^2.
MODEL = MeanSquareModel(("a1", "a2"), np.array([[1.0, 4.0]]), "position", "cm")
TARGET = Target("max_rms_error", 0.1, "worst")


def _costs(first):
    return [
        FactorCost("a1", first, (), (0.005, 0.1)),
        FactorCost("a2", ReciprocalCost(5.0, 0.6), (), (0.002, 1.0)),
    ]


def test_exponential_derivative_does_not_overflow():
    model = ExponentialCost(a=2.0, b=1e200, c=1e200)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert model.log_derivative(np.array([0.005, 0.1])).tolist() == [-0.0, -0.0]
        assert model.cost(np.array([0.005])).tolist() == [2.0]
    ordinary = ExponentialCost(a=1.0, b=3.0, c=20.0)
    t = np.array([0.01, 0.05, 0.2])
    assert np.allclose(ordinary.log_derivative(t), -3.0 * 20.0 * t * np.exp(-20.0 * t), rtol=1e-14)


def test_overflowing_exponential_cost_gives_the_optimum_without_warnings():
    # b exp(-c t) is zero over the whole range: a1's cost is the constant 2, so the optimum holds a1 at its lower
    # bound and gives the rest of the error budget to a2 (closed form below). NaN gradients missed it.
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        result = allocate(MODEL, _costs(ExponentialCost(a=2.0, b=1e200, c=1e200)), TARGET, method="continuous")
    t2 = math.sqrt((0.1**2 - 0.005**2) / 4.0)
    assert result.converged and result.solver_message == ""
    assert result.tolerances[0] == pytest.approx(0.005, rel=1e-9)
    assert result.cost == pytest.approx(2.0 + 5.0 + 0.6 / t2, rel=1e-7)


def test_a_solver_that_never_converges_is_flagged(monkeypatch):
    import scipy.optimize

    real = scipy.optimize.minimize

    def stalled(*arguments, **keywords):
        outcome = real(*arguments, **{**keywords, "options": {"maxiter": 1}})
        outcome.success, outcome.message = False, "Iteration limit reached"
        return outcome

    monkeypatch.setattr(scipy.optimize, "minimize", stalled)
    result = allocate(MODEL, _costs(ReciprocalCost(1.0, 0.05)), TARGET, method="continuous")
    assert result.feasible and not result.converged
    assert result.solver_message == "Iteration limit reached"


def test_converged_search_is_marked_converged():
    result = allocate(MODEL, _costs(ReciprocalCost(1.0, 0.05)), TARGET, method="continuous")
    assert result.converged
    grid = allocate(
        MODEL,
        [
            FactorCost("a1", ReciprocalCost(1.0, 0.05), (0.01, 0.05)),
            FactorCost("a2", ReciprocalCost(5.0, 0.6), (0.01, 0.02)),
        ],
        TARGET,
        method="exhaustive",
    )
    assert grid.converged
