"""The run plan: the memory budget reaches every estimator, and validate reports the cost of a long run."""

import json

import pytest

from robotol.cli import main
from robotol.evaluate.budget import DEFAULT_MEMORY_BYTES
from robotol.study import load_study, run_study
from robotol.study import pipeline as pipeline_module
from robotol.study.planning import ESTIMATE_ABOVE, plan_run


def _study(tmp_path, small_study_text, extra=""):
    path = tmp_path / "study.toml"
    path.write_text(small_study_text + extra, encoding="utf-8")
    return path


def test_memory_budget_reaches_every_estimator(tmp_path, small_study_text, monkeypatch):
    seen = {}

    def recording(name, function):
        def wrapper(*arguments, **options):
            seen.setdefault(name, set()).add(options.get("memory_bytes"))
            return function(*arguments, **options)

        return wrapper

    for name in ("taguchi_estimate", "montecarlo_estimate"):
        monkeypatch.setattr(pipeline_module, name, recording(name, getattr(pipeline_module, name)))
    run_study(_study(tmp_path, small_study_text, "\n[run]\nmemory_mib = 3\n"))
    assert seen == {"taguchi_estimate": {3 * 2**20}, "montecarlo_estimate": {3 * 2**20}}


def test_budget_defaults_to_the_estimators_own(tmp_path, small_study_text):
    plan = plan_run(load_study(_study(tmp_path, small_study_text)))
    assert plan.memory_bytes == DEFAULT_MEMORY_BYTES
    assert plan.seconds is None and plan.evaluations < ESTIMATE_ABOVE


def test_calibrated_estimate(tmp_path, small_study_text):
    plan = plan_run(load_study(_study(tmp_path, small_study_text)), estimate_time=True)
    assert plan.rate > 0 and plan.seconds == pytest.approx(plan.evaluations / plan.rate)
    assert plan.calibration_evaluations > 0 and "calibrated on this machine" in plan.basis


def test_validate_reports_the_run_time_of_a_long_study(tmp_path, small_study_text, capsys):
    long_study = small_study_text.replace("samples = 400", "samples = 100000000")
    path = _study(tmp_path, long_study, "\n[run]\nmemory_mib = 16\n")
    assert main(["validate", str(path)]) == 0
    line = capsys.readouterr().out.strip()
    assert "memory budget 16 MiB" in line and "estimated run time" in line and "calibrated on this machine" in line
    assert main(["validate", str(path), "--format", "json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["planned_evaluations"] > ESTIMATE_ABOVE and summary["estimated_seconds"] > 0
    assert summary["memory_budget_bytes"] == 16 * 2**20


def test_memory_budget_below_one_mib_is_refused(tmp_path, small_study_text, capsys):
    assert main(["validate", str(_study(tmp_path, small_study_text, "\n[run]\nmemory_mib = 0\n"))]) == 2
    assert "run.memory_mib" in capsys.readouterr().err
