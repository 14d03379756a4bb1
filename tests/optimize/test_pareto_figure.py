"""The Pareto figure: drawn from an optimisation result, PNG bytes, the chosen design marked."""

from pathlib import Path

import numpy as np
from matplotlib.figure import Figure as MatplotlibFigure

from robotol.report.pareto import pareto_figure, plot_pareto
from robotol.study.optimization import optimize_study

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "two_link_optimize.toml"


def test_pareto_figure(tmp_path):
    text = EXAMPLE.read_text(encoding="utf-8").replace("samples = 200000", "samples = 1000")
    path = tmp_path / "study.toml"
    path.write_text(text.replace("samples = 4096", "samples = 64"), encoding="utf-8")
    result = optimize_study(path)
    figure = MatplotlibFigure()
    ax = figure.add_subplot(1, 1, 1)
    plot_pareto(result, ax)
    front_line = ax.get_lines()[0]
    np.testing.assert_allclose(front_line.get_xdata(), result.allocation.pareto.cost)
    chosen = ax.get_lines()[2]
    assert chosen.get_xdata()[0] == result.allocation.cost
    assert "dB" in ax.get_ylabel()
    rendered = pareto_figure(result)
    assert rendered.name == "pareto" and rendered.png.startswith(b"\x89PNG")
