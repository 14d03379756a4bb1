"""The report's figures, drawn with matplotlib's Agg canvas (no pyplot, no global backend state) to PNG bytes.

Public names: ``Figure`` (name, title, png), ``png_bytes(figure)``, ``sn_per_case_figure``,
``main_effects_figure``, ``anova_contributions_figure``, ``sn_per_pose_figure``, ``study_figures(result)``.
"""

from __future__ import annotations

import io
import math
from dataclasses import dataclass

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure as MatplotlibFigure

from robotol.study.result import StudyAnalysis, StudyResult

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


def png_bytes(figure: MatplotlibFigure) -> bytes:
    """Render a matplotlib figure to PNG bytes (no timestamp metadata, so equal figures give equal bytes)."""
    FigureCanvasAgg(figure)
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=DPI, metadata={"Software": None})
    return buffer.getvalue()


def sn_per_case_figure(result: StudyResult, response: str) -> Figure:
    """S/N of every case by every estimator (Monte Carlo with its confidence interval)."""
    aggregate = result.analysis_settings(response).aggregate
    figure = MatplotlibFigure(figsize=(max(6.0, 0.28 * result.design.cases + 3.0), 3.8))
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
        if estimate.sn_low is not None and result.poses.joints.shape[0] == 1:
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
    figure = MatplotlibFigure(figsize=(2.3 * columns + 0.6, 2.5 * rows + 0.4))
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
    rows = [row for row in analysis.anova.rows if row.source != "total" and not row.pooled]
    names = [row.source for row in rows]
    values = np.array([row.contribution_percent for row in rows], dtype=float)
    values = np.where(np.isfinite(values), values, 0.0)
    figure = MatplotlibFigure(figsize=(6.0, 0.35 * len(rows) + 1.4))
    axes = figure.add_subplot()
    positions = np.arange(len(rows))[::-1]
    colours = ["#bbbbbb" if name == "error" else _COLOURS.get(analysis.estimator, "#333333") for name in names]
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
    figure = MatplotlibFigure(figsize=(min(12.0, 0.55 * poses + 3.0), min(10.0, 0.25 * cases + 1.8)))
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
    return tuple(figures)
