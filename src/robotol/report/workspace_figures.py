"""Maps of the accuracy over the workspace: tool positions coloured by S/N, a joint-space heat map, a histogram.

Each figure's data is the ``workspace_poses_<response>`` table, written as CSV beside the report.

Public names: ``tool_position_map``, ``joint_heat_map``, ``sn_histogram``, ``workspace_figures(result)``.
"""

from __future__ import annotations

import numpy as np

from robotol.report.figures import Figure, new_figure, png_bytes
from robotol.report.workspace_tables import case_text
from robotol.study.result import StudyResult
from robotol.study.workspace import WorkspaceResponse, WorkspaceSummary

MAX_HEAT_MAP_CELLS = 24
"""Most cells per axis of the joint-space heat map of a sample (about two poses a cell; a grid keeps its points)."""
_COLOUR_MAP = "viridis"


def _workspace(result: StudyResult) -> WorkspaceSummary:
    # A view is one of result.workspace.responses, so a result drawn with one has its workspace.
    assert result.workspace is not None
    return result.workspace


def _rows(result: StudyResult, view: WorkspaceResponse) -> np.ndarray:
    index = {name: position for position, name in enumerate(result.poses.names)}
    return np.array([index[name] for name in view.pose_names], dtype=int)


def tool_position_map(result: StudyResult, view: WorkspaceResponse) -> Figure:
    """Tool positions of the generated poses seen from above (x, y) and from the side (x, z), coloured by S/N;
    unreachable Cartesian points as grey crosses."""
    positions = np.asarray(result.poses.position)[_rows(result, view)]
    unreachable = np.concatenate(
        [pose_set.unreachable_positions.reshape(-1, 3) for pose_set in _workspace(result).pose_sets]
    )
    figure = new_figure(figsize=(9.0, 4.0))
    axes_pair = figure.subplots(1, 2)
    limits = (float(np.min(view.sn)), float(np.max(view.sn)))
    unit = result.length_unit
    for axes, (first, second) in zip(axes_pair, ((0, 1), (0, 2)), strict=True):
        order = np.argsort(-view.sn)  # the worst poses drawn last, on top
        image = axes.scatter(
            positions[order, first],
            positions[order, second],
            c=view.sn[order],
            cmap=_COLOUR_MAP,
            vmin=limits[0],
            vmax=limits[1],
            s=14,
        )
        if unreachable.size:
            axes.scatter(
                unreachable[:, first], unreachable[:, second], marker="x", color="#999999", s=14, label="unreachable"
            )
            axes.legend(fontsize="small", loc="best")
        axes.set_xlabel(f"{'xyz'[first]} ({unit})")
        axes.set_ylabel(f"{'xyz'[second]} ({unit})")
        axes.set_aspect("equal", adjustable="datalim")
        axes.grid(True, alpha=0.3)
    colour_bar = figure.colorbar(image, ax=list(axes_pair))
    colour_bar.set_label(f"{view.response} S/N (dB)")
    title = f"{view.response.capitalize()} S/N at the tool positions, top and side views ({case_text(view)})"
    figure.suptitle(title, fontsize="medium")
    return Figure(f"workspace_positions_{view.response}", title, png_bytes(figure))


def joint_heat_map(result: StudyResult, view: WorkspaceResponse) -> Figure | None:
    """Mean per-pose S/N over two joints of the first joint-space pose set (its map joints), or ``None``."""
    pose_set = next((item for item in _workspace(result).pose_sets if item.space == "joint"), None)
    if pose_set is None or len(pose_set.region_axes) < 2:
        return None
    first, second = pose_set.region_axes[:2]
    members = np.array([prefix == pose_set.prefix for prefix in view.pose_sets])
    coordinates = pose_set.coordinates[:, [first, second]]
    sn = view.sn[members]
    edges = []
    for axis, joint in enumerate((first, second)):
        values = np.unique(coordinates[:, axis])
        if pose_set.method == "grid":
            # A grid's own points are the cell centres.
            middle = (values[:-1] + values[1:]) / 2.0 if values.size > 1 else np.array([])
            step = values[1] - values[0] if values.size > 1 else 1.0
            edges.append(np.concatenate([[values[0] - step / 2], middle, [values[-1] + step / 2]]))
        else:
            cells = int(np.clip(round(np.sqrt(len(sn) / 2.0)), 2, MAX_HEAT_MAP_CELLS))
            edges.append(np.linspace(pose_set.lower[joint], pose_set.upper[joint], cells + 1))
    sums, _, _ = np.histogram2d(coordinates[:, 0], coordinates[:, 1], bins=edges, weights=sn)
    counts, _, _ = np.histogram2d(coordinates[:, 0], coordinates[:, 1], bins=edges)
    with np.errstate(invalid="ignore", divide="ignore"):
        means = np.where(counts > 0, sums / counts, np.nan)
    figure = new_figure(figsize=(6.0, 4.6))
    axes = figure.add_subplot()
    image = axes.pcolormesh(edges[0], edges[1], means.T, cmap=_COLOUR_MAP, shading="flat")
    colour_bar = figure.colorbar(image, ax=axes)
    colour_bar.set_label(f"mean {view.response} S/N (dB)")
    axes.set_xlabel(f"{pose_set.axis_names[first]} ({pose_set.axis_units[first]})")
    axes.set_ylabel(f"{pose_set.axis_names[second]} ({pose_set.axis_units[second]})")
    title = (
        f"{view.response.capitalize()} S/N over {pose_set.axis_names[first]} and {pose_set.axis_names[second]}, "
        f"pose set {pose_set.prefix} ({case_text(view)})"
    )
    axes.set_title(title, fontsize="small")
    figure.tight_layout()
    return Figure(f"workspace_joints_{view.response}", title, png_bytes(figure))


def sn_histogram(view: WorkspaceResponse) -> Figure:
    """The distribution of the per-pose S/N over the generated poses, with the threshold if given."""
    figure = new_figure(figsize=(6.0, 3.6))
    axes = figure.add_subplot()
    bins = int(np.clip(np.sqrt(view.sn.size), 5, 50))
    axes.hist(view.sn, bins=bins, color="#1f77b4", edgecolor="white")
    if view.threshold_db is not None:
        axes.axvline(view.threshold_db, color="#d62728", linestyle="--", label=f"threshold {view.threshold_db:g} dB")
        axes.legend(fontsize="small")
    axes.set_xlabel(f"{view.response} S/N (dB)")
    axes.set_ylabel("poses")
    axes.grid(True, alpha=0.3)
    title = f"Per-pose {view.response} S/N over {view.sn.size} generated poses ({case_text(view)})"
    axes.set_title(title, fontsize="medium")
    figure.tight_layout()
    return Figure(f"workspace_histogram_{view.response}", title, png_bytes(figure))


def workspace_figures(result: StudyResult) -> tuple[Figure, ...]:
    """The workspace maps of every response (none without pose sets)."""
    if result.workspace is None:
        return ()
    figures = []
    for view in result.workspace.responses:
        figures.append(tool_position_map(result, view))
        heat_map = joint_heat_map(result, view)
        if heat_map is not None:
            figures.append(heat_map)
        figures.append(sn_histogram(view))
    return tuple(figures)
