"""The workspace part of a study report: its findings in words and its section (tables, maps, their CSV files).

Public names: ``workspace_findings(result) -> list of str``, ``workspace_blocks(result, figures) -> list of Block``.
"""

from __future__ import annotations

from robotol.report.document import Block, Bullets, FigureBlock, Heading, Paragraph, TableBlock
from robotol.report.figures import Figure
from robotol.report.format import format_number
from robotol.report.workspace_tables import (
    unreachable_table,
    workspace_poses_table,
    workspace_rankings_table,
    workspace_regions_table,
)
from robotol.study.result import StudyResult
from robotol.study.workspace import WorkspaceResponse


def _percent(share: float) -> str:
    return f"{100.0 * share:.1f} %"


def _poses(count: int) -> str:
    return f"{count} pose" if count == 1 else f"{count} poses"


def _share_text(view: WorkspaceResponse) -> str:
    if view.threshold_db is None:
        return "no S/N threshold given ([workspace] sn_threshold_db)"
    assert view.share_poses is not None  # counted whenever a threshold is given
    text = f"{_percent(view.share_poses)} of the {len(view.pose_names)} generated poses"
    if view.share_volume is not None:
        text += f" and {_percent(view.share_volume)} of the reachable Cartesian volume"
    return f"{text} at or above {view.threshold_db:g} dB"


def _ranking_text(view: WorkspaceResponse) -> str:
    mean = " > ".join(view.ranking_mean.factors)
    if view.rankings_agree:
        return f"factor ranking {mean} on the mean, at the worst pose and in every region alike"
    differing = view.disagreements()
    shown = "; ".join(f"{item.scope}: {' > '.join(item.factors)}" for item in differing[:3])
    more = f" and {len(differing) - 3} more" if len(differing) > 3 else ""
    return f"factor ranking {mean} on the mean, but it differs ({shown}{more}): the tolerance that matters changes"


def workspace_findings(result: StudyResult) -> list[str]:
    """One sentence per response on the workspace, and one on the unreachable points (if any)."""
    if result.workspace is None:
        return []
    lines = []
    for view in result.workspace.responses:
        worst = int(list(view.pose_names).index(view.worst_pose))
        region = view.regions[view.worst_region]
        lines.append(
            f"Workspace, {view.response} ({view.estimator} S/N at case {view.case + 1}): {_share_text(view)}; worst "
            f"pose {view.worst_pose} ({view.sn[worst]:.3f} dB, RMS {format_number(float(view.rms[worst]))} "
            f"{view.unit}); worst region {region.label} (mean {region.mean_sn:.3f} dB over {_poses(region.poses)}); "
            f"{_ranking_text(view)}."
        )
    left_out = [name for pose_set in result.workspace.pose_sets for name in pose_set.unreachable_names]
    if left_out:
        lines.append(
            f"{len(left_out)} Cartesian points are unreachable and left out of the study (unreachable_points.csv)."
        )
    return lines


def workspace_blocks(result: StudyResult, figures: dict[str, Figure]) -> list[Block]:
    """The report's workspace section: pose sets, findings, regions and rankings, maps with their CSV files."""
    if result.workspace is None:
        return []
    sets = [
        f"{pose_set.prefix}: {pose_set.space} {pose_set.method}, {pose_set.generated} points, "
        f"{len(pose_set.names)} poses kept"
        + (f", {len(pose_set.unreachable_names)} unreachable" if pose_set.unreachable_names else "")
        for pose_set in result.workspace.pose_sets
    ]
    blocks: list[Block] = [Heading("Workspace"), Bullets(tuple(sets)), Bullets(tuple(workspace_findings(result)))]
    for view in result.workspace.responses:
        poses = workspace_poses_table(result, view)
        blocks.append(Heading(f"Workspace maps of the {view.response} S/N", level=3))
        blocks.append(Paragraph(f"The data of these maps, one row per generated pose, is in {poses.name}.csv."))
        for kind in ("positions", "joints", "histogram"):
            key = f"workspace_{kind}_{view.response}"
            if key in figures:
                blocks.append(FigureBlock(figures[key]))
        blocks.append(TableBlock(workspace_regions_table(view)))
        blocks.append(TableBlock(workspace_rankings_table(view)))
    if any(pose_set.unreachable_names for pose_set in result.workspace.pose_sets):
        blocks.append(TableBlock(unreachable_table(result)))
    return blocks
