"""Which deviation distribution applies: one rule for the estimators, [optimize] and ISO 9283."""

import contextlib
import io
import json
from pathlib import Path

import numpy as np
import pytest

from robotol.cli import main
from robotol.study import run_study, study_from_text
from robotol.study.distribution import deviation_distribution, first_order_distribution

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "two_link_optimize.toml"

ESTIMATORS = """[estimators.taguchi]
[estimators.montecarlo]
samples = 10000
distribution = "normal"
k = 1.0
"""


def _config(estimators: str):
    text = EXAMPLE.read_text(encoding="utf-8")
    assert ESTIMATORS in text
    return study_from_text(text.replace(ESTIMATORS, estimators), origin="test.toml", base_directory=Path()).config


@pytest.mark.parametrize(
    ("estimators", "own", "expected"),
    [
        ("[estimators.taguchi]\n", None, ("normal", 1.0)),
        ('[estimators.montecarlo]\ndistribution = "uniform"\nk = 2.0\n', None, ("uniform", 2.0)),
        # An own key wins; a key it does not give comes from [estimators.montecarlo].
        (
            '[estimators.montecarlo]\ndistribution = "uniform"\nk = 2.0\n[estimators.analytic]\nk = 3.0\n',
            "analytic",
            ("uniform", 3.0),
        ),
        (
            '[estimators.montecarlo]\nk = 2.0\n[estimators.analytic]\ndistribution = "truncated-normal"\n',
            "analytic",
            ("truncated-normal", 2.0),
        ),
        ('[estimators.analytic]\ndistribution = "uniform"\n', "analytic", ("uniform", 1.0)),
        ("[estimators.analytic]\n", "analytic", ("normal", 1.0)),
    ],
)
def test_the_rule(estimators, own, expected):
    config = _config(estimators)
    section = None if own is None else getattr(config.estimators, own)
    found = deviation_distribution(config, section)
    assert (found.distribution, found.k) == expected
    if own == "analytic":
        assert first_order_distribution(config) == found


BOTH = """[estimators.taguchi]
[estimators.montecarlo]
samples = 200
distribution = "uniform"
[estimators.analytic]
distribution = "normal"
k = 3.0
"""


def test_run_and_optimize_report_the_same_distribution(tmp_path):
    text = EXAMPLE.read_text(encoding="utf-8").replace(ESTIMATORS, BOTH)
    text = text.replace("samples = 200000", "samples = 2000").replace("samples = 4096", "samples = 128")
    path = tmp_path / "both.toml"
    path.write_text(text, encoding="utf-8")
    result = run_study(path)
    analytic = result.estimate("position", "analytic")
    assert (analytic.spread.kind, analytic.spread.k) == ("normal", 3.0)
    assert result.estimate("position", "montecarlo").spread.kind == "uniform"
    stream = io.StringIO()
    with contextlib.redirect_stdout(stream):
        assert main(["optimize", str(path), "--format", "json"]) == 0
    confirmation = json.loads(stream.getvalue())["confirmed_by_montecarlo"]
    assert (confirmation["distribution"], confirmation["k"]) == ("normal", 3.0)
    optimization = result.optimization
    assert (optimization.settings.distribution, optimization.settings.k) == ("normal", 3.0)
    # The allocation's first-order model is the analytic estimator's computation: the same mean square per case.
    tolerances = np.array(
        [
            [np.radians(value) if factor.unit == "deg" else value for factor, value in zip(result.factors, row)]
            for row in result.design.tolerances
        ]
    )
    model = np.array([optimization.model.mean_square(row) for row in tolerances])
    np.testing.assert_allclose(model, analytic.mean_square, rtol=1e-9)
