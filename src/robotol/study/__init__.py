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
    ``StudyResult.to_frame()`` gives one tidy pandas frame (docs/python-api.md); the report's tables are
    :func:`robotol.report.study_tables`.
save_results(result, path), load_results(path)
    JSON round trip.
analyze_measurements(data, *, array, factors, ...) -> MeasuredAnalysis
    The Taguchi analysis of measured data (what ``robotol analyze`` runs).
"""

from __future__ import annotations

from robotol._lazy import lazy_attributes

# Names are resolved on first use (as in ``robotol``): ``robotol validate`` and ``robotol run`` can refuse a
# missing study file through ``robotol.study.config.reading`` before pydantic, numpy and the stages are imported.
_PUBLIC = {
    "StudyFile": "robotol.study.config.loader",
    "read_study": "robotol.study.config.loader",
    "study_from_config": "robotol.study.config.loader",
    "study_from_text": "robotol.study.config.loader",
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
    "load_results": "robotol.study.codec",
    "result_from_json_data": "robotol.study.codec",
    "result_to_json_data": "robotol.study.codec",
    "save_results": "robotol.study.codec",
    "SCHEMA_VERSION": "robotol.study.config.schema",
    "StudyConfig": "robotol.study.config.schema",
}

__all__ = sorted(_PUBLIC)


__getattr__, __dir__ = lazy_attributes(globals(), _PUBLIC)
