"""The Pareto front of an optimisation: cost against S/N, with the target and the chosen design marked.

It follows the conventions of :mod:`robotol.report.figures` (matplotlib's Agg canvas, no pyplot, PNG bytes
through ``png_bytes``).

Public names: ``plot_pareto(result, ax)``, ``pareto_figure(result) -> Figure``.
"""

from __future__ import annotations

from robotol.optimize.run import OptimizationResult
from robotol.report.figures import Figure, new_figure, png_bytes
from robotol.report.format import format_number


def plot_pareto(result: OptimizationResult, ax) -> None:
    """Draw the Pareto front of ``result`` on the matplotlib axes ``ax``.

    The front (cost on x, aggregate S/N on y), the target S/N as a horizontal line, the chosen design, and its
    Monte Carlo confirmation when there is one.
    """
    allocation = result.allocation
    front = allocation.pareto
    style = "o-" if allocation.method == "continuous" else "o"
    ax.plot(front.cost, front.sn_db, style, color="#1f77b4", markersize=4, label="Pareto front (first order)")
    ax.axhline(allocation.target.sn_db, color="#7f7f7f", linestyle="--", linewidth=1.0, label="target")
    marker = "*" if allocation.feasible else "x"
    ax.plot(
        [allocation.cost],
        [allocation.sn_db],
        marker,
        color="#d62728",
        markersize=12,
        label=f"chosen: cost {format_number(allocation.cost)}",
    )
    if result.confirmation is not None:
        ax.plot(
            [allocation.cost],
            [result.confirmation.sn_db],
            "s",
            markerfacecolor="none",
            color="#2ca02c",
            markersize=9,
            label=f"Monte Carlo ({result.confirmation.samples} samples)",
        )
    aggregate = "worst pose" if allocation.target.aggregate == "worst" else "mean over poses"
    ax.set_xlabel("cost")
    ax.set_ylabel(f"{allocation.response} S/N, {aggregate} (dB re 1 {allocation.unit})")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="lower right", fontsize="small")


def pareto_figure(result: OptimizationResult) -> Figure:
    """The Pareto front as a report :class:`~robotol.report.figures.Figure` (``pareto.png``)."""
    figure = new_figure(figsize=(6.4, 4.2))
    ax = figure.add_subplot(1, 1, 1)
    plot_pareto(result, ax)
    ax.set_title("Cost against S/N: the non-dominated tolerance sets")
    figure.tight_layout()
    return Figure(
        name="pareto",
        title="Pareto front of cost against S/N, with the target and the chosen tolerances",
        png=png_bytes(figure),
    )
