"""A user's report states improvements as RMS-error reductions; the paper's ratio of dB values only on request."""

import pytest

from robotol.errors import StudyFileError
from robotol.report import findings, result_tables, study_document
from robotol.report.document import render_markdown
from robotol.study import run_study, study_from_text
from study_samples import TWO_FACTOR_STUDY

STUDY = TWO_FACTOR_STUDY + "[analysis]\n{improvement}\n"


def _result(improvement_line: str):
    text = STUDY.format(improvement=improvement_line)
    return run_study(study_from_text(text, origin="study.toml", base_directory=".").config)


def _columns(result) -> set[str]:
    return {
        column.name
        for table in result_tables(result)
        if table.name.startswith(("improvements", "tightening"))
        for column in table.columns
    }


@pytest.mark.parametrize("line", ["", 'improvement = "rms"'])
def test_the_default_shows_only_the_rms_error_reduction(line):
    result = _result(line)
    assert result.config.analysis.improvement == "rms"
    assert "RMS error reduction" in _columns(result) and "paper improvement" not in _columns(result)
    text = "\n".join(findings(result)) + render_markdown(study_document(result))
    assert "% lower" in text
    assert "paper's measure" not in text and "paper improvement" not in text and "ratio of dB" not in text


def test_db_ratio_adds_the_papers_percentage():
    result = _result('improvement = "db_ratio"')
    assert {"RMS error reduction", "paper improvement"} <= _columns(result)
    assert any("paper's measure" in line for line in findings(result))
    assert "Paper improvement = (S/N - S/N_ref) / S/N_ref x 100" in render_markdown(study_document(result))


def test_an_unknown_measure_is_refused_with_the_choices():
    with pytest.raises(StudyFileError, match=r"analysis\.improvement.*'rms'.*'db_ratio'"):
        study_from_text(STUDY.format(improvement='improvement = "percent"'), origin="study.toml", base_directory=".")
