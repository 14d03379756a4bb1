"""The two interactions keys: ``[design.inner] interactions`` shapes the design, ``[analysis] interactions`` only the
ANOVA; an analysis interaction that the design aliases is refused at validation, naming its own key."""

import importlib
from pathlib import Path

import pytest

from robotol.errors import StudyFileError
from robotol.study import load_study, study_from_text
from study_samples import ORTHOGONAL_STUDY

BASE = ORTHOGONAL_STUDY + "{design}\n[estimators.taguchi]\n[analysis]\n{analysis}\n"


def _load(design: str, analysis: str):
    return load_study(
        study_from_text(BASE.format(design=design, analysis=analysis), origin="alias.toml", base_directory=Path("."))
    )


def test_analysis_interaction_aliased_by_the_design_is_refused_at_its_key():
    # L8 columns 1, 2, 3: column 3 is the interaction of columns 1 and 2, so a1 x a2 is theta1.
    with pytest.raises(StudyFileError) as raised:
        _load("columns = [1, 2, 3, 4]", 'interactions = [["a1", "a2"]]')
    message = str(raised.value)
    text = BASE.format(design="columns = [1, 2, 3, 4]", analysis='interactions = [["a1", "a2"]]')
    line = text.splitlines().index('interactions = [["a1", "a2"]]') + 1
    assert message.startswith(f'alias.toml:{line}: analysis.interactions[1]: got ["a1", "a2"]; ')
    assert "terms theta1 and a1xa2 are aliased" in message
    assert "list it in design.inner.interactions" in message
    assert "\n" not in message


def test_second_analysis_interaction_aliased_with_the_first_is_named():
    # Columns 1, 2, 4, 7: a1 x theta2 (1 x 7 = 6) and a2 x theta1 (2 x 4 = 6) share column 6.
    with pytest.raises(StudyFileError, match=r"analysis\.interactions\[2\]: got \[\"a2\", \"theta1\"\]"):
        _load("columns = [1, 2, 4, 7]", 'interactions = [["a1", "theta2"], ["a2", "theta1"]]')


def test_analysis_interaction_on_a_free_column_is_fitted():
    resolved = _load("columns = [1, 2, 4, 7]", 'interactions = [["a1", "a2"]]')
    assert resolved.analysis_plan("position").interactions == (("a1", "a2"),)


def test_design_interaction_keeps_its_columns_free_and_is_fitted():
    resolved = _load('interactions = [["a1", "a2"]]', "")
    assert resolved.analysis_plan("position").interactions == (("a1", "a2"),)
    columns = resolved.inner.one_based_columns
    # The interaction column of a1 and a2 (1-based, in L8: the XOR of the column indices) holds no factor.
    assert ((columns[0]) ^ (columns[1])) not in columns


def test_validation_builds_the_anova_model_and_fits_no_data(monkeypatch):
    # Loading checks the analysis on the ANOVA model of the design alone: fitting any values would fail here.
    # The module, not the function robotol.analysis re-exports under the same name.
    anova_module = importlib.import_module("robotol.analysis.anova")

    def _no_fit(*arguments, **keywords):
        raise AssertionError("validation fitted an ANOVA to values")

    monkeypatch.setattr(anova_module, "_fit", _no_fit)
    resolved = _load("columns = [1, 2, 4, 7]", 'interactions = [["a1", "a2"]]\npool = ["a1xa2", "theta2"]')
    assert resolved.analysis_plan("position").interactions == (("a1", "a2"),)
    with pytest.raises(StudyFileError, match=r"analysis\.pool\[1\]: cannot pool 'a1xtheta1': not a model term"):
        _load("columns = [1, 2, 4, 7]", 'pool = ["a1xtheta1"]')
    with pytest.raises(StudyFileError, match="terms theta1 and a1xa2 are aliased"):
        _load("columns = [1, 2, 3, 4]", 'interactions = [["a1", "a2"]]')
