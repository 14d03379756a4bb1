"""The report of a study with a [spec]: the yield column, the spec table, the figures and the findings sentence."""

import json
import re

import pytest

from robotol.cli import main
from robotol.errors import RobotolError
from robotol.report.figures import spec_distribution_figure, yield_figure
from robotol.study import run_study, study_from_text

STUDY = """\
schema_version = 1
[study]
name = "spec-report"
[robot]
builtin = "planar2"
[[poses]]
name = "home"
joints_deg = [0.0, 0.0]
[[poses]]
name = "bent"
joints_deg = [30.0, 60.0]
[[factors]]
parameter = "a1"
tolerances = [0.01, 0.02]
[[factors]]
parameter = "theta1"
tolerances_deg = [0.01, 0.03]
[[factors]]
parameter = "theta2"
tolerances_deg = [0.01, 0.03]
[estimators.taguchi]
[estimators.montecarlo]
samples = 4000
seed = 3
[estimators.analytic]
[spec]
position = { max = 0.5, unit = "mm" }
"""


def test_run_reports_the_yield(tmp_path, capsys):
    path = tmp_path / "study.toml"
    path.write_text(STUDY, encoding="utf-8")
    out = tmp_path / "out"
    assert main(["run", str(path), "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    sentence = re.search(
        r"best case.*?: case (\d+): ([\d.]+) % of robots within 0.5 mm at every pose, 95 % interval "
        r"\[([\d.]+), ([\d.]+)\] %",
        printed,
    )
    assert sentence is not None, printed
    data = json.loads((out / "results.json").read_text(encoding="utf-8"))
    cases = data["spec"]["position"]["cases"]
    best = max(cases, key=lambda case: case["yield"])
    assert int(sentence.group(1)) == best["case"]
    assert float(sentence.group(2)) == round(100 * best["yield"], 1) or best["yield"] > 0.999
    assert float(sentence.group(3)) <= float(sentence.group(2)) <= float(sentence.group(4))
    header = (out / "cases.csv").read_text(encoding="utf-8").splitlines()[0]
    assert "position yield (%)" in header
    rows = (out / "spec_position.csv").read_text(encoding="utf-8").splitlines()
    assert len(rows) == 1 + 8 and rows[0].startswith("case,yield (%),yield low (95%) (%)")
    figures = {item.name for item in (out / "figures").iterdir()}
    assert {"yield_position.png", "spec_distribution_position.png"} <= figures
    report = (out / "report.md").read_text(encoding="utf-8")
    assert "## Against the spec" in report and "figures/spec_distribution_position.png" in report
    assert "Cpu = (limit - mean) / (3 sigma)" in report


@pytest.mark.parametrize("draw", [yield_figure, spec_distribution_figure])
def test_a_yield_figure_without_a_limit_says_so(draw):
    without_spec = STUDY.split("[spec]")[0].replace("samples = 4000", "samples = 200")
    result = run_study(study_from_text(without_spec, origin="study.toml", base_directory="."))
    with pytest.raises(RobotolError, match="study 'spec-report' has no spec limit on the position error"):
        draw(result, "position")
