"""The tightening search inside a study, with the pipeline's evaluation callback (built on robotol.evaluate):
direct evaluation on an orthogonal inner array (the Puma example), the paper's procedure unchanged on a full
factorial (the two-link study), and the JSON round trip. The search itself, on closed forms:
tests/analysis/test_direct_tightening.py."""

import itertools
import tomllib
from pathlib import Path

import numpy as np
import pytest

from robotol.analysis import best_tightening, percent_improvement, tight_and_loose_levels
from robotol.design.factors import ToleranceCases
from robotol.evaluate.analytic import analytic_estimate
from robotol.evaluate.taguchi import taguchi_estimate
from robotol.study import StudyConfig, load_results, load_study, run_study, save_results, study_from_config

ROOT = Path(__file__).resolve().parents[2]
PUMA = ROOT / "examples" / "puma560_workspace.toml"
TWO_LINK = ROOT / "src" / "robotol" / "paper" / "studies" / "two_link.toml"


def _config(path: Path, samples: int | None = 200) -> StudyConfig:
    mapping = tomllib.loads(path.read_text(encoding="utf-8"))
    montecarlo = mapping.get("estimators", {}).get("montecarlo")
    if montecarlo is not None and samples is not None:
        montecarlo["samples"] = samples
    return StudyConfig.from_mapping(mapping)


@pytest.fixture(scope="module")
def puma():
    study = study_from_config(_config(PUMA), base_directory=PUMA.parent)
    return load_study(study), run_study(study)


def test_puma_choices_are_direct_and_monotone(puma):
    result = puma[1]
    analysis = result.analysis("position")
    basis = analysis.tightening_basis
    assert basis.method == "exhaustive" and basis.chosen_by == "taguchi"
    assert basis.ranked == 2 ** len(result.factors) - 1
    assert "evaluated directly" in basis.description and "analytic" in basis.description
    counts = [choice.tightened_count for choice in analysis.tightening]
    assert counts == list(range(1, len(result.factors) + 1))
    sn = [choice.sn for choice in analysis.tightening]
    assert all(later >= earlier - 1e-9 for earlier, later in itertools.pairwise(sn)), sn
    reduction = [choice.rms_reduction_percent for choice in analysis.tightening]
    assert all(later >= earlier - 1e-7 for earlier, later in itertools.pairwise(reduction))
    assert all(choice.rms_reduction_percent > 0 for choice in analysis.tightening)
    for choice in analysis.tightening:
        assert all(len(names) == choice.tightened_count for names in choice.factors)
        assert choice.sets[0].tightened == choice.factors[0]


def test_puma_last_choice_is_the_all_tight_case(puma):
    resolved, result = puma
    analysis = result.analysis("position")
    last = analysis.tightening[-1]
    assert last.factors == (result.factor_names,)
    tight, _ = tight_and_loose_levels(resolved.factors)
    all_tight = np.flatnonzero(np.all(result.design.levels == tight, axis=1))
    assert all_tight.size == 1  # the L16 array has an all-tight run (case 1)
    assert last.sets[0].case == int(all_tight[0]) and last.cases == (int(all_tight[0]),)
    # Direct evaluation and the array's case agree.
    assert last.sn == pytest.approx(analysis.sn[all_tight[0]], abs=1e-9)


def test_puma_reference_is_all_loose_evaluated_directly(puma):
    resolved, result = puma
    analysis = result.analysis("position")
    basis = analysis.tightening_basis
    reference = basis.reference
    _, loose = tight_and_loose_levels(resolved.factors)
    assert reference.levels == tuple(int(level) for level in loose) and reference.tightened == ()
    # The all-loose set is evaluated directly; it is a case of the array only when the placement has that run.
    all_loose = np.flatnonzero(np.all(result.design.levels == loose, axis=1))
    assert reference.direct and reference.case == (int(all_loose[0]) if all_loose.size else None)
    # An independent evaluation of the all-loose set, worst over poses as the study analyses.
    cases = ToleranceCases(
        tuple(factor.parameter for factor in resolved.factors),
        np.array([[max(factor.tolerances) for factor in resolved.factors]]),
    )
    taguchi = taguchi_estimate(resolved.robot, cases, resolved.poses, noise=resolved.noise).sn.min(axis=1)[0]
    analytic = analytic_estimate(resolved.robot, cases, resolved.poses, distribution="normal", k=1.0).sn.min(axis=1)[0]
    assert reference.sn[basis.estimators.index("taguchi")] == pytest.approx(taguchi, abs=1e-9)
    assert reference.sn[basis.estimators.index("analytic")] == pytest.approx(analytic, abs=1e-9)
    # Percentages are against it.
    first = analysis.tightening[0]
    expected = percent_improvement(np.array([taguchi, first.sn]), 0)
    assert first.rms_reduction_percent == pytest.approx(expected.rms_reduction_percent[1])
    assert first.paper_percent == pytest.approx(expected.paper_percent[1])


def test_puma_best_single_factor_checked_by_brute_force(puma):
    resolved, result = puma
    analysis = result.analysis("position")
    loose = np.array([max(factor.tolerances) for factor in resolved.factors])
    rows = np.repeat(loose[np.newaxis, :], len(loose), axis=0)
    rows[np.arange(len(loose)), np.arange(len(loose))] = [min(factor.tolerances) for factor in resolved.factors]
    cases = ToleranceCases(tuple(factor.parameter for factor in resolved.factors), rows)
    sn = taguchi_estimate(resolved.robot, cases, resolved.poses, noise=resolved.noise).sn.min(axis=1)
    assert analysis.tightening[0].factors[0] == (result.factor_names[int(np.argmax(sn))],)
    assert analysis.tightening[0].sn == pytest.approx(sn.max(), abs=1e-9)


def test_puma_findings_say_which_values_are_direct(puma):
    from robotol.report.study_report import findings

    lines = findings(puma[1])
    assert any(line.startswith("Tightening choices: evaluated directly") for line in lines)
    assert any(line.startswith("Tighten 1: ") and "(evaluated directly)" in line for line in lines)
    assert any(line.startswith("Confirmation at the best level") for line in lines)


def test_full_factorial_choices_are_the_papers(tmp_path):
    result = run_study(study_from_config(_config(TWO_LINK, samples=200), base_directory=TWO_LINK.parent))
    analysis = result.analysis("position")
    assert analysis.tightening_basis.method == "design" and analysis.tightening_basis.evaluations == 0
    assert [tuple(case + 1 for case in choice.cases) for choice in analysis.tightening] == [(14,), (13,), (5, 9), (1,)]
    assert analysis.tightening[2].factors == (("L1", "theta1", "theta2"), ("L2", "theta1", "theta2"))
    assert not any(item.direct for choice in analysis.tightening for item in choice.sets)
    assert analysis.tightening_basis.reference.case == 15
    # Exactly what the paper's procedure (the cases of the design against the loosest case) gives.
    old = best_tightening(result.design.levels, analysis.sn, result.factor_names, reference=15, tie_tolerance=0.005)
    for before, after in zip(old, analysis.tightening, strict=True):
        assert (before.cases, before.factors, before.sn) == (after.cases, after.factors, after.sn)
        assert (before.paper_percent, before.rms_reduction_percent) == (
            after.paper_percent,
            after.rms_reduction_percent,
        )
    # At the printed resolution the paper's 17.48, 27.14 and 31.60 % come back.
    rounded = percent_improvement(np.round(analysis.sn, 2), 15).paper_percent
    for choice, printed in zip(analysis.tightening, (17.48, None, 27.14, 31.60), strict=True):
        if printed is not None:
            assert rounded[choice.cases[0]] == pytest.approx(printed, abs=0.02)


def test_json_round_trip_keeps_the_tightening(puma, tmp_path):
    result = puma[1]
    loaded = load_results(save_results(result, tmp_path / "results.json"))
    for first, second in zip(result.analyses, loaded.analyses, strict=True):
        assert first.tightening == second.tightening
        assert first.tightening_basis == second.tightening_basis
