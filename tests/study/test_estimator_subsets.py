"""Every non-empty subset of the three estimators runs end to end, on a full factorial and on an orthogonal array.

On an orthogonal inner array the tightening choices are evaluated directly and screened analytically, whether or not
the study has ``[estimators.analytic]``; a study without it must still run and report.
"""

import itertools
import json
import tomllib

import pytest

from robotol.cli import main
from robotol.study import StudyConfig, run_study
from study_samples import ORTHOGONAL_STUDY

ESTIMATORS = ("taguchi", "montecarlo", "analytic")
SUBSETS = [subset for size in (1, 2, 3) for subset in itertools.combinations(ESTIMATORS, size)]
SECTIONS = {
    "taguchi": "[estimators.taguchi]\n",
    "montecarlo": "[estimators.montecarlo]\nsamples = 100\nseed = 4\n",
    "analytic": "[estimators.analytic]\n",
}
DESIGNS = {"full-factorial": 16, "L8": 8}


def _study(subset: tuple[str, ...], inner: str) -> str:
    estimators = "".join(SECTIONS[name] for name in subset)
    assert 'array = "L8"' in ORTHOGONAL_STUDY
    return (
        ORTHOGONAL_STUDY.replace('array = "L8"', f'array = "{inner}"')
        + f"""\
[responses]
measure = "position"
{estimators}
[analysis]
estimator = "{subset[0]}"
reference_case = {DESIGNS[inner]}
"""
    )


@pytest.mark.parametrize("inner", list(DESIGNS))
@pytest.mark.parametrize("subset", SUBSETS, ids="+".join)
def test_every_estimator_subset_runs(subset, inner, tmp_path, capsys):
    text = _study(subset, inner)
    result = run_study(StudyConfig.from_mapping(tomllib.loads(text)))
    analysis = result.analysis("position")
    assert [choice.tightened_count for choice in analysis.tightening] == [1, 2, 3, 4]
    assert analysis.tightening_basis.method == ("design" if inner == "full-factorial" else "exhaustive")

    path = tmp_path / "study.toml"
    path.write_text(text, encoding="utf-8")
    assert main(["run", str(path), "--out", str(tmp_path / "out")]) == 0
    captured = capsys.readouterr()
    assert "Traceback" not in captured.err
    saved = json.loads((tmp_path / "out" / "results.json").read_text(encoding="utf-8"))
    assert sorted(item["estimator"] for item in saved["estimates"]) == sorted(subset)
