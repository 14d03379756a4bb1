"""The reproduction library: the shipped study files are the paper's, the comparison is computed, and the anomalies'
evidence follows from the numbers given to them (not from prose constants)."""

import dataclasses
import math

import numpy as np
import pytest

from robotol.design import get_array
from robotol.errors import RobotolError
from robotol.paper import anomalies, printed
from robotol.paper.comparison import CaseTableComparison
from robotol.paper.reproduce import _case_table, _resolve, reproduce_paper, study_path
from robotol.study import load_study, run_study
from robotol.study.config.schema import StudyConfig


@pytest.fixture(scope="module")
def comparison():
    return reproduce_paper()


def test_shipped_study_files_exist_and_follow_the_paper():
    two_link = load_study(study_path("two_link"))
    # The outer array printed in Section 3.2 is the study's: L8 columns 1, 2, 4, 7, level 1 = nominal - tolerance.
    columns = [column - 1 for column in two_link.noise.one_based_columns]
    np.testing.assert_array_equal(get_array("L8").one_based()[:, columns], printed.TWO_LINK_OUTER_RUNS)
    rhino = load_study(study_path("rhino"))
    assert rhino.inner.cases == 32 and rhino.noise.runs == 16
    with pytest.raises(RobotolError, match="two_link, rhino"):
        study_path("puma")


def test_comparison_holds_every_table_in_the_paper_order(comparison):
    assert set(comparison.case_tables) == {"1", "3", "4"} and set(comparison.anova_tables) == {"2", "5", "6"}
    for key, table in comparison.case_tables.items():
        assert table.printed is printed.CASE_TABLES[key]
        assert table.taguchi_sn.shape == table.montecarlo_sn.shape == table.analytic_sn.shape == (table.printed.cases,)
        assert table.montecarlo_samples == 10_000
        low, high = table.montecarlo_interval.T
        assert np.all(low < table.montecarlo_sn) and np.all(table.montecarlo_sn < high)
    assert comparison.case_tables["4"].as_published_sn is not None
    assert comparison.case_tables["1"].as_published_sn is None
    assert [item.printed for item in comparison.improvements] == list(printed.IMPROVEMENTS)
    assert [anomaly.number for anomaly in comparison.anomalies] == list(range(1, anomalies.ANOMALY_COUNT + 1))
    assert comparison.evaluations.ratio == 625


def test_same_seed_is_bit_identical_and_the_seed_only_moves_monte_carlo():
    first, again, other = (run_study(_resolve("two_link", seed)) for seed in (0, 0, 5))
    np.testing.assert_array_equal(
        first.estimate("position", "montecarlo").sn, again.estimate("position", "montecarlo").sn
    )
    assert not np.array_equal(first.estimate("position", "montecarlo").sn, other.estimate("position", "montecarlo").sn)
    np.testing.assert_array_equal(first.estimate("position", "taguchi").sn, other.estimate("position", "taguchi").sn)
    assert other.seed == 5


def test_a_study_with_other_cases_is_refused():
    mapping = load_study(study_path("two_link")).study.config.to_mapping()
    mapping["factors"][0]["tolerances"] = [0.01, 0.03]
    mapping["estimators"] = {"taguchi": {}, "montecarlo": {"samples": 100}, "analytic": {}}
    result = run_study(StudyConfig.from_mapping(mapping))
    with pytest.raises(RobotolError, match="not those of Table 1"):
        _case_table(result, printed.TABLE_1, None)


def test_two_point_five_seven_reproduces_only_at_the_printed_precision(comparison):
    item = next(entry for entry in comparison.improvements if entry.printed.percent == 2.57)
    # Full precision gives 2.55 %; the paper's arithmetic on two-decimal S/N gives 2.57 %.
    assert abs(item.percent - 2.57) > 0.01
    assert item.percent_at_printed_precision == pytest.approx(2.57, abs=0.005)
    assert item.reproduces


def test_case13_evidence_follows_the_numbers_given(comparison):
    table1 = comparison.case_tables["1"]
    case13 = next(item for item in comparison.improvements if item.printed.case == 13)
    found = anomalies.table1_case13(table1, case13)
    assert found.quantity("case13_difference").computed == pytest.approx(0.187, abs=0.005)
    # Had robotol computed the printed 23.32, there would be nothing to show.
    taguchi = table1.taguchi_sn.copy()
    taguchi[12] = 23.32
    forged = anomalies.table1_case13(dataclasses.replace(table1, taguchi_sn=taguchi), case13)
    assert forged.quantity("case13_difference").computed == pytest.approx(0.0, abs=1e-12)
    assert "23.32 dB" in forged.summary


def test_three_sigma_offsets_are_measured_not_assumed(comparison):
    table1 = comparison.case_tables["1"]
    shifted = anomalies.three_sigma_wording(table1, table1.montecarlo_sn + 1.0, table1.montecarlo_sn + 2.0)
    base = shifted.quantity("offset_sigma_tol").computed
    assert shifted.quantity("offset_sigma_third").computed == pytest.approx(base + 1.0)
    assert shifted.quantity("offset_uniform").computed == pytest.approx(base + 2.0)
    real = comparison.anomalies[6]
    assert real.quantity("offset_sigma_third").computed == pytest.approx(20 * np.log10(3), abs=0.1)
    assert real.quantity("offset_uniform").computed == pytest.approx(10 * np.log10(3), abs=0.1)


def test_table5_f_value_from_the_printed_mean_squares(comparison):
    found = anomalies.table5_f_value(comparison.anova_tables["5"])
    assert found.quantity("f_from_printed_ms").computed == pytest.approx(2.4782 / 0.0633)
    assert found.quantity("f_table2_theta2").computed == found.quantity("f_printed").computed


def test_table4_anomaly_needs_the_as_published_recomputation():
    cases = printed.TABLE_4.cases
    without = CaseTableComparison(
        printed=printed.TABLE_4,
        taguchi_sn=np.zeros(cases),
        montecarlo_sn=np.zeros(cases),
        analytic_sn=np.zeros(cases),
        montecarlo_interval=np.zeros((cases, 2)),
        montecarlo_samples=1,
    )
    with pytest.raises(ValueError, match="as-published"):
        anomalies.table4_running_sum(without, None)


def test_table6_attempts_cover_correct_and_published_data(comparison):
    found = comparison.anomalies[5]
    keys = {series.key for series in found.series}
    assert keys == {"ss_correct", "ss_montecarlo", "ss_as_published", "ss_printed_taguchi", "ss_printed_montecarlo"}
    # Joints 2, 3 and 4 turn the hand about parallel axes: the correct S/N gives them equal sums of squares.
    correct = next(series for series in found.series if series.key == "ss_correct").values
    assert correct[0] == pytest.approx(correct[1], rel=1e-9) == pytest.approx(correct[2], rel=1e-9)
    assert found.quantity("best_relative_error").computed > 30.0


def test_first_order_fit_is_exact_for_any_geometry_and_fails_for_the_printed_table3(comparison):
    tolerances = printed.TABLE_3.tolerances
    sensitivities = np.array([3.0, 0.5, 7.0, 1.0, 0.0])  # any robot, any pose: some c_i >= 0
    sn = -10 * np.log10((tolerances**2) @ sensitivities)
    assert np.abs(anomalies._first_order_fit_residual(tolerances, sn)).max() < 1e-9
    found = comparison.anomalies[2]
    assert found.quantity("fit_rms_printed").computed > 1e-3
    assert found.quantity("fit_rms_computed").computed < 1e-5


def test_table4_improvement_reproduces_from_the_as_published_values(comparison):
    (orientation,) = [item for item in comparison.improvements if item.printed.table == "4"]
    assert orientation.reproduces is False
    assert orientation.as_published_percent == pytest.approx(28.57, abs=0.01)
    assert all(item.as_published_percent is None for item in comparison.improvements if item.printed.table != "4")


def test_three_sigma_wording_as_a_yield(comparison):
    # At the stretched pose of the tightest case the error is (dL1 + dL2, 18 dtheta1 + 8 dtheta2) cm: two
    # independent normals; the fraction within E = sqrt(sx^2 + sy^2) by one-dimensional integration.
    from scipy import integrate, stats

    (anomaly,) = [item for item in comparison.anomalies if item.number == 7]
    error = anomaly.quantity("tolerance_error").computed
    sx = math.sqrt(2) * 0.015
    sy = math.hypot(18 * math.radians(0.15), 8 * math.radians(0.15))
    assert error == pytest.approx(math.hypot(sx, sy), rel=1e-3)  # first order: J at theta = 0

    def within(scale):
        def density(y):
            return stats.norm.pdf(y, scale=sy * scale) * (
                2 * stats.norm.cdf(math.sqrt(max(error**2 - y**2, 0.0)), scale=sx * scale) - 1
            )

        return integrate.quad(density, -error, error, epsabs=1e-12)[0]

    assert anomaly.quantity("yield_first_order").computed == pytest.approx(within(1.0), abs=1e-6)
    assert anomaly.quantity("yield_three_sigma").computed == pytest.approx(within(1 / 3), abs=1e-6)
    low, high = anomaly.quantity("yield_sigma_tol_low").computed, anomaly.quantity("yield_sigma_tol_high").computed
    assert low <= within(1.0) <= high
    assert "of the paper's 10,000 robots" in anomaly.summary and "were the tolerances 3 sigma" in anomaly.summary


def test_the_comparison_shows_itself_briefly(comparison):
    lines = repr(comparison).splitlines()
    assert lines[0].startswith("PaperComparison: ") and len(lines) < 20
    assert any(line.startswith("  Table 4: 32 cases") for line in lines)
    frame = pytest.importorskip("pandas") and comparison.to_frame()
    assert frame.shape == (16 + 32 + 32, 7)
    assert list(frame["table"].unique()) == ["1", "3", "4"]
    assert frame.attrs["units"]["taguchi_sn"] == "dB"
    assert "<table" in comparison._repr_html_()
