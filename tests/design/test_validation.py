"""Every entry point of robotol.design checks level counts and column indices the same way."""

from __future__ import annotations

import numpy as np
import pytest

from robotol.design.arrays import OrthogonalArray
from robotol.design.assignment import choose_array
from robotol.design.catalogue import get_array
from robotol.design.factorial import full_factorial
from robotol.design.noise import noise_plan
from robotol.design.resolution import describe_placement, place_factors
from robotol.design.validation import column_indices, factor_pairs, level_counts
from robotol.errors import DesignError

BAD_LEVELS = [[2, 2.5], [2, "3"], [2, True], [2, float("nan")], [1, 2], [], "22"]


@pytest.mark.parametrize("levels", BAD_LEVELS, ids=repr)
def test_place_factors_refuses_what_choose_array_refuses(levels: list) -> None:
    array = get_array("L9")
    for entry_point in (lambda: choose_array(levels), lambda: place_factors(array, levels)):
        with pytest.raises(DesignError, match="levels must be one or more counts >= 2") as caught:
            entry_point()
        assert "\n" not in str(caught.value)


@pytest.mark.parametrize("levels", BAD_LEVELS, ids=repr)
def test_full_factorial_refuses_the_same_levels(levels: list) -> None:
    with pytest.raises(DesignError, match="full factorial levels must be one or more counts >= 2"):
        full_factorial(levels)


def test_integral_floats_and_numpy_integers_are_accepted_everywhere() -> None:
    array = get_array("L9")
    levels = [3.0, np.int64(3), 3]
    assert place_factors(array, levels).columns == place_factors(array, [3, 3, 3]).columns
    assert choose_array(levels).array.name == choose_array([3, 3, 3]).array.name
    assert full_factorial(levels).runs == 27


@pytest.mark.parametrize("pair", [("0", 1), (0, 1.5), (0,), "01", (0, None)], ids=repr)
def test_place_factors_refuses_interaction_indices_that_are_no_whole_numbers(pair: object) -> None:
    with pytest.raises(DesignError, match="expected a pair of 0-based factor numbers"):
        place_factors(get_array("L8"), [2, 2, 2], [pair])
    with pytest.raises(DesignError, match="expected a pair of 0-based factor numbers"):
        choose_array([2, 2, 2], [pair])


@pytest.mark.parametrize("columns", [[0, "1"], [0, 1.5], [True, 1], "01"], ids=repr)
def test_column_indices_must_be_whole_numbers(columns: object) -> None:
    array: OrthogonalArray = get_array("L8")
    with pytest.raises(DesignError, match="columns must be"):
        describe_placement(array, columns)  # type: ignore[arg-type]
    with pytest.raises(DesignError, match="columns must be"):
        array.select_columns(columns)  # type: ignore[arg-type]
    with pytest.raises(DesignError, match="noise columns must be"):
        noise_plan(2, array="L8", columns=columns)  # type: ignore[arg-type]


def test_the_helpers_return_python_ints() -> None:
    assert level_counts([np.int32(2), 3.0]) == (2, 3)
    assert all(type(count) is int for count in level_counts([np.int32(2), 3.0]))
    assert factor_pairs([(1, 0), (0, 1), (2.0, 1)], 3) == ((0, 1), (1, 2))
    assert column_indices([np.int64(4), 2.0]) == (4, 2)


def test_pose_set_counts_and_array_levels_are_not_truncated() -> None:
    from robotol.design.pose_sets import grid_points, sample_points

    assert grid_points([0.0, 0.0], [1.0, 1.0], (2, 3.0)).shape == (6, 2)
    with pytest.raises(DesignError, match=r"whole number >= 1 of points per axis; got \[2, 2.5\]"):
        grid_points([0.0, 0.0], [1.0, 1.0], (2, 2.5))
    with pytest.raises(DesignError, match="whole number >= 1 of points"):
        sample_points([0.0], [1.0], 2.5, method="sobol", seed=1)  # type: ignore[arg-type]
    with pytest.raises(DesignError, match="level counts must be whole numbers"):
        OrthogonalArray("L4(2^3)", np.array([[0, 0, 0], [0, 1, 1], [1, 0, 1], [1, 1, 0]]), (2, 2, 2.5))  # type: ignore[arg-type]
