"""The paper's explicit outer arrays: the printed planar listing and the Rhino's resolution-V half fraction."""

import numpy as np
import pytest

from robotol.design import noise_plan
from robotol.errors import UnknownNameError
from robotol.paper.noise import paper_noise_plan


def test_paper_planar_plan_is_the_printed_outer_array():
    # Section 3's printed outer array: (theta1, theta2, theta3, theta4) with 1 = nominal - tol, 2 = nominal + tol.
    printed = np.array(
        [[1, 1, 1, 1], [1, 1, 2, 2], [1, 2, 1, 2], [1, 2, 2, 1], [2, 1, 1, 2], [2, 1, 2, 1], [2, 2, 1, 1], [2, 2, 2, 2]]
    )
    plan = paper_noise_plan("planar")
    np.testing.assert_array_equal(plan.multipliers, np.where(printed == 1, -1.0, 1.0))
    assert plan.array.name == "L8(2^7)" and plan.one_based_columns == (1, 2, 4, 7) and plan.runs == 8


def test_paper_rhino_plan_is_a_resolution_five_half_fraction():
    plan = paper_noise_plan("rhino")
    assert plan.one_based_columns == (1, 2, 4, 8, 15) and plan.runs == 16 and plan.factors == 5
    # Defining relation I = ABCDE: the product of the five columns is constant.
    products = np.prod(plan.multipliers, axis=1)
    assert np.all(products == products[0])


def test_the_automatic_columns_on_the_same_arrays_are_the_printed_ones():
    assert noise_plan(4).one_based_columns == paper_noise_plan("planar").one_based_columns
    assert noise_plan(5, array="L16").one_based_columns == paper_noise_plan("rhino").one_based_columns


def test_unknown_plan_lists_the_valid_names():
    with pytest.raises(UnknownNameError, match="planar, rhino"):
        paper_noise_plan("puma")
