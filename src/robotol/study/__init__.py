"""robotol.study: the study file (TOML, ``schema_version = 1``), the pipeline that runs it, and its typed result.

Public names
------------
run_study(path_or_config, *, progress=None, executor=None) -> StudyResult
    Read, validate, resolve and run a study (its estimators, analyses and ``[optimize]``, whose result is
    ``StudyResult.optimization``); every problem is a one-line ``StudyFileError``.
load_study(path_or_config) -> ResolvedStudy
    Read, validate and resolve (robot, IK targets, designs) without running; what ``robotol validate`` does.
read_study(path) -> StudyFile, study_from_text, study_from_config
    Schema validation only.
StudyConfig
    The validated study (pydantic, frozen); ``StudyConfig.from_mapping(dict)``.
StudyResult, SNEstimate, DeviationSpread, StudyAnalysis, FactorSummary, PoseSummary, DesignSummary
    The typed result (``DeviationSpread``: an estimator's deviations and their second moment);
    ``StudyResult.to_frame()`` gives pandas tables.
save_results(result, path), load_results(path)
    JSON round trip.
result_tables(result) -> tuple[ResultTable, ...]
    The result as tables of raw values with units in the headers.
starter_study(robot_name) -> str
    The commented starter file ``robotol init`` writes.
analyze_measurements(data, *, array, factors, ...) -> MeasuredAnalysis
    The Taguchi analysis of measured data (what ``robotol analyze`` runs).
"""

from __future__ import annotations

from robotol._lazy import lazy_attributes

# Names are resolved on first use (as in ``robotol``): ``robotol validate`` and ``robotol run`` can refuse a
# missing study file through ``robotol.study.reading`` before pydantic, numpy and the stages are imported.
_PUBLIC = {
    "StudyFile": "robotol.study.loader",
    "read_study": "robotol.study.loader",
    "study_from_config": "robotol.study.loader",
    "study_from_text": "robotol.study.loader",
    "MeasuredAnalysis": "robotol.study.measured",
    "analyze_measurements": "robotol.study.measured",
    "load_study": "robotol.study.pipeline",
    "planned_evaluations": "robotol.study.pipeline",
    "run_study": "robotol.study.pipeline",
    "ResolvedStudy": "robotol.study.resolve",
    "DesignSummary": "robotol.study.result",
    "DeviationSpread": "robotol.study.result",
    "FactorSummary": "robotol.study.result",
    "PoseSummary": "robotol.study.result",
    "SNEstimate": "robotol.study.result",
    "StudyAnalysis": "robotol.study.result",
    "StudyResult": "robotol.study.result",
    "load_results": "robotol.study.result",
    "result_from_json_data": "robotol.study.result",
    "result_to_json_data": "robotol.study.result",
    "save_results": "robotol.study.result",
    "SCHEMA_VERSION": "robotol.study.schema",
    "StudyConfig": "robotol.study.schema",
    "starter_study": "robotol.study.starter",
    "Column": "robotol.study.tables",
    "ResultTable": "robotol.study.tables",
    "result_tables": "robotol.study.tables",
}

__all__ = sorted(_PUBLIC)


__getattr__, __dir__ = lazy_attributes(globals(), _PUBLIC)
