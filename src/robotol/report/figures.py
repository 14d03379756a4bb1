"""The report's figures, drawn with matplotlib's Agg canvas (no pyplot, no global backend state) to PNG bytes.

Public names: ``Figure`` (name, title, png), ``png_bytes(figure)``, ``sn_per_case_figure``,
``main_effects_figure``, ``anova_contributions_figure``, ``sn_per_pose_figure``, ``yield_figure``,
``spec_distribution_figure``, ``study_figures(result)``, ``warm_up_drawing()``.
"""

from __future__ import annotations

import io
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from robotol.errors import RobotolError
from robotol.study.result import StudyAnalysis, StudyResult

if TYPE_CHECKING:
    from matplotlib.figure import Figure as MatplotlibFigure

    from robotol.study.spec_result import SpecResponse

_COLOURS = {"taguchi": "#1f77b4", "montecarlo": "#d62728", "analytic": "#2ca02c"}
_MARKERS = {"taguchi": "o", "montecarlo": "s", "analytic": "^"}
_LABELS = {"taguchi": "Taguchi (outer array)", "montecarlo": "Monte Carlo", "analytic": "analytic (first order)"}
DPI = 110


@dataclass(frozen=True)
class Figure:
    """A rendered figure: file-safe ``name`` (``<name>.png``), ``title`` (alt text and caption), ``png`` bytes."""

    name: str
    title: str
    png: bytes


def new_figure(**options: Any) -> MatplotlibFigure:
    """A matplotlib figure (``matplotlib.figure.Figure(**options)``) for :func:`png_bytes` to render.

    matplotlib is imported on the first figure, not with this module: it takes about half a second.
    """
    from matplotlib.figure import Figure as MatplotlibFigure

    return MatplotlibFigure(**options)


def png_bytes(figure: MatplotlibFigure) -> bytes:
    """Render a matplotlib figure to PNG bytes (no timestamp metadata, so equal figures give equal bytes).

    zlib level 3 instead of Pillow's default 6: the report's figures (flat colour, thin lines) encode in a
    quarter less time for about 7 % more bytes.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    FigureCanvasAgg(figure)
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=DPI, metadata={"Software": None}, pil_kwargs={"compress_level": 3})
    return buffer.getvalue()


def warm_up_drawing() -> None:
    """Render one small figure with a line, markers, a legend and titles, and throw it away.

    The first figure a process draws also loads the font, the glyph caches and the PNG encoder (about 20 ms);
    a process that will draw later can pay that while it waits.
    """
    figure = new_figure(figsize=(2.0, 1.5))
    axes = figure.subplots()
    axes.plot([0.0, 1.0], [0.0, 1.0], "o-", label="warm-up")
    axes.legend()
    axes.grid(alpha=0.3)
    axes.set_title("warm-up")
    figure.suptitle("warm-up")
    png_bytes(figure)


def sn_per_case_figure(result: StudyResult, response: str) -> Figure:
    """S/N of every case by every estimator (Monte Carlo with its confidence interval)."""
    aggregate = result.analysis_settings(response).aggregate
    figure = new_figure(figsize=(max(6.0, 0.28 * result.design.cases + 3.0), 3.8))
    axes = figure.add_subplot()
    cases = np.arange(1, result.design.cases + 1)
    estimates = [item for item in result.estimates if item.response == response]
    width = 0.22
    for offset, estimate in enumerate(estimates):
        shift = (offset - (len(estimates) - 1) / 2) * width
        values = estimate.aggregate(aggregate)
        axes.plot(
            cases + shift,
            values,
            linestyle="none",
            marker=_MARKERS.get(estimate.estimator, "o"),
            color=_COLOURS.get(estimate.estimator),
            label=_LABELS.get(estimate.estimator, estimate.estimator),
        )
        if estimate.sn_low is not None and estimate.sn_high is not None and result.poses.joints.shape[0] == 1:
            low, high = estimate.sn_low[:, 0], estimate.sn_high[:, 0]
            axes.errorbar(
                cases + shift,
                values,
                yerr=np.vstack([values - low, high - values]),
                fmt="none",
                ecolor=_COLOURS.get(estimate.estimator),
                capsize=2,
            )
    axes.set_xlabel("case")
    axes.set_ylabel(f"{response} S/N (dB)")
    axes.set_xticks(cases if cases.size <= 40 else cases[:: math.ceil(cases.size / 40)])
    axes.grid(True, alpha=0.3)
    axes.legend(fontsize="small")
    several = result.poses.joints.shape[0] > 1
    suffix = f", {aggregate} over {result.poses.joints.shape[0]} poses" if several else ""
    title = f"{response.capitalize()} S/N per case and estimator{suffix}"
    axes.set_title(title, fontsize="medium")
    figure.tight_layout()
    return Figure(f"sn_per_case_{response}", title, png_bytes(figure))


def main_effects_figure(analysis: StudyAnalysis, result: StudyResult) -> Figure:
    """Mean S/N at each level of each factor (the response table as a plot)."""
    lines = analysis.response_table.factors
    count = len(lines)
    columns = min(count, 5)
    rows = math.ceil(count / columns)
    figure = new_figure(figsize=(2.3 * columns + 0.6, 2.5 * rows + 0.4))
    axes_grid = figure.subplots(rows, columns, squeeze=False, sharey=True)
    units = {factor.name: factor.unit for factor in result.factors}
    tolerances = {factor.name: factor.tolerances for factor in result.factors}
    for index, line in enumerate(lines):
        axes = axes_grid[index // columns][index % columns]
        levels = np.arange(1, line.sn_means.shape[0] + 1)
        axes.plot(levels, line.sn_means, marker="o", color=_COLOURS.get(analysis.estimator, "#333333"))
        axes.axhline(analysis.response_table.grand_mean_sn, color="#999999", linewidth=0.8, linestyle="--")
        axes.set_xticks(levels)
        axes.set_xticklabels([f"{value:g}" for value in tolerances[line.factor]], fontsize="small")
        axes.set_xlabel(f"{line.factor} ({units[line.factor]})", fontsize="small")
        axes.set_title(f"rank {line.rank}", fontsize="small")
        axes.grid(True, alpha=0.3)
        if index % columns == 0:
            axes.set_ylabel("mean S/N (dB)")
    for index in range(count, rows * columns):
        axes_grid[index // columns][index % columns].set_visible(False)
    title = f"Main effects on the {analysis.response} S/N ({analysis.estimator})"
    figure.suptitle(title, fontsize="medium")
    figure.tight_layout()
    return Figure(f"main_effects_{analysis.response}_{analysis.estimator}", title, png_bytes(figure))


def anova_contributions_figure(analysis: StudyAnalysis) -> Figure:
    """Percent contribution of each unpooled term and of the error."""
    rows = [row for row in analysis.anova.rows if row.kind != "total" and not row.pooled]
    names = [row.source for row in rows]
    values = np.array([row.contribution_percent for row in rows], dtype=float)
    values = np.where(np.isfinite(values), values, 0.0)
    figure = new_figure(figsize=(6.0, 0.35 * len(rows) + 1.4))
    axes = figure.add_subplot()
    positions = np.arange(len(rows))[::-1]
    colours = ["#bbbbbb" if row.kind == "error" else _COLOURS.get(analysis.estimator, "#333333") for row in rows]
    axes.barh(positions, values, color=colours)
    axes.set_yticks(positions)
    axes.set_yticklabels(names)
    axes.set_xlabel("contribution (%)")
    axes.grid(True, axis="x", alpha=0.3)
    for position, value in zip(positions, values, strict=True):
        axes.text(value, position, f" {value:.1f}", va="center", fontsize="small")
    title = f"ANOVA: contributions to the {analysis.response} S/N ({analysis.estimator})"
    axes.set_title(title, fontsize="medium")
    figure.tight_layout()
    return Figure(f"anova_{analysis.response}_{analysis.estimator}", title, png_bytes(figure))


def sn_per_pose_figure(result: StudyResult, response: str, estimator: str) -> Figure:
    """A heat map of the S/N of every case (rows) at every pose (columns)."""
    estimate = result.estimate(response, estimator)
    cases, poses = estimate.sn.shape
    figure = new_figure(figsize=(min(12.0, 0.55 * poses + 3.0), min(10.0, 0.25 * cases + 1.8)))
    axes = figure.add_subplot()
    image = axes.imshow(estimate.sn, aspect="auto", cmap="viridis", interpolation="nearest")
    colour_bar = figure.colorbar(image, ax=axes)
    colour_bar.set_label(f"{response} S/N (dB)")
    # At most about 40 pose labels: a workspace study's thousands of names would overprint (and slow the drawing).
    pose_step = max(1, math.ceil(poses / 40))
    axes.set_xticks(np.arange(0, poses, pose_step))
    axes.set_xticklabels(result.poses.names[::pose_step], rotation=60, ha="right", fontsize="small")
    step = max(1, math.ceil(cases / 32))
    axes.set_yticks(np.arange(0, cases, step))
    axes.set_yticklabels([str(case + 1) for case in range(0, cases, step)], fontsize="small")
    axes.set_ylabel("case")
    title = f"{response.capitalize()} S/N per case and pose ({estimator})"
    axes.set_title(title, fontsize="medium")
    figure.tight_layout()
    return Figure(f"sn_per_pose_{response}_{estimator}", title, png_bytes(figure))


MAX_DISTRIBUTION_PANELS = 64
"""Cases drawn one panel each in the distribution figure; beyond it the figure overlays the CDFs."""


def _spec_response(result: StudyResult, response: str) -> SpecResponse:
    """The spec result of ``response``; RobotolError when the study set no limit on it."""
    spec = None if result.spec is None else result.spec.response(response)
    if spec is None:
        raise RobotolError(
            f"study {result.config.study.name!r} has no spec limit on the {response} error: no yield to draw"
        )
    return spec


def spec_distribution_figure(result: StudyResult, response: str) -> Figure:
    """Per case: the histogram and CDF of the worst spec pose's error per robot, with the limit drawn."""
    spec = _spec_response(result, response)
    edges = np.asarray(spec.histogram_edges)
    cases = spec.cases
    title = f"{response.capitalize()} error at the worst spec pose per robot, against {spec.limit:g} {spec.unit}"
    if len(cases) > MAX_DISTRIBUTION_PANELS or edges.size < 2:
        figure = new_figure(figsize=(7.0, 4.0))
        axes = figure.add_subplot()
        for case in cases:
            axes.step(edges, 100.0 * case.worst_pose_cdf, where="post", linewidth=0.8, alpha=0.6)
        axes.axvline(spec.limit, color="#d62728", linewidth=1.2, label=f"limit {spec.limit:g} {spec.unit}")
        axes.set_xscale("log")
        axes.set_xlabel(f"worst-pose {response} error ({spec.unit})")
        axes.set_ylabel("robots at or below (%)")
        axes.legend(fontsize="small")
        axes.grid(True, alpha=0.3)
        axes.set_title(title + f" ({len(cases)} cases)", fontsize="medium")
    else:
        columns = min(len(cases), 4)
        rows = math.ceil(len(cases) / columns)
        figure = new_figure(figsize=(2.6 * columns + 0.8, 2.0 * rows + 0.8))
        grid = figure.subplots(rows, columns, squeeze=False, sharex=True)
        widths = np.diff(edges)
        for index, case in enumerate(cases):
            axes = grid[index // columns][index % columns]
            density = np.asarray(case.histogram, dtype=float) / max(case.samples, 1)
            axes.bar(edges[:-1], 100.0 * density, width=widths, align="edge", color="#9ecae1", edgecolor="none")
            axes.set_yticks([])
            cdf_axes = axes.twinx()
            cdf_axes.step(edges, 100.0 * case.worst_pose_cdf, where="post", color="#1f77b4", linewidth=1.0)
            cdf_axes.set_ylim(0.0, 102.0)
            cdf_axes.tick_params(labelsize="x-small")
            axes.axvline(spec.limit, color="#d62728", linewidth=1.2)
            axes.set_xscale("log")
            axes.tick_params(labelsize="x-small")
            axes.set_title(f"case {case.case}: {100.0 * case.yield_fraction:.1f} % within", fontsize="small")
        for index in range(len(cases), rows * columns):
            grid[index // columns][index % columns].set_visible(False)
        figure.supxlabel(f"worst-pose {response} error ({spec.unit}, log scale); red: the limit", fontsize="small")
        figure.supylabel("bars: histogram; line: robots at or below (%)", fontsize="small")
        figure.suptitle(title, fontsize="medium")
    figure.tight_layout()
    return Figure(f"spec_distribution_{response}", title, png_bytes(figure))


def yield_figure(result: StudyResult, response: str) -> Figure:
    """Yield of every case (Monte Carlo with its interval) beside the first-order yield at the worst pose."""
    spec = _spec_response(result, response)
    numbers = np.array([case.case for case in spec.cases])
    values = np.array([case.yield_fraction for case in spec.cases]) * 100.0
    low = np.array([case.yield_low for case in spec.cases]) * 100.0
    high = np.array([case.yield_high for case in spec.cases]) * 100.0
    analytic = np.array([case.analytic_worst_pose_yield for case in spec.cases]) * 100.0
    figure = new_figure(figsize=(max(6.0, 0.28 * numbers.size + 3.0), 3.8))
    axes = figure.add_subplot()
    axes.errorbar(
        numbers,
        values,
        yerr=np.vstack([values - low, high - values]),
        fmt="s",
        color=_COLOURS["montecarlo"],
        capsize=2,
        label=f"Monte Carlo, every spec pose ({spec.confidence:.0%} interval)",
    )
    axes.plot(
        numbers + 0.2,
        analytic,
        linestyle="none",
        marker="^",
        color=_COLOURS["analytic"],
        label="first order, worst single pose",
    )
    axes.set_xlabel("case")
    axes.set_ylabel(f"robots within {spec.limit:g} {spec.unit} (%)")
    axes.set_xticks(numbers if numbers.size <= 40 else numbers[:: math.ceil(numbers.size / 40)])
    axes.grid(True, alpha=0.3)
    axes.legend(fontsize="small")
    title = f"{response.capitalize()} yield per case against {spec.limit:g} {spec.unit}"
    axes.set_title(title, fontsize="medium")
    figure.tight_layout()
    return Figure(f"yield_{response}", title, png_bytes(figure))


def study_figures(result: StudyResult) -> tuple[Figure, ...]:
    """Every figure of the study report, in report order."""
    figures = []
    for response in result.responses:
        figures.append(sn_per_case_figure(result, response))
        for analysis in result.analyses:
            if analysis.response == response and analysis.estimator == result.primary_estimator_of(response):
                figures.append(main_effects_figure(analysis, result))
                figures.append(anova_contributions_figure(analysis))
        if result.poses.joints.shape[0] > 1:
            figures.append(sn_per_pose_figure(result, response, result.primary_estimator_of(response)))
        if result.spec is not None and result.spec.response(response) is not None:
            figures.append(yield_figure(result, response))
            figures.append(spec_distribution_figure(result, response))
    return tuple(figures)
