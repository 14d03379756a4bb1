"""The reproduction's figures, drawn on matplotlib's Agg canvas with the report's figure machinery.

Each figure sets robotol's numbers against the paper's printed ones. ``paper_figures(comparison)`` returns them in
report order as :class:`robotol.report.Figure` (name, title, PNG bytes); the title doubles as the caption.

Public names: ``paper_figures``, ``paper_matplotlib_figures`` (the same figures undrawn, for tests of their
layout).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from robotol.paper.comparison import Anomaly, AnovaTableComparison, CaseTableComparison, PaperComparison
from robotol.report import Figure, new_figure, png_bytes

if TYPE_CHECKING:
    from matplotlib.figure import Figure as MatplotlibFigure

_STUDY_NAMES = {"two_link": "two-link arm", "rhino": "Rhino robot"}
# Legends sit to the right of the axes, outside the data (a test checks they overlap no axes and that every label
# lies inside the canvas).
_LEGEND = {"loc": "upper left", "bbox_to_anchor": (1.01, 1.0), "borderaxespad": 0.0, "fontsize": 8}
# Axes titles sit where matplotlib would put them (no ticks or labels on top of any axes), given explicitly: the
# automatic placement measures every tick label of the axes on each draw to find the same place.
_TITLE = {"y": 1.0}


def _subplots(*args, adjust: dict[str, float], **options):
    # A fixed layout: matplotlib's constrained layout doubles the drawing time of these simple figures.
    figure = new_figure(figsize=options.pop("figsize"))
    figure.subplots_adjust(**adjust)
    return figure, figure.subplots(*args, **options)


def _case_figure(table: CaseTableComparison) -> tuple[str, str, MatplotlibFigure]:
    printed = table.printed
    cases = np.array(printed.case_numbers)
    published = table.as_published_sn
    figure, (top, bottom) = _subplots(
        2,
        1,
        figsize=(10.0, 5.8),
        adjust={"left": 0.08, "right": 0.72, "bottom": 0.09, "top": 0.93, "hspace": 0.1},
        sharex=True,
        gridspec_kw={"height_ratios": [2.2, 1.0]},
    )
    top.plot(cases, printed.taguchi_sn, "o", color="black", markerfacecolor="none", label="paper, Taguchi")
    top.plot(cases, printed.montecarlo_sn, "s", color="grey", markerfacecolor="none", label="paper, Monte Carlo")
    correct = " (correct S/N)" if published is not None else ""
    top.plot(cases, table.taguchi_sn, "-", color="tab:blue", label=f"robotol, Taguchi{correct}")
    top.plot(cases, table.montecarlo_sn, "--", color="tab:orange", label=f"robotol, Monte Carlo{correct}")
    top.plot(cases, table.analytic_sn, ":", color="tab:green", label=f"robotol, analytic{correct}")
    if published is not None:
        top.plot(cases, published, "x", color="tab:red", label="robotol, as-published\nrecomputation (not an S/N)")
    top.set_ylabel(f"{printed.response} S/N (dB)")
    top.legend(**_LEGEND)
    top.grid(alpha=0.3)
    bottom.plot(
        cases, table.taguchi_difference, "o-", color="tab:blue", label=f"Taguchi: robotol{correct}\n- paper Taguchi"
    )
    bottom.plot(
        cases,
        table.montecarlo_difference,
        "s--",
        color="tab:orange",
        label=f"Monte Carlo: robotol{correct}\n- paper Monte Carlo",
    )
    if published is not None:
        bottom.plot(cases, published - printed.taguchi_sn, "x", color="tab:red", label="as-published\n- paper Taguchi")
    bottom.axhline(0.0, color="black", linewidth=0.8)
    bottom.set_xlabel("case")
    bottom.set_ylabel("difference (dB)")
    bottom.legend(**_LEGEND)
    bottom.grid(alpha=0.3)
    bottom.set_xticks(cases[:: 1 if len(cases) <= 16 else 2])
    figure.suptitle(f"Table {printed.table}: {printed.response} S/N per case, {_STUDY_NAMES[printed.study]}")
    caption = (
        f"Table {printed.table}: the paper's Taguchi and Monte Carlo S/N (markers) and robotol's Taguchi, "
        "Monte Carlo and analytic S/N (lines), in dB; below, robotol's Taguchi minus the printed Taguchi column and "
        "robotol's Monte Carlo minus the printed Monte Carlo column."
    )
    if published is not None:
        caption += (
            " robotol's lines are the correct S/N; the red crosses are robotol's as-published recomputation "
            "(anomaly 4), which lies on the printed values (as-published minus printed Taguchi, below, is within "
            f"{np.abs(published - printed.taguchi_sn).max():.4f} dB of zero)."
        )
    return f"table{printed.table}", caption, figure


def _anova_figure(tables: dict[str, AnovaTableComparison]) -> tuple[str, str, MatplotlibFigure]:
    figure, axes = _subplots(
        1,
        len(tables),
        figsize=(11.0, 3.9),
        squeeze=False,
        adjust={"left": 0.06, "right": 0.99, "bottom": 0.1, "top": 0.78, "wspace": 0.25},
    )
    for axis, (key, table) in zip(axes[0], tables.items(), strict=True):
        positions = np.arange(len(table.sources))
        axis.bar(positions - 0.2, table.printed.ss, 0.4, color="grey", label="paper (printed SS)")
        axis.bar(positions + 0.2, table.ss, 0.4, color="tab:blue", label="robotol (SS of its Taguchi S/N)")
        axis.set_xticks(positions, [source.replace("theta", "θ").replace(" x ", "×") for source in table.sources])
        axis.set_title(f"Table {key} ({table.printed.response})", **_TITLE)
        axis.set_ylabel("sum of squares (dB²)")
        axis.grid(alpha=0.3, axis="y")
    # One legend for the three panels, between the title and the axes.
    handles, labels = axes[0][0].get_legend_handles_labels()
    figure.legend(handles, labels, loc="upper center", bbox_to_anchor=(0.5, 0.93), ncol=2, fontsize=8)
    figure.suptitle("ANOVA: printed sums of squares against robotol's")
    reproduced = [key for key in tables if key != "6"]
    agreeing = "Tables " + " and ".join(reproduced)
    worst = 100.0 * max(float(np.abs(tables[key].ss_relative_difference).max()) for key in reproduced)
    caption = (
        "Tables 2, 5 and 6: the printed sums of squares (grey) and robotol's, computed with the printed terms on "
        f"robotol's Taguchi S/N (blue), in dB². {agreeing} agree within {worst:.2f} %; Table 6 does not (anomaly 6)."
    )
    return "anova", caption, figure


def _series(anomaly: Anomaly, key: str) -> np.ndarray:
    for series in anomaly.series:
        if series.key == key:
            return np.asarray(series.values)
    raise KeyError(key)


def _residual_figure(anomaly: Anomaly) -> tuple[str, str, MatplotlibFigure]:
    cases = np.array([int(case) for case in anomaly.index])
    figure, axis = _subplots(figsize=(10.0, 3.4), adjust={"left": 0.09, "right": 0.72, "bottom": 0.15, "top": 0.9})
    axis.bar(cases, _series(anomaly, "residual"), color="tab:purple", label="printed Taguchi\n- robotol Taguchi")
    axis.plot(cases, _series(anomaly, "analytic_minus_taguchi"), "k.-", label="robotol analytic\n- robotol Taguchi")
    half = anomaly.quantity("printing_half_unit").computed
    axis.axhspan(-half, half, color="tab:green", alpha=0.4, label="printing precision\n(half a unit of 0.0001 dB)")
    axis.set_xlabel("case")
    axis.set_ylabel("S/N difference (dB)")
    axis.set_xlim(cases[0] - 0.8, cases[-1] + 0.8)
    axis.set_xticks(cases[::2])
    axis.legend(**_LEGEND)
    axis.grid(alpha=0.3)
    axis.set_title("Table 3: residual of the printed Taguchi column", **_TITLE)
    caption = (
        "Anomaly 3: the printed Taguchi S/N of Table 3 minus robotol's, per case, in dB; a smooth computation "
        "(robotol's analytic against its Taguchi, black) has no such scatter, and rounding explains only the green "
        "band."
    )
    return "table3_residual", caption, figure


def _three_sigma_figure(anomaly: Anomaly) -> tuple[str, str, MatplotlibFigure]:
    cases = np.array([int(case) for case in anomaly.index])
    figure, axis = _subplots(figsize=(10.0, 3.8), adjust={"left": 0.08, "right": 0.72, "bottom": 0.14, "top": 0.9})
    axis.plot(cases, _series(anomaly, "printed_montecarlo"), "ko", markerfacecolor="none", label="paper, Monte Carlo")
    axis.plot(
        cases, _series(anomaly, "montecarlo_sigma_tol"), "-", color="tab:orange", label="robotol, normal, σ = tol"
    )
    axis.plot(cases, _series(anomaly, "montecarlo_uniform"), "--", color="tab:brown", label="robotol, uniform on ±tol")
    axis.plot(
        cases, _series(anomaly, "montecarlo_sigma_third"), ":", color="tab:red", label="robotol, normal, σ = tol/3"
    )
    axis.set_xlabel("case")
    axis.set_ylabel("position S/N (dB)")
    axis.set_xticks(cases)
    axis.legend(**_LEGEND)
    axis.grid(alpha=0.3)
    axis.set_title('Table 1: Monte Carlo under three readings of "tolerance"', **_TITLE)
    caption = (
        "Anomaly 7: Table 1's Monte Carlo column against robotol's Monte Carlo with sigma = tol (the one that "
        "matches), uniform on +-tol (+4.77 dB) and sigma = tol/3 (the text's '3 sigma', +9.54 dB); S/N in dB."
    )
    return "three_sigma", caption, figure


FIGURE_COUNT = 6
"""The number of figures in the reproduction report."""


def _figure(comparison: PaperComparison, index: int) -> tuple[str, str, MatplotlibFigure]:
    anomalies = {anomaly.number: anomaly for anomaly in comparison.anomalies}
    if index < 3:
        return _case_figure(comparison.case_tables[("1", "3", "4")[index]])
    if index == 3:
        return _anova_figure(comparison.anova_tables)
    return _residual_figure(anomalies[3]) if index == 4 else _three_sigma_figure(anomalies[7])


def paper_matplotlib_figures(
    comparison: PaperComparison, indices: Sequence[int] | None = None
) -> tuple[tuple[str, str, MatplotlibFigure], ...]:
    """The figures of the reproduction report as (name, caption, matplotlib figure), in report order, not drawn
    (only those at ``indices``, 0-based in report order, when given)."""
    chosen = range(FIGURE_COUNT) if indices is None else indices
    return tuple(_figure(comparison, index) for index in chosen)


def paper_figures(comparison: PaperComparison, indices: Sequence[int] | None = None) -> tuple[Figure, ...]:
    """The figures of the reproduction report, in report order, rendered to PNG (only those at ``indices``)."""
    return tuple(
        Figure(name, caption, png_bytes(figure))
        for name, caption, figure in paper_matplotlib_figures(comparison, indices)
    )
