"""The ANOVA model from the design alone, typed terms and rows, the significance method, the column-oriented table."""

import math

import numpy as np
import pytest

from robotol.analysis import (
    ZERO_ERROR_WARNING,
    AnovaModel,
    AnovaResult,
    Term,
    anova,
    anova_model,
    guard_zero_error,
    model_term,
    response_table,
)
from robotol.analysis.lenth import lenth_applies
from robotol.design import get_array
from robotol.display import MAX_REPR_LINES
from robotol.errors import DataFileError, DesignError, UnknownNameError

# L8(2^7) with A, B, C, D on columns 1, 2, 4, 7 and AxB fitted (its column 3 kept free of factors). Column products
# in L8: 1x2 = 3, 1x4 = 5, 1x7 = 6, 2x4 = 6, 2x7 = 5, 4x7 = 3. So AxB (3) is confounded with CxD (3); the main
# effects are clear of every two-factor interaction (resolution IV); AxC, BxD (5) and AxD, BxC (6) are unfitted.
L8 = get_array("L8").table
LEVELS = L8[:, [0, 1, 3, 6]]
NAMES = ["A", "B", "C", "D"]


def test_model_of_l8_with_an_interaction_has_the_dfs_and_aliases():
    model = anova_model(LEVELS, NAMES, ["AxB"])
    assert [term.name for term in model.terms] == ["A", "B", "C", "D", "AxB"]
    assert [term.factors for term in model.terms] == [(0,), (1,), (2,), (3,), (0, 1)]
    assert [term.order for term in model.terms] == [1, 1, 1, 1, 2]
    assert model.df == (1, 1, 1, 1, 1)
    assert (model.runs, model.observations, model.total_df, model.residual_df, model.error_df) == (8, 8, 7, 2, 2)
    assert model.aliases == ((), (), (), (), (Term((2, 3)),))
    assert model.aliases_of("AxB")[0].name == "CxD"
    assert model.aliases_of(Term((0,))) == ()
    assert not model.saturated and model.pooled == ()


def test_model_of_l8_with_a_main_effect_on_an_interaction_column():
    # C on column 3 = 1x2: C is confounded with AxB, and AxB with C; BxC sits on column 1 = A.
    model = anova_model(L8[:, [0, 1, 2]], ["A", "B", "C"])
    assert [tuple(item.name for item in aliases) for aliases in model.aliases] == [("BxC",), ("AxC",), ("AxB",)]
    with pytest.raises(DesignError, match="terms C and AxB are aliased"):
        anova_model(L8[:, [0, 1, 2]], ["A", "B", "C"], ["AxB"])


def test_model_with_three_levels_and_pooling():
    table = np.array([[a, b] for a in range(3) for b in range(3)] * 2)
    model = anova_model(table, ["P", "Q"], [["P", "Q"]], pool=["PxQ"])
    assert model.df == (2, 2, 4)
    assert model.pooled == (Term((0, 1)),)
    assert (model.residual_df, model.error_df) == (9, 13)
    assert model.df_of(["Q"]) == 2


def test_model_checks_are_the_anovas():
    with pytest.raises(UnknownNameError, match="cannot pool 'AxC': not a model term; terms: A, B, C, D, AxB"):
        anova_model(LEVELS, NAMES, ["AxB"], pool=["AxC"])
    with pytest.raises(DesignError, match="every term would be pooled"):
        anova_model(LEVELS[:, :1], ["A"], pool=["A"])
    with pytest.raises(DesignError, match="is given twice"):
        anova_model(LEVELS, NAMES, ["AxB", "B*A"])
    with pytest.raises(DesignError, match="terms AxD and BxC are aliased"):
        anova_model(LEVELS, NAMES, ["AxB", "AxC", "AxD", "BxC"])
    with pytest.raises(DesignError, match="replicates"):
        anova_model(LEVELS, NAMES, replicates=0)


def test_fit_is_the_anova():
    values = np.array([3.0, 5.0, 4.5, 7.0, 2.0, 6.5, 8.0, 1.0])
    model = anova_model(LEVELS, NAMES, ["AxB"])
    fitted = model.fit(values)
    direct = anova(LEVELS, values, NAMES, ["AxB"])
    assert fitted.rows == direct.rows
    assert fitted.model.terms == direct.model.terms
    with pytest.raises(DesignError, match="2 replicates per run for a model of 1"):
        model.fit(np.stack([values, values], axis=1))


def test_rows_carry_their_term_and_kind():
    values = np.array([3.0, 5.0, 4.5, 7.0, 2.0, 6.5, 8.0, 1.0])
    result = anova(LEVELS, values, NAMES, ["AxB"])
    assert result.kind == ("term",) * 5 + ("error", "total")
    assert result.term[:5] == result.model.terms and result.term[5:] == (None, None)
    assert result.error.kind == "error" and result.error.term is None
    assert result.row(Term((0, 1))).source == "AxB"
    assert result.row(["B", "A"]).term == Term((0, 1))
    assert result.row("total").kind == "total"
    with pytest.raises(UnknownNameError, match="no ANOVA row 'AxC'"):
        result.row("AxC")


def test_factor_names_with_x_error_and_total_are_read_as_factors():
    # Names that look like interactions or like the error and total rows: the terms say what each row is.
    names = ["x", "dx2", "error", "total"]
    values = np.array([3.0, 5.0, 4.5, 7.0, 2.0, 6.5, 8.0, 1.0])
    result = anova(LEVELS, values, names, [["x", "dx2"]])
    assert result.source == ("x", "dx2", "error", "total", "xxdx2", "error", "total")
    assert [row.term.order for row in result.term_rows] == [1, 1, 1, 1, 2]
    assert [row.kind for row in result.rows].count("error") == 1
    # A factor named "error" is a factor: row() gives its main effect; the error row is .error.
    assert result.row("error").kind == "term" and result.row("error").term == Term((2,))
    assert result.error.df == result.model.error_df == 2
    assert result.total.ss == pytest.approx(np.sum((values - values.mean()) ** 2))
    assert result.row("xxdx2").term == Term((0, 1))
    assert all(isinstance(term, Term) for term in result.significant_terms(0.5))


def test_significance_method_is_a_typed_field():
    values = np.array([3.0, 5.0, 4.5, 7.0, 2.0, 6.5, 8.0, 1.0])
    assert anova(LEVELS, values, NAMES).significance_method == "f_test"
    saturated = anova(L8, values, list("ABCDEFG"))
    assert saturated.significance_method == "lenth" and saturated.lenth is not None
    assert saturated.significant() == tuple(term.name for term in saturated.significant_terms())
    three = np.array([[a, b] for a in range(3) for b in range(3)])
    none = anova(three, np.arange(9.0) ** 2, ["P", "Q"], ["PxQ"])
    assert none.significance_method == "none" and none.lenth is None and none.significant() == ()


def test_lenth_applies_once_for_saturated_and_zero_error():
    assert lenth_applies((2, 2, 2), [Term((0,)), Term((1, 2))])
    assert not lenth_applies((2, 3), [Term((0,)), Term((1,))])
    assert not lenth_applies((2, 2), [Term((0,))])
    # Two replicates of a saturated L4 with identical copies: zero error, judged by Lenth like a saturated L4.
    table = get_array("L4").table
    values = np.array([1.0, 4.0, 2.5, 9.0])
    saturated = anova(table, values, ["A", "B", "C"])
    repeated = np.concatenate([table, table])
    guarded = guard_zero_error(
        anova(repeated, np.concatenate([values, values]), ["A", "B", "C"]), np.concatenate([values, values])
    )
    assert guarded.zero_error and ZERO_ERROR_WARNING in guarded.warnings
    assert guarded.significance_method == saturated.significance_method == "lenth"
    np.testing.assert_allclose(guarded.lenth.effects, saturated.lenth.effects)
    assert all(math.isnan(row.f) for row in guarded.term_rows)
    assert not saturated.zero_error


def test_columns_are_read_only_arrays():
    result = anova(LEVELS, np.array([3.0, 5.0, 4.5, 7.0, 2.0, 6.5, 8.0, 1.0]), NAMES, ["AxB"])
    for column in (result.df, result.ss, result.ms, result.f, result.p, result.contribution_percent, result.pooled):
        assert column.shape == (7,) and not column.flags.writeable
    assert result.df.dtype.kind == "i" and result.pooled.dtype == bool
    np.testing.assert_allclose(result.ss[:-1].sum(), result.ss[-1])


def test_repr_html_and_frame():
    result = anova(LEVELS, np.array([3.0, 5.0, 4.5, 7.0, 2.0, 6.5, 8.0, 1.0]), NAMES, ["AxB"])
    lines = repr(result).splitlines()
    assert lines[0].startswith("AnovaResult: 8 observations, 5 terms, error DF 2; significance by F test")
    assert len(lines) < MAX_REPR_LINES and any(line.split()[0] == "AxB" for line in lines[2:])
    assert len(repr(result.model).splitlines()) < MAX_REPR_LINES
    assert "AxB: 1 DF; aliased with CxD" in repr(result.model)
    pytest.importorskip("pandas")
    frame = result.to_frame()
    assert list(frame.columns) == ["source", "kind", "order", "df", "ss", "ms", "f", "p", "contribution", "pooled"]
    assert frame.attrs["units"] == {"contribution": "%"}
    assert frame["kind"].tolist()[-2:] == ["error", "total"] and frame["order"].tolist() == [1, 1, 1, 1, 2, 0, 0]
    assert "<table" in result._repr_html_()
    assert result.model.to_frame()["aliased_with"].tolist() == ["", "", "", "", "CxD"]


def test_dict_round_trip_keeps_terms_and_method():
    table = get_array("L4").table
    result = anova(table, np.array([1.0, 4.0, 2.5, 9.0]), ["A", "B", "C"])
    back = AnovaResult.from_dict(result.to_dict())
    assert back.rows == result.rows and back.model.terms == result.model.terms
    assert back.significance_method == "lenth" and back.significant() == result.significant()
    np.testing.assert_array_equal(back.lenth.effects, result.lenth.effects)
    assert isinstance(AnovaModel.from_dict(result.model.to_dict()), AnovaModel)
    assert [row["source"] for row in result.to_dict()["rows"]] == ["A", "B", "C", "error", "total"]
    old = {key: value for key, value in result.to_dict().items() if key != "model"}
    with pytest.raises(DataFileError, match="ANOVA data without its model"):
        AnovaResult.from_dict(old)


def test_model_term_names_and_orders():
    term = model_term([2, 0], ["p", "q", "r"])
    assert term == Term((0, 2)) and term.name == "pxr" and str(term) == "pxr" and term.order == 2
    assert not term.is_main_effect and model_term([1], ["p", "q"]).is_main_effect


def test_response_table_is_column_oriented():
    levels = np.array([[0, 0], [1, 1], [2, 0], [0, 1], [1, 0], [2, 1]])
    response = np.array([[1.0, 3.0], [2.0, 2.0], [5.0, 7.0], [0.0, 2.0], [4.0, 4.0], [8.0, 8.0]])
    table = response_table(levels, np.array([10.0, 8.0, 2.0, 11.0, 6.0, 1.0]), ["A", "B"], response)
    assert table.factor_names == ("A", "B") and table.level_counts == (3, 2)
    assert table.sn_means.shape == (2, 3) and math.isnan(table.sn_means[1, 2])
    assert not table.sn_means.flags.writeable and not table.rank.flags.writeable
    np.testing.assert_allclose(table.delta, [9.0, 2 / 3])
    assert table.rank.tolist() == [1, 2] and table.best_level.tolist() == [0, 1]
    np.testing.assert_allclose(table.factors[1].sn_means, [6.0, 20 / 3])
    back = type(table).from_dict(table.to_dict())
    np.testing.assert_array_equal(back.sn_means, table.sn_means)
    np.testing.assert_array_equal(back.response_means, table.response_means)
    assert back.rank.tolist() == table.rank.tolist()
    lines = repr(table).splitlines()
    assert lines[0].startswith("ResponseTable: 2 factors") and len(lines) == 4
    pytest.importorskip("pandas")
    frame = table.to_frame()
    assert list(frame.columns) == [
        "factor",
        "levels",
        "sn_level_1",
        "sn_level_2",
        "sn_level_3",
        "delta",
        "rank",
        "best_level",
        "response_level_1",
        "response_level_2",
        "response_level_3",
        "response_delta",
    ]
    assert frame.attrs["units"]["delta"] == "dB" and frame.attrs["units"]["sn_level_3"] == "dB"
