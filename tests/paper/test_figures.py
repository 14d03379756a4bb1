"""The reproduction's figures: every label inside the canvas, every legend outside the data, units on every axis,
and Table 4's lower panel with both differences (robotol's correct S/N and the as-published recomputation)."""

import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg

from robotol.paper.figures import paper_figures, paper_matplotlib_figures
from robotol.paper.reproduce import reproduce_paper


@pytest.fixture(scope="module")
def comparison():
    return reproduce_paper()


@pytest.fixture(scope="module")
def drawn(comparison):
    """{name: (caption, matplotlib figure, renderer)} with every figure drawn once."""
    figures = {}
    for name, caption, figure in paper_matplotlib_figures(comparison):
        canvas = FigureCanvasAgg(figure)
        canvas.draw()
        figures[name] = (caption, figure, canvas.get_renderer())
    return figures


def test_every_figure_of_the_report_is_drawn(drawn, comparison):
    assert list(drawn) == ["table1", "table3", "table4", "anova", "table3_residual", "three_sigma"]
    rendered = paper_figures(comparison)
    assert [figure.name for figure in rendered] == list(drawn)
    assert all(figure.png.startswith(b"\x89PNG") for figure in rendered)


@pytest.mark.parametrize("name", ["table1", "table3", "table4", "anova", "table3_residual", "three_sigma"])
def test_nothing_is_clipped_at_the_canvas_edge(drawn, name):
    _, figure, renderer = drawn[name]
    canvas = figure.bbox
    # Every artist, the axis labels and legends included, lies within the saved canvas (pixels, 1 px slack).
    tight = figure.get_tightbbox(renderer).transformed(figure.dpi_scale_trans)
    assert tight.x0 >= canvas.x0 - 1 and tight.y0 >= canvas.y0 - 1, (name, tight, canvas)
    assert tight.x1 <= canvas.x1 + 1 and tight.y1 <= canvas.y1 + 1, (name, tight, canvas)
    for axis in figure.axes:
        for label in (axis.xaxis.label, axis.yaxis.label, axis.title):
            if label.get_text() and label.get_visible():
                box = label.get_window_extent(renderer)
                assert box.x0 >= canvas.x0 and box.x1 <= canvas.x1, (name, label.get_text())
                assert box.y0 >= canvas.y0 and box.y1 <= canvas.y1, (name, label.get_text())


@pytest.mark.parametrize("name", ["table1", "table3", "table4", "anova", "table3_residual", "three_sigma"])
def test_legends_cover_no_axes(drawn, name):
    _, figure, renderer = drawn[name]
    legends = [axis.get_legend() for axis in figure.axes if axis.get_legend()] + list(figure.legends)
    assert legends, name
    for legend in legends:
        box = legend.get_window_extent(renderer)
        for axis in figure.axes:
            assert not box.overlaps(axis.get_window_extent(renderer)), (name, axis.get_title())


@pytest.mark.parametrize("name", ["table1", "table3", "table4", "anova", "table3_residual", "three_sigma"])
def test_every_axis_is_labelled_with_its_unit(drawn, name):
    _, figure, _ = drawn[name]
    for axis in figure.axes:
        assert "(dB" in axis.get_ylabel(), (name, axis.get_ylabel())
        if axis.get_xlabel():
            assert axis.get_xlabel() == "case"
    # Only the lowest panel of a stacked figure needs the x label.
    assert any(axis.get_xlabel() for axis in figure.axes) or name == "anova"


@pytest.mark.parametrize("name", ["table1", "table3", "table4"])
def test_case_figures_show_both_differences_against_the_print(drawn, comparison, name):
    _, figure, _ = drawn[name]
    lower = figure.axes[1]
    labels = [line.get_label() for line in lower.get_lines() if not line.get_label().startswith("_")]
    assert any(label.startswith("Taguchi: robotol") and label.endswith("paper Taguchi") for label in labels)
    assert any(label.startswith("Monte Carlo: robotol") and label.endswith("paper Monte Carlo") for label in labels)
    table = comparison.case_tables[name.removeprefix("table")]
    series = {line.get_label(): line.get_ydata() for line in lower.get_lines()}
    taguchi = next(values for label, values in series.items() if label.startswith("Taguchi: robotol"))
    assert list(taguchi) == pytest.approx(list(table.taguchi_difference))
    if name == "table4":
        # Both: robotol's correct S/N minus the print (up to 9 dB) and the as-published recomputation minus it.
        assert any("correct" in label for label in labels)
        published = series["as-published\n- paper Taguchi"]
        assert max(abs(published)) < 1e-3 and max(abs(taguchi)) > 5.0
    else:
        assert not any("as-published" in label for label in labels)


def test_figures_drawn_on_two_cores_are_the_figures_drawn_here(comparison):
    import argparse

    from robotol.cli import _paper_drawing as paper_command
    from robotol.cli._engine import machine_cores

    here = paper_figures(comparison)
    with paper_command.drawing_process(argparse.Namespace(workers=None, scheduler=None)) as drawing:
        assert (drawing is None) == (machine_cores() < 2)
        drawn = paper_command.drawn_figures(drawing, comparison)
    assert [figure.name for figure in drawn] == [figure.name for figure in here]
    assert all(a == b for a, b in zip(drawn, here, strict=True))
    for options in (argparse.Namespace(workers=1, scheduler=None), argparse.Namespace(scheduler="tcp://x:1")):
        with paper_command.drawing_process(options) as drawing:
            assert drawing is None


def test_a_drawing_process_that_died_leaves_the_figures_to_this_process(comparison):
    import argparse
    import os

    from robotol.cli import _paper_drawing as paper_command

    with paper_command.drawing_process(argparse.Namespace(workers=None, scheduler=None)) as drawing:
        if drawing is None:
            pytest.skip("one core: the figures are drawn in this process anyway")
        drawing.submit(os._exit, 1)  # the drawing process dies
        drawn = paper_command.drawn_figures(drawing, comparison)
    assert all(a == b for a, b in zip(drawn, paper_figures(comparison), strict=True))
