"""Noise plans: the automatic outer array, explicit arrays and columns, validation."""

import numpy as np
import pytest

from robotol.design import NoisePlan, get_array, noise_plan
from robotol.errors import DesignError, UnknownNameError


def test_automatic_plan_is_the_smallest_two_level_array_with_the_best_columns():
    assert noise_plan(3).array.name == "L4(2^3)"
    four = noise_plan(4)
    assert four.array.name == "L8(2^7)" and four.one_based_columns == (1, 2, 4, 7)  # the paper's choice
    assert noise_plan(7).array.name == "L8(2^7)"
    assert noise_plan(8).runs > 8
    assert noise_plan(5, array="L16").one_based_columns == (1, 2, 4, 8, 15)  # the paper's Rhino choice


def test_automatic_three_level_plan():
    plan = noise_plan(4, levels=3)
    assert plan.array.name == "L9(3^4)" and set(np.unique(plan.multipliers)) == {-1.0, 0.0, 1.0}
    assert noise_plan(5, levels=3).array.name == "L27(3^13)"


@pytest.mark.parametrize("factors", [1, 2, 3, 4, 5, 6, 7, 10, 15])
def test_every_automatic_plan_has_strength_two_and_balanced_columns(factors):
    plan = noise_plan(factors)
    assert isinstance(plan, NoisePlan) and plan.factors == factors
    x = plan.multipliers
    np.testing.assert_array_equal(x.sum(axis=0), 0.0)
    np.testing.assert_array_equal(x.T @ x, plan.runs * np.eye(factors))


def test_explicit_columns_are_validated():
    with pytest.raises(DesignError, match="distinct"):
        noise_plan(2, array="L4", columns=[0, 0])
    with pytest.raises(DesignError, match="2 noise factors"):
        noise_plan(2, array="L4", columns=[0])
    with pytest.raises(DesignError, match="not a 2-level column"):
        noise_plan(2, array="L4", columns=[0, 5])
    with pytest.raises(DesignError, match="without an outer array"):
        noise_plan(2, columns=[0, 1])
    with pytest.raises(DesignError, match="need more"):
        noise_plan(4, array="L4")
    with pytest.raises(UnknownNameError, match="valid: 2, 3"):
        noise_plan(2, levels=4)
    with pytest.raises(DesignError, match="positive"):
        noise_plan(0)


def test_array_object_is_accepted():
    plan = noise_plan(2, array=get_array("L8"), columns=[0, 6])
    assert plan.columns == (0, 6) and not plan.multipliers.flags.writeable
