"""Inner designs: the paper's full-factorial order and arrays with a column assignment."""

import numpy as np
import pytest

from robotol.design import full_factorial_design, inner_design, tolerance_factor
from robotol.errors import DesignError


def _factors():
    return [
        tolerance_factor("a1", [0.015, 0.03], name="L1"),
        tolerance_factor("a2", [0.015, 0.03], name="L2"),
        tolerance_factor("theta1", [0.15, 0.3], degrees=True),
        tolerance_factor("theta2", [0.15, 0.3], degrees=True),
    ]


def test_full_factorial_is_in_the_papers_case_order():
    design = full_factorial_design(_factors())
    assert design.cases == 16 and design.factor_names == ("L1", "L2", "theta1", "theta2")
    # Table 1: case 2 loosens theta2 only, case 9 loosens L1 only, case 16 is all loose.
    np.testing.assert_allclose(design.tolerances[1], [0.015, 0.015, np.radians(0.15), np.radians(0.3)])
    np.testing.assert_allclose(design.tolerances[8], [0.03, 0.015, np.radians(0.15), np.radians(0.15)])
    np.testing.assert_array_equal(design.levels[15], [1, 1, 1, 1])
    np.testing.assert_array_equal(design.levels[:, 0], [0] * 8 + [1] * 8)
    assert inner_design(_factors()).tolerances.tobytes() == design.tolerances.tobytes()


def test_array_with_column_assignment():
    design = inner_design(_factors(), array="L8", columns=[0, 1, 3, 6])
    assert design.cases == 8 and design.one_based_columns == (1, 2, 4, 7)
    np.testing.assert_array_equal(design.levels, design.array.table[:, [0, 1, 3, 6]])
    default = inner_design(_factors(), array="L8")
    assert default.columns == (0, 1, 2, 3)


def test_mixed_levels_use_matching_columns():
    factors = [tolerance_factor("theta1", [0.1, 0.2], degrees=True), tolerance_factor("d2", [0.1, 0.2, 0.3])]
    design = inner_design(factors, array="L18")
    assert design.array.levels[design.columns[0]] == 2 and design.array.levels[design.columns[1]] == 3
    assert set(np.unique(design.tolerances[:, 1])) == {0.1, 0.2, 0.3}


def test_bad_assignments_are_refused():
    with pytest.raises(DesignError, match="4 factors"):
        inner_design(_factors(), array="L8", columns=[0, 1, 2])
    with pytest.raises(DesignError, match="distinct"):
        inner_design(_factors(), array="L8", columns=[0, 1, 2, 2])
    with pytest.raises(DesignError, match="outside"):
        inner_design(_factors(), array="L8", columns=[0, 1, 2, 7])
    with pytest.raises(DesignError, match="3 levels"):
        inner_design(_factors()[:2], array="L9", columns=[0, 1])
    with pytest.raises(DesignError, match="only once"):
        full_factorial_design([_factors()[0], _factors()[0]])
    with pytest.raises(DesignError, match="at least one"):
        full_factorial_design([])


def test_frame_keeps_every_factor_when_display_names_clash():
    pytest.importorskip("pandas")
    factors = [
        tolerance_factor("a1", [0.1, 0.2], name="case"),
        tolerance_factor("a2", [0.3, 0.4], name="X"),
        tolerance_factor("theta1", [0.01, 0.02], name="X"),
    ]
    frame = inner_design(factors).to_frame()
    assert list(frame.columns) == ["case", "a1", "a2", "theta1"]
    assert list(frame["case"]) == [1, 2, 3, 4, 5, 6, 7, 8]
    assert sorted(set(frame["a1"])) == [0.1, 0.2]
    assert frame.attrs["units"] == {"theta1": "rad"}
