"""One pipeline: ``run_study`` runs ``[optimize]`` too, and ``robotol optimize`` is a view of that result."""

import contextlib
import io
import json
from pathlib import Path

import numpy as np
import pytest

import robotol.optimize.run as optimize_run
import robotol.study.pipeline as pipeline
import robotol.study.resolve as resolve
from robotol.analysis.sensitivity import anova_importance
from robotol.cli import main
from robotol.study import load_results, result_to_json_data, run_study, save_results
from robotol.study.optimization import optimize_study

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "two_link_optimize.toml"


def _study(tmp_path: Path, *replacements: tuple[str, str], name: str = "study.toml") -> Path:
    """The two-link example with small sample counts (and the given text replacements)."""
    text = EXAMPLE.read_text(encoding="utf-8")
    text = text.replace("samples = 10000", "samples = 200").replace("samples = 200000", "samples = 2000")
    text = text.replace("samples = 4096", "samples = 128")
    for old, new in replacements:
        assert old in text, old
        text = text.replace(old, new)
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def _optimize_json(path: Path) -> dict:
    stream = io.StringIO()
    with contextlib.redirect_stdout(stream):
        assert main(["optimize", str(path), "--format", "json"]) == 0
    return json.loads(stream.getvalue())


@pytest.fixture(scope="module")
def small(tmp_path_factory):
    path = _study(tmp_path_factory.mktemp("one-pipeline"))
    return path, run_study(path)


def test_run_study_carries_the_optimisation_that_optimize_study_returns(small):
    path, result = small
    optimization = result.optimization
    assert optimization is not None and optimization.feasible
    alone = optimize_study(path)
    np.testing.assert_array_equal(alone.allocation.tolerances, optimization.allocation.tolerances)
    assert alone.confirmation.sn_db == optimization.confirmation.sn_db
    np.testing.assert_array_equal(alone.ranking.anova, optimization.ranking.anova)


def test_the_result_repr_names_the_optimisation(small):
    _, result = small
    lines = repr(result).splitlines()
    line = next(line for line in lines if line.startswith("  optimize: "))
    assert f"cost {result.optimization.allocation.cost:.4g}" in line
    assert len(lines) < 20


def test_the_sobol_ranking_uses_the_runs_own_taguchi_anova(tmp_path, monkeypatch):
    # The [analysis] aggregate is the target's ("worst"): the ranking's SS are the main effects of that ANOVA.
    path = _study(tmp_path, ("[optimize]\n", '[analysis]\naggregate = "worst"\n\n[optimize]\n'))

    def refuse(*arguments, **keywords):
        raise AssertionError("the optimisation re-ran the Taguchi estimate or its ANOVA")

    monkeypatch.setattr(optimize_run, "taguchi_estimate", refuse)
    monkeypatch.setattr(optimize_run, "anova", refuse)
    again = run_study(path)
    analysis = again.analysis("position", "taguchi")
    assert analysis.aggregate == "worst"
    # (rank_agreement snaps values equal to round-off, such as L1's and L2's SS, to one value)
    np.testing.assert_allclose(
        again.optimization.ranking.anova, anova_importance(analysis.anova, again.factor_names), rtol=1e-12
    )
    # With another [analysis] aggregate the run's Taguchi estimate is analysed again, not re-estimated: same SS
    # as when the aggregate matches (same S/N, same main effects).
    other = run_study(_study(tmp_path, name="mean.toml"))
    assert other.analysis("position", "taguchi").aggregate == "mean"
    np.testing.assert_allclose(other.optimization.ranking.anova, again.optimization.ranking.anova, rtol=1e-12)


def test_an_optimised_response_the_run_does_not_estimate_gets_its_own_taguchi_estimate(tmp_path):
    # Orientation is optimised, position analysed: the ranking still has the orientation Taguchi ANOVA.
    path = _study(
        tmp_path,
        ('response = "position"\naggregate = "worst"', 'response = "orientation"\naggregate = "worst"'),
        ("target = { min_sn_db = 22.0 }", "target = { min_sn_db = 0.0 }"),
    )
    result = run_study(path)
    assert result.responses == ("position",)
    optimization = result.optimization
    assert optimization.allocation.response == "orientation" and optimization.ranking is not None
    # theta1 and theta2 move the orientation of the planar arm; the link lengths do not.
    ss = dict(zip(result.factor_names, optimization.ranking.anova, strict=True))
    assert ss["theta1"] > 0 and ss["theta2"] > 0 and ss["L1"] == pytest.approx(0.0, abs=1e-9)


def test_robotol_optimize_resolves_the_study_once(tmp_path, monkeypatch, capsys):
    path = _study(tmp_path)
    calls = []
    original = resolve.resolve_study

    def counting(study):
        calls.append(study)
        return original(study)

    monkeypatch.setattr(resolve, "resolve_study", counting)
    monkeypatch.setattr(pipeline, "resolve_study", counting)
    assert main(["optimize", str(path)]) == 0
    assert len(calls) == 1
    assert "target: min_sn_db = 22 dB" in capsys.readouterr().out


def test_the_optimisation_honours_the_memory_budget(tmp_path, monkeypatch):
    path = _study(tmp_path, ("[optimize]\n", "[run]\nmemory_mib = 3\n\n[optimize]\n"))
    seen = {}
    for name in ("montecarlo_estimate", "sobol_indices", "allocate"):
        original = getattr(optimize_run, name)

        def spy(*arguments, _name=name, _original=original, **keywords):
            seen[_name] = keywords.get("memory_bytes")
            return _original(*arguments, **keywords)

        monkeypatch.setattr(optimize_run, name, spy)
    run_study(path)
    assert seen == dict.fromkeys(("montecarlo_estimate", "sobol_indices", "allocate"), 3 * 2**20)


def test_results_json_holds_the_optimisation_and_reads_back(small, tmp_path):
    _, result = small
    saved = save_results(result, tmp_path / "results.json")
    data = json.loads(saved.read_text(encoding="utf-8"))
    assert data["optimization"]["allocation"]["cost"] == pytest.approx(result.optimization.allocation.cost)
    back = load_results(saved)
    optimization = back.optimization
    np.testing.assert_array_equal(optimization.allocation.tolerances, result.optimization.allocation.tolerances)
    assert optimization.user_tolerances == result.optimization.user_tolerances
    assert optimization.factors == result.optimization.factors
    assert optimization.settings == result.optimization.settings
    assert result_to_json_data(back) == result_to_json_data(result)


def test_results_without_optimize_have_no_optimization_key(tmp_path):
    text = EXAMPLE.read_text(encoding="utf-8").replace("samples = 10000", "samples = 200")
    path = tmp_path / "plain.toml"
    path.write_text(text[: text.index("[optimize]")], encoding="utf-8")
    result = run_study(path)
    assert result.optimization is None
    assert "optimization" not in result_to_json_data(result)
    assert load_results(save_results(result, tmp_path / "results.json")).optimization is None


def test_the_run_report_shows_the_allocation(small, tmp_path, capsys):
    path, _ = small
    out = tmp_path / "out"
    assert main(["run", str(path), "--out", str(out)]) == 0
    report = (out / "report.md").read_text(encoding="utf-8")
    section = report[report.index("## Cheapest tolerances ([optimize])") : report.index("## Kinematics evaluations")]
    assert "Target: min_sn_db = 22 dB" in section and "Cheapest tolerances: a1 (L1) " in section
    assert "figures/pareto.png" in section and (out / "figures" / "pareto.png").is_file()
    assert "Cheapest tolerances ([optimize])" in (out / "report.html").read_text(encoding="utf-8")
    assert load_results(out / "results.json").optimization is not None
    assert "  [optimize] Cheapest tolerances: a1 (L1) " in capsys.readouterr().out


def test_an_infeasible_target_is_stated_in_the_run_report(tmp_path, capsys):
    path = _study(tmp_path, ("target = { min_sn_db = 22.0 }", "target = { min_sn_db = 80.0 }"))
    out = tmp_path / "out"
    assert main(["run", str(path), "--out", str(out)]) == 0
    report = (out / "report.md").read_text(encoding="utf-8")
    assert "No answer: target min_sn_db = 80 dB (position S/N at every pose) cannot be met" in report
    assert not (out / "figures" / "pareto.png").exists()
    assert "  [optimize] No answer: target min_sn_db = 80 dB" in capsys.readouterr().out
    # robotol optimize refuses the same study with that message.
    assert main(["optimize", str(path)]) == 2
    assert "cannot be met" in capsys.readouterr().err


def test_a_bad_target_is_refused_before_the_estimators_run(tmp_path, monkeypatch):
    path = _study(tmp_path, ("target = { min_sn_db = 22.0 }", 'target = { max_rms_error = 0.08, unit = "mm" }'))

    def refuse(*arguments, **keywords):
        raise AssertionError("an estimator ran")

    monkeypatch.setattr(pipeline, "taguchi_estimate", refuse)
    monkeypatch.setattr(pipeline, "montecarlo_estimate", refuse)
    with pytest.raises(Exception, match=r"optimize\.target\.unit.*'mm'.*'cm'"):
        run_study(path)


def test_validate_refuses_a_target_the_run_would_refuse(tmp_path, capsys):
    path = _study(tmp_path, ("target = { min_sn_db = 22.0 }", "target = { min_yield = 0.99 }"))
    assert main(["validate", str(path)]) == 2
    assert "a yield target needs a [spec] limit on the position error" in capsys.readouterr().err


def test_a_yield_optimisation_reads_back_and_shows_in_the_report(tmp_path, capsys):
    path = _study(
        tmp_path,
        ("target = { min_sn_db = 22.0 }", "target = { min_yield = 0.95 }"),
        ("[optimize]\n", '[spec]\nposition = { max = 2.0, unit = "mm" }\n\n[optimize]\n'),
    )
    out = tmp_path / "out"
    assert main(["run", str(path), "--out", str(out)]) == 0
    back = load_results(out / "results.json")
    found = back.optimization.yield_allocation
    assert found is not None and found.target.min_yield == 0.95 and found.first_order_yield >= 0.95
    np.testing.assert_array_equal(found.target.spec_poses, [True] * len(back.poses.names))
    assert back.optimization.yield_confirmation.samples == 2000
    report = (out / "report.md").read_text(encoding="utf-8")
    assert "Target: min_yield = 0.95 (position error within 2 mm at the worst spec pose, first order)." in report
    assert "Yield (Monte Carlo, 2000 robots, worst spec pose)" in report
