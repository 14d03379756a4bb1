"""One round-off rule: ties in response-table ranks, zero effects in Lenth's PSE, factors with no effect in the
"largest contributions" and in the report's ANOVA table."""

import itertools
import tomllib

import numpy as np
import pytest

from robotol.analysis import anova, lenth_analysis, response_table
from robotol.analysis.roundoff import ROUND_OFF, at_round_off, snap_ties
from robotol.design import get_array
from robotol.report.document import render_markdown
from robotol.report.study_report import findings, study_document
from robotol.study import StudyConfig, run_study

FULL_3 = np.array(list(itertools.product((0, 1), repeat=3)))


def test_rule():
    assert at_round_off([1e-28, 1e-3, 0.0], 100.0).tolist() == [True, False, True]
    assert snap_ties(np.array([2.0, 2.0 + 1e-13, 1.0])).tolist() == [2.0, 2.0, 1.0]
    assert ROUND_OFF == 1e-9


def test_response_table_ties_deltas_equal_to_round_off():
    signs = 2.0 * FULL_3 - 1.0
    sn = 10.0 + 2.0 * signs[:, 0] + 2.0 * (1.0 + 1e-13) * signs[:, 1] + 0.5 * signs[:, 2]
    table = response_table(FULL_3, sn, ["A", "B", "C"])
    assert [line.rank for line in table.factors] == [1, 1, 3]
    # A real difference still ranks.
    sn = 10.0 + 2.0 * signs[:, 0] + 2.001 * signs[:, 1]
    assert [line.rank for line in response_table(FULL_3, sn, ["A", "B", "C"]).factors] == [2, 1, 3]


def test_lenth_with_more_than_half_zero_effects_is_not_fooled():
    effects = np.array([0.0, 0.0, 0.0, 1e-16, 5.0, 3.0, 0.1])
    names = ["A", "B", "C", "D", "E", "F", "G"]
    result = lenth_analysis(effects, names)
    assert result.zero_effects == 4
    assert result.pseudo_standard_error > 0.0
    assert not result.significant[3]  # 1e-16 is no effect, not a significant one
    assert "4 of 7 effects are zero to round-off" in result.note and "E, F, G" in result.note
    # Half or fewer zeros: Lenth's method as published (PSE = 1.5 median of the trimmed magnitudes).
    plain = lenth_analysis(np.array([0.0, 0.0, 4.0, 3.0, 0.2, 0.1]), names[:6])
    magnitudes = np.array([0.0, 0.0, 4.0, 3.0, 0.2, 0.1])
    trimmed = magnitudes[magnitudes < 2.5 * 1.5 * np.median(magnitudes)]
    assert plain.note == "" and plain.pseudo_standard_error == pytest.approx(1.5 * np.median(trimmed))


def test_lenth_with_one_non_zero_effect_declares_nothing():
    result = lenth_analysis(np.array([0.0, 1e-17, 0.0, 2.5]), ["A", "B", "C", "D"])
    assert result.significant == (False, False, False, False)
    assert np.isnan(result.pseudo_standard_error)
    assert "only D is not" in result.note


def test_saturated_anova_says_how_zero_effects_were_handled():
    levels = np.asarray(get_array("L8").table)
    signs = 2.0 * levels - 1.0
    sn = 20.0 + 3.0 * signs[:, 0] + 1.0 * signs[:, 1] + 1e-15 * signs[:, 2]
    result = anova(levels, sn, list("ABCDEFG"))
    assert result.error.df == 0 and result.lenth is not None
    assert result.lenth.zero_effects == 5
    assert result.significant() != ("A", "B", "C")  # C's 1e-15 is not an effect
    assert "C" not in result.significant()
    assert any("5 of 7 effects are zero to round-off" in warning for warning in result.warnings)


def _study(metric: str) -> str:
    return f"""\
schema_version = 1
[study]
name = "no-effect"
[robot]
builtin = "planar2"
[[poses]]
name = "bent"
joints_deg = [20.0, 45.0]
[[factors]]
parameter = "a1"
name = "L1"
tolerances = [0.015, 0.03]
[[factors]]
parameter = "theta1"
tolerances_deg = [0.15, 0.3]
[[factors]]
parameter = "theta2"
tolerances_deg = [0.1, 0.4]
[responses]
measure = "orientation"
orientation_metric = "{metric}"
[estimators.taguchi]
[analysis]
interactions = [["theta1", "theta2"]]
"""


def test_a_factor_with_no_effect_is_not_a_largest_contribution_and_shows_as_zero():
    # L1 cannot turn the hand: its SS is round-off (2.5e-29 dB^2 with numpy 2; exactly 0 with numpy 1.26), with a
    # zero error.
    result = run_study(StudyConfig.from_mapping(tomllib.loads(_study("geodesic"))))
    row = result.analysis("orientation").anova.row("L1")
    assert abs(row.ss) < 1e-20
    headline = next(line for line in findings(result) if line.startswith("Orientation ("))
    assert "L1" not in headline.split("significant")[0]
    assert "largest contributions theta2" in headline
    markdown = render_markdown(study_document(result))
    assert "| L1 | 1 | 0 | 0 |" in markdown
    assert "e-29" not in markdown and "e-28" not in markdown
    assert "No pooling. Zero error: the error sum of squares is zero to rounding" in markdown
    if row.ss != 0.0:
        assert "are round-off and shown as 0" in markdown
