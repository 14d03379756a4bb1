"""The paper's Tables 2 and 5 (ANOVA) and its percentage improvements, from its own printed S/N values.

Honest tolerances. Table 1 prints S/N to 2 decimals (+-0.005 dB each). A main-effect SS of the 16 cases is
``(sum at level 1 - sum at level 0)^2 / 16``; the rounding of 16 values moves that difference by up to 0.08 dB
(about 0.02 dB typically) and so SS(L1) ~ 0.9 (difference ~ 3.8) by up to ~4 % (~1 % typically): 1 % is what the
issue asks, and it holds, but for L1/L2 it is not a margin to spare. A percentage improvement (a - b) / b moves
by up to (0.005 + 0.005 a / b) / b x 100 ~ 0.06 percentage points, so the printed 2-decimal percentages are
checked within that propagated bound (they in fact agree to the printed digit, 0.005).
"""

import numpy as np
import pytest

from robotol.analysis import anova, best_tightening, loosest_case, percent_improvement

# docs/paper.md, anomaly 1: the recomputed Taguchi S/N of Table 1 case 13 (printed 23.32).
CASE_13_RECOMPUTED = 23.51


def _with_case_13_recomputed(values):
    corrected = values.copy()
    corrected[12] = CASE_13_RECOMPUTED
    return corrected


def test_table_2_from_table_1(two_link, printed_anova):
    result = anova(two_link.levels, _with_case_13_recomputed(two_link.taguchi), two_link.factors)
    assert result.error.df == 11
    for source in ("L1", "L2", "theta1", "theta2", "error"):
        df, ss = printed_anova[("2", source)]
        assert result.row(source).df == df
        assert result.row(source).ss == pytest.approx(ss, rel=0.01), source
    assert result.pooling_rule == "no pooling"
    assert result.significant() == ("L1", "L2", "theta1", "theta2")


def test_table_2_is_not_reproduced_by_the_printed_case_13(two_link, printed_anova):
    # The printed 23.32 moves SS(L1) by ~10 %: the printed Table 2 was computed from the correct 23.51.
    result = anova(two_link.levels, two_link.taguchi, two_link.factors)
    assert result.row("L1").ss == pytest.approx(0.98506, rel=1e-4)
    assert abs(result.row("L1").ss / printed_anova[("2", "L1")][1] - 1) > 0.05


def test_table_5_from_table_3(rhino, printed_anova):
    result = anova(rhino.levels, rhino.taguchi, rhino.factors, ["theta2xtheta4"], pool=["theta3", "theta5"])
    assert result.error.df == 27
    for source in ("theta1", "theta2", "theta4", "theta2xtheta4", "error"):
        df, ss = printed_anova[("5", source)]
        assert result.row(source).df == df
        assert result.row(source).ss == pytest.approx(ss, rel=0.01), source
    # With 4-decimal S/N the agreement is much closer than 1 %.
    assert result.row("theta4").ss == pytest.approx(87.8498, rel=1e-4)
    assert result.row("error").ss == pytest.approx(1.7093, rel=1e-4)
    # docs/paper.md, anomaly 5: the printed F 35.8194 of theta2 x theta4 is a copy of Table 2's; it is about 39.1.
    assert result.row("theta2xtheta4").f == pytest.approx(39.14, abs=0.01)
    assert [row.pooled for row in result.term_rows] == [False, False, True, False, True, False]


def _bound(case, reference):
    # Propagated rounding bound (percentage points) of (case - reference) / reference for 2-decimal inputs.
    return (0.005 + 0.005 * case / reference) / reference * 100


def test_table_1_improvements_and_choices(two_link):
    reference = loosest_case(two_link.levels)
    assert reference == 15  # case 16
    improvement = percent_improvement(two_link.taguchi, reference)
    for case, printed in ((14, 17.48), (5, 27.14), (9, 27.14), (1, 31.60)):
        value = improvement.paper_percent[case - 1]
        assert value == pytest.approx(printed, abs=_bound(two_link.taguchi[case - 1], 19.05))
        assert value == pytest.approx(printed, abs=0.005)
    # The text's 22.41 % (case 13) is built on the anomalous printed 23.32; with 23.51 it is 23.41 %.
    assert improvement.paper_percent[12] == pytest.approx(22.41, abs=0.005)
    corrected = percent_improvement(_with_case_13_recomputed(two_link.taguchi), reference)
    assert corrected.paper_percent[12] == pytest.approx(23.41, abs=0.005)
    # Beside it, the reduction of RMS error: 3.33 dB is 1 - 10^(-3.33/20) = 31.84 %.
    assert improvement.rms_reduction_percent[13] == pytest.approx(31.84, abs=0.005)

    choices = best_tightening(two_link.levels, two_link.taguchi, two_link.factors, reference=reference)
    assert [choice.tightened_count for choice in choices] == [1, 2, 3, 4]
    assert choices[0].cases == (13,) and choices[0].factors == (("theta1",),)
    assert choices[1].cases == (12,) and choices[1].factors == (("theta1", "theta2"),)
    # "Case 5 or 9": a tie at the printed resolution.
    assert choices[2].cases == (4, 8)
    assert choices[2].factors == (("L1", "theta1", "theta2"), ("L2", "theta1", "theta2"))
    assert choices[3].cases == (0,)
    assert [round(choice.paper_percent, 2) for choice in choices] == [17.48, 22.41, 27.14, 31.60]


def test_table_3_improvements(rhino):
    reference = loosest_case(rhino.levels)
    assert reference == 31  # case 32
    improvement = percent_improvement(rhino.taguchi, reference)
    # Tightening theta4 (case 30): 8.00 %; theta2, theta3 and theta4 (case 17 or 18): 15.15 %.
    assert improvement.paper_percent[29] == pytest.approx(8.00, abs=0.005)
    assert improvement.paper_percent[17] == pytest.approx(15.15, abs=0.005)
    assert improvement.paper_percent[16] == improvement.paper_percent[17]
    choices = best_tightening(rhino.levels, rhino.taguchi, rhino.factors, reference=reference)
    assert choices[0].factors[0] == ("theta4",)
    assert choices[0].paper_percent == pytest.approx(8.00, abs=0.005)
    # Halving every tolerance halves a first-order error: the RMS form says 50 % (6.0198 dB printed vs
    # 20 log10 2 = 6.0206 dB), where the paper's form says 19.16 %.
    assert choices[-1].rms_reduction_percent == pytest.approx(50.0, abs=0.01)
    assert choices[-1].paper_percent == pytest.approx(19.16, abs=0.005)


def test_transcription_agrees_with_robotol_paper(two_link, rhino):
    # Two independent transcriptions of the same printed tables.
    from robotol.paper.printed import TABLE_1, TABLE_3

    np.testing.assert_array_equal(TABLE_1.taguchi_sn, two_link.taguchi)
    np.testing.assert_array_equal(TABLE_1.montecarlo_sn, two_link.montecarlo)
    np.testing.assert_array_equal(TABLE_3.taguchi_sn, rhino.taguchi)
    np.testing.assert_array_equal(TABLE_3.montecarlo_sn, rhino.montecarlo)
