"""The study findings: estimator comparisons state the offset their deviations' second moments imply, and
percent contributions never read "-0.0 %"; the ANOVA table note explains negative pure-SS contributions."""

import dataclasses

import numpy as np
import pytest

from robotol.evaluate import second_moment
from robotol.report import findings
from robotol.report.study_tables import anova_table
from robotol.study import load_results, run_study, save_results, study_from_text

STUDY = """\
schema_version = 1
[study]
name = "findings"
[robot]
builtin = "planar2"
[[poses]]
joints_deg = [0.0, 30.0]
[[factors]]
parameter = "a1"
tolerances = [0.015, 0.03]
[[factors]]
parameter = "theta1"
tolerances_deg = [0.15, 0.3]
[[factors]]
parameter = "theta2"
tolerances_deg = [0.15, 0.3]
[design.outer]
levels = {levels}
[responses]
measure = "{measure}"
[estimators.taguchi]
[estimators.montecarlo]
samples = 200
distribution = "{distribution}"
k = {k}
seed = 4
[estimators.analytic]
"""


def _run(levels=2, distribution="normal", k=1.0, measure="position"):
    text = STUDY.format(levels=levels, distribution=distribution, k=k, measure=measure)
    return run_study(study_from_text(text, origin="findings.toml", base_directory="."))


def _comparisons(result):
    return [line for line in findings(result) if " S/N differ by at most " in line]


def test_matching_second_moments_state_no_offset():
    # Normal with sigma = t (k = 1) has E[d^2] = t^2, as the two-level outer array: the estimators measure the same.
    result = _run()
    assert [item.spread.second_moment for item in result.estimates] == [1.0, 1.0, 1.0]
    lines = _comparisons(result)
    assert len(lines) == 2
    for line in lines:
        assert line.endswith(" dB over all cases and poses.")
        assert "expected" not in line


def test_three_level_outer_array_against_normal_states_its_offset():
    result = _run(levels=3)
    taguchi = result.estimate("position", "taguchi")
    assert taguchi.spread.kind == "three-level"
    assert taguchi.spread.second_moment == pytest.approx(2.0 / 3.0, rel=1e-15)
    offset = 10 * np.log10(2.0 / 3.0)  # analytic (t^2) against taguchi (2t^2/3): analytic's S/N is lower
    line = next(line for line in _comparisons(result) if line.startswith("Position: analytic"))
    assert f"of which {abs(offset):.3f} dB is expected because they measure different deviations" in line
    assert "analytic: normal sigma = t/1, E[d^2] = t^2; taguchi: the outer array's three levels -t, 0, +t" in line
    assert f"= {abs(offset):.3f} dB lower); the remainder" in line
    remainder = np.max(np.abs(result.estimate("position", "analytic").sn - taguchi.sn - offset))
    assert f"the remainder, at most {remainder:.3f} dB, is nonlinearity." in line


def test_truncated_normal_uses_its_own_second_moment():
    result = _run(distribution="truncated-normal", k=2.0)
    spread = result.estimate("position", "montecarlo").spread
    assert (spread.kind, spread.k) == ("truncated-normal", 2.0)
    assert spread.second_moment == second_moment("truncated-normal", 2.0)
    ratio = 1.0 / spread.second_moment
    line = next(line for line in _comparisons(result) if line.startswith("Position: montecarlo"))
    assert f"of which {10 * np.log10(ratio):.3f} dB is expected" in line
    assert "truncated normal sigma = t/2 cut at +-t, E[d^2] = " in line


def test_spread_survives_the_json_round_trip_and_old_results_state_no_offset(tmp_path):
    result = _run(levels=3)
    loaded = load_results(save_results(result, tmp_path / "results.json"))
    assert [item.spread for item in loaded.estimates] == [item.spread for item in result.estimates]
    assert findings(loaded) == findings(result)
    # A result written before the spread was recorded: the plain difference, no guessed offset.
    old = dataclasses.replace(
        result, estimates=tuple(dataclasses.replace(item, spread=None) for item in result.estimates)
    )
    assert all(line.endswith(" dB over all cases and poses.") for line in _comparisons(old))


def test_contributions_at_or_below_zero_are_not_printed_as_minus_zero():
    # The link length a1 does not move the orientation at all: its pure SS is 0 - MS_error, just below zero.
    result = _run(measure="orientation")
    analysis = result.analysis("orientation")
    contributions = {row.source: row.contribution_percent for row in analysis.anova.term_rows}
    assert contributions["a1"] <= 0.0  # the honest number stays in the result (and the tables)
    line = next(line for line in findings(result) if "largest contributions" in line)
    assert "-0.0" not in line and " a1 " not in line
    assert "theta1" in line and "theta2" in line
    table = anova_table(analysis)
    row = next(row for row in table.rows if row[0] == "a1")
    assert row[6] == contributions["a1"]
    assert "pure SS (SS - DF x MS_error)" in table.note and "negative contribution" in table.note


def test_tied_direct_sets_name_which_is_a_case_of_the_array():
    from robotol.analysis.direct_tightening import TightenedSet
    from robotol.report.study_report import _where_tied

    def tightened(case):
        return TightenedSet(("a",), (0,), case, True, (70.0,), 70.0)

    assert _where_tied([tightened(1), tightened(None)]) == "evaluated directly; set 1 = case 2 of the array"
    assert _where_tied([tightened(None), tightened(None)]) == "evaluated directly"
    assert _where_tied([tightened(4)]) == "evaluated directly, = case 5 of the array"
