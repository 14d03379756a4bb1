"""Array choice and column assignment: smallest fitting array, dummy levels, merged columns, errors."""

import numpy as np
import pytest

from robotol.design.assignment import SearchLimitError, choose_array
from robotol.errors import DesignError


def test_three_two_level_factors_with_all_interactions_fill_l8():
    assignment = choose_array([2, 2, 2], [(0, 1), (0, 2), (1, 2)])
    assert assignment.array.name == "L8(2^7)"
    assert [p.columns for p in assignment.factors] == [(0,), (1,), (3,)]
    assert [i.columns for i in assignment.interactions] == [(2,), (4,), (5,)]
    assert assignment.free_columns == (6,)
    assert assignment.aliases == ()


def test_issue_example_uses_a_merged_column_for_the_three_level_factor():
    assignment = choose_array([2, 2, 2, 3], [(0, 1), (0, 2)])
    assert assignment.array.name == "L16(2^15)"
    merged = assignment.factors[3]
    assert merged.kind == "merged" and len(merged.columns) == 3
    first, second, third = merged.columns
    assert (first + 1) ^ (second + 1) == third + 1
    design = assignment.design()
    assert design.shape == (16, 4)
    assert np.bincount(design[:, 3]).tolist() == [8, 4, 4]  # level 1 doubles as the dummy level


def test_four_level_factor_merges_columns_in_l8():
    assignment = choose_array([4, 2, 2])
    assert assignment.array.name == "L8(2^7)"
    assert assignment.factors[0].kind == "merged"
    assert sorted(np.bincount(assignment.design()[:, 0]).tolist()) == [2, 2, 2, 2]


def test_dummy_level_for_a_two_level_factor_in_a_three_level_array():
    assignment = choose_array([2, 3, 3, 3])
    assert assignment.array.name == "L9(3^4)"
    placement = assignment.factors[0]
    assert placement.kind == "dummy" and placement.level_map == (0, 1, 0)
    assert np.bincount(assignment.design()[:, 0]).tolist() == [6, 3]


def test_pure_three_level_with_interaction_needs_l27():
    assignment = choose_array([3, 3, 3], [(0, 1)])
    assert assignment.array.name == "L27(3^13)"
    assert assignment.interactions[0].columns == (2, 3)


def test_mixed_levels_pick_l18():
    assert choose_array([2, 3, 3, 3, 3, 3]).array.name == "L18(2^1 3^7)"


def test_aliases_name_unrequested_interactions():
    assignment = choose_array([2, 2, 2, 2])
    aliases = {alias.effect: alias.aliased_with for alias in assignment.aliases}
    assert aliases["F3"] == ("F1xF2",)


def test_design_columns_take_the_assigned_columns():
    assignment = choose_array([2] * 7)
    assert np.array_equal(assignment.design(), assignment.array.table)


@pytest.mark.parametrize(
    ("levels", "interactions", "message"),
    [
        ([2] * 90, [], "degrees of freedom"),
        ([7, 7], [], "no array has a column with 7 levels"),
        ([5] * 12, [], "no catalogue array fits"),
        ([2, 2], [(0, 0)], "two different factors"),
        ([2, 2], [(0, 5)], "two different factors"),
        ([1, 2], [], "counts >= 2"),
    ],
)
def test_nothing_fits_says_why(levels, interactions, message):
    with pytest.raises(DesignError, match=message):
        choose_array(levels, interactions)


def test_search_limit_is_an_error_by_default():
    with pytest.raises(SearchLimitError, match=r"hit the limit of 3 placements in L18.*raise search_limit") as raised:
        choose_array([3, 3, 2, 3, 2], [(1, 3), (0, 2), (0, 4)], search_limit=3)
    assert isinstance(raised.value, DesignError)
    assert raised.value.limit == 3 and "L18(2^1 3^7)" in raised.value.unsettled


def test_search_limit_can_be_a_flag_on_the_result():
    assignment = choose_array([3, 3, 2, 3, 2], [(1, 3), (0, 2), (0, 4)], search_limit=10, on_limit="continue")
    assert not assignment.proved_smallest
    assert "L18(2^1 3^7)" in assignment.unsettled
    assert all(name != assignment.array.name for name in assignment.unsettled)


def test_complete_search_is_proved_smallest():
    assignment = choose_array([3, 3, 2, 3, 2], [(1, 3), (0, 2), (0, 4)])
    assert assignment.array.name == "L81(3^40)"
    assert assignment.proved_smallest


def test_bad_limit_options_are_refused():
    with pytest.raises(DesignError, match="on_limit must be one of error, continue"):
        choose_array([2, 2], on_limit="ignore")
    with pytest.raises(DesignError, match="search_limit"):
        choose_array([2, 2], search_limit=0)


def test_dummy_grouping_is_any_split_with_the_sizes_of_code_mod_levels():
    assignment = choose_array([5, 3, 2], [(0, 1)])
    assert assignment.factors[1].kind == "dummy"
    for placement in assignment.factors:
        counts = np.bincount(placement.level_map, minlength=placement.levels)
        expected = np.bincount(np.arange(len(placement.level_map)) % placement.levels)
        assert sorted(counts.tolist()) == sorted(expected.tolist())
        assert counts[0] == counts.max()  # factor level 0 is the doubled (dummy) level
