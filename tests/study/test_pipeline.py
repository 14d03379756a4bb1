"""The pipeline: typed results, aggregates over poses, analysis, determinism, JSON round trip, pandas tables."""

import builtins
import itertools

import numpy as np
import pytest

from robotol import __version__
from robotol.errors import RobotolError
from robotol.report import report_frames
from robotol.study import load_results, read_study, run_study, save_results
from study_samples import SMALL_STUDY


@pytest.fixture(scope="module")
def result(tmp_path_factory):
    path = tmp_path_factory.mktemp("pipeline") / "small.toml"
    path.write_text(SMALL_STUDY, encoding="utf-8")
    return run_study(path)


def test_result_shapes_and_provenance(result):
    assert result.robotol_version == __version__
    assert result.seed == 5
    assert len(result.sha256) == 64
    assert result.responses == ("position", "orientation")
    assert result.estimators == ("taguchi", "montecarlo", "analytic")
    assert len(result.estimates) == 6 and len(result.analyses) == 6
    for estimate in result.estimates:
        assert estimate.sn.shape == (16, 2)
        assert np.all(np.isfinite(estimate.sn))
    assert result.design.cases == 16 and result.design.outer_array == "L8(2^7)"
    assert result.design.outer_columns == (1, 2, 4, 7)
    assert result.poses.names == ("home", "bent")


def test_evaluation_counts(result):
    counts = result.evaluation_counts()
    assert counts["taguchi"] == 2 * 16 * 8 * 2  # responses x cases x outer runs x poses
    assert counts["montecarlo"] == 2 * 16 * 400 * 2
    assert counts["analytic"] == 2 * 2


def test_aggregates_over_poses(result):
    estimate = result.estimate("position", "taguchi")
    assert np.allclose(estimate.sn_mean, estimate.sn.mean(axis=1))
    assert np.allclose(estimate.sn_worst, estimate.sn.min(axis=1))
    assert np.all(estimate.sn_pooled <= estimate.sn.max(axis=1) + 1e-12)


def test_taguchi_matches_analytic_for_small_tolerances(result):
    # +-t on an orthogonal outer array and first-order propagation with sigma = t agree to first order.
    difference = result.estimate("position", "taguchi").sn - result.estimate("position", "analytic").sn
    assert np.max(np.abs(difference)) < 0.01


def test_analysis_content(result):
    analysis = result.analysis("position")
    assert analysis.estimator == "taguchi"
    sources = [row.source for row in analysis.anova.rows]
    assert sources[:5] == ["L1", "L2", "theta1", "theta2", "theta1xtheta2"]
    assert analysis.improvement.reference == 15
    assert analysis.tightening[0].tightened_count == 1
    assert abs(sum(row.contribution_percent for row in analysis.anova.rows[:-1]) - 100.0) < 1e-9


def test_same_seed_same_numbers(small_study, result):
    again = run_study(small_study)
    for first, second in zip(result.estimates, again.estimates, strict=True):
        assert np.array_equal(first.sn, second.sn)


def test_run_from_config_object(small_study, result):
    config = read_study(small_study).config
    from_config = run_study(config)
    assert from_config.sha256 is None and from_config.origin == "<config>"
    expected = result.estimate("position", "montecarlo").sn
    assert np.array_equal(from_config.estimate("position", "montecarlo").sn, expected)


def test_progress_reaches_the_total(small_study):
    calls = []
    run_study(small_study, progress=lambda done, total: calls.append((done, total)))
    assert calls and calls[-1][0] == calls[-1][1] == 2 * (16 * 8 * 2 + 16 * 400 * 2 + 2)
    assert all(later[0] >= earlier[0] for earlier, later in itertools.pairwise(calls))


def test_json_round_trip(result, tmp_path):
    path = save_results(result, tmp_path / "results.json")
    loaded = load_results(path)
    assert loaded.config == result.config
    for first, second in zip(result.estimates, loaded.estimates, strict=True):
        assert np.array_equal(first.sn, second.sn)
        assert (first.sn_low is None) == (second.sn_low is None)
    for first, second in zip(result.analyses, loaded.analyses, strict=True):
        assert first.anova.rows[:-2] == second.anova.rows[:-2]
        assert first.tightening == second.tightening
        assert np.array_equal(first.response_table.factors[0].sn_means, second.response_table.factors[0].sn_means)


def test_load_results_rejects_other_json(tmp_path):
    path = tmp_path / "other.json"
    path.write_text('{"format": "something else"}', encoding="utf-8")
    with pytest.raises(RobotolError, match="not a robotol study result"):
        load_results(path)


def test_to_frame_is_one_tidy_frame_with_units(result):
    frame = result.to_frame()
    assert list(frame.columns) == [
        "response",
        "estimator",
        "case",
        "L1",
        "L2",
        "theta1",
        "theta2",
        "sn",
        "aggregate",
        "rms_error",
        "unit",
        "rms_reduction",
    ]
    assert len(frame) == 2 * 3 * 16  # responses x estimators x cases
    assert frame.attrs["units"]["L1"] == "cm" and frame.attrs["units"]["theta1"] == "deg"
    assert frame.attrs["units"]["sn"] == "dB" and frame.attrs["units"]["rms_reduction"] == "%"
    rows = frame[(frame.response == "position") & (frame.estimator == "montecarlo")]
    estimate = result.estimate("position", "montecarlo")
    assert np.allclose(rows.sn, estimate.sn_mean)
    assert np.allclose(rows.rms_error, np.sqrt(estimate.mean_square.mean(axis=1)))
    assert set(rows.unit) == {"cm"} and set(frame[frame.response == "orientation"].unit) == {"deg"}
    assert np.allclose(rows.theta1, result.design.tolerances[:, 2])
    analysis = result.analysis("position", "montecarlo")
    assert np.allclose(rows.rms_reduction, analysis.improvement.rms_reduction_percent)


def test_factor_named_like_a_column_keeps_both(tmp_path):
    path = tmp_path / "named.toml"
    path.write_text(SMALL_STUDY.replace('name = "L1"', 'name = "sn"'), encoding="utf-8")
    frame = run_study(path).to_frame()
    assert "sn tolerance" in frame.columns and frame.attrs["units"]["sn tolerance"] == "cm"
    assert frame.attrs["units"]["sn"] == "dB"


def test_report_frames_keep_the_report_tables(result):
    frames = report_frames(result)
    cases = frames["cases"]
    assert list(cases.columns)[:3] == ["case", "L1 tolerance (cm)", "L2 tolerance (cm)"]
    assert "position S/N taguchi (dB)" in cases.columns
    assert len(cases) == 16
    anova = frames["anova_position_taguchi"]
    assert list(anova.columns[:3]) == ["source", "DF", "SS (dB^2)"]
    assert len(frames["sn_per_pose"]) == 6 * 16 * 2


def test_to_frame_without_pandas_says_how_to_install(result, monkeypatch):
    real_import = builtins.__import__

    def no_pandas(name, *arguments, **keywords):
        if name == "pandas" or name.startswith("pandas."):
            raise ImportError("no pandas")
        return real_import(name, *arguments, **keywords)

    monkeypatch.setattr(builtins, "__import__", no_pandas)
    with pytest.raises(RobotolError) as raised:
        result.to_frame()
    # robotol is not on PyPI: the message names pandas itself, and the extra only as installed from a clone.
    message = str(raised.value)
    assert "python -m pip install pandas " in message and "pip install '.[pandas]'" in message
    assert "robotol[pandas]" not in message
