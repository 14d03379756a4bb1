"""The workspace view of a result (:mod:`robotol.study.workspace`) as tables of raw values with units.

``workspace_poses_<response>`` is also the data of the workspace maps (the report writes it as CSV beside them).

Public names: ``case_text(view)``, ``workspace_poses_table``, ``workspace_regions_table``, ``workspace_rankings_table``,
``unreachable_table``, ``workspace_tables(result) -> tuple[ResultTable, ...]``.
"""

from __future__ import annotations

from robotol.report.study_tables import Column, ResultTable
from robotol.study.result import StudyResult
from robotol.study.workspace import WorkspaceResponse


def case_text(view: WorkspaceResponse) -> str:
    """Which per-pose values a workspace title shows: ``"case 8, montecarlo"``."""
    return f"case {view.case + 1}, {view.estimator}"


def workspace_poses_table(result: StudyResult, view: WorkspaceResponse) -> ResultTable:
    """One row per generated pose: its set, joints, tool position, S/N and RMS error at the workspace case."""
    index = {name: position for position, name in enumerate(result.poses.names)}
    unit = result.length_unit
    joints = result.poses.joints.shape[1]
    columns = (
        Column("pose", kind="text"),
        Column("pose set", kind="text"),
        *(Column(f"joint {joint + 1}", "deg or " + unit) for joint in range(joints)),
        Column("x", unit),
        Column("y", unit),
        Column("z", unit),
        Column("S/N", "dB", "db"),
        Column(f"RMS {view.response} error", view.unit),
        Column("at or above threshold", kind="bool"),
    )
    rows = []
    for position, (name, prefix) in enumerate(zip(view.pose_names, view.pose_sets, strict=True)):
        row = index[name]
        above = None if view.threshold_db is None else bool(view.sn[position] >= view.threshold_db)
        rows.append(
            (
                name,
                prefix,
                *(float(value) for value in result.poses.joints[row]),
                *(float(value) for value in result.poses.position[row]),
                float(view.sn[position]),
                float(view.rms[position]),
                above,
            )
        )
    return ResultTable(
        f"workspace_poses_{view.response}",
        f"{view.response.capitalize()} S/N over the workspace ({case_text(view)})",
        columns,
        tuple(rows),
        note="x, y, z: the nominal tool position. The data of the workspace maps.",
    )


def workspace_regions_table(view: WorkspaceResponse) -> ResultTable:
    """One row per region: its ranges, poses, mean and worst S/N, share above the threshold, factor ranking."""
    columns = (
        Column("region", kind="text"),
        Column("poses", kind="int"),
        Column("mean S/N", "dB", "db"),
        Column("worst S/N", "dB", "db"),
        Column("share at or above threshold", "%", "percent"),
        Column("factors by effect", kind="text"),
        Column("worst region", kind="bool"),
    )
    rows = tuple(
        (
            region.label,
            region.poses,
            region.mean_sn,
            region.worst_sn,
            None if region.share_above is None else 100.0 * region.share_above,
            " > ".join(region.ranking.factors),
            index == view.worst_region,
        )
        for index, region in enumerate(view.regions)
    )
    return ResultTable(
        f"workspace_regions_{view.response}",
        f"{view.response.capitalize()} S/N by workspace region ({case_text(view)})",
        columns,
        rows,
        note="Factors by effect: the response table's S/N range of each factor over the cases, on the mean S/N of "
        "the region's poses, largest first.",
    )


def workspace_rankings_table(view: WorkspaceResponse) -> ResultTable:
    """The factor ranking on the worst pose, on the mean and in each region, with each factor's effect."""
    rankings = (view.ranking_mean, view.ranking_worst_pose, *(region.ranking for region in view.regions))
    count = len(view.ranking_mean.factors)
    columns = (
        Column("scope", kind="text"),
        Column("same order as the mean", kind="bool"),
        *(Column(f"rank {rank + 1}", kind="text") for rank in range(count)),
        *(Column(f"effect rank {rank + 1}", "dB", "db") for rank in range(count)),
    )
    rows = tuple(
        (ranking.scope, ranking.factors == view.ranking_mean.factors, *ranking.factors, *ranking.effects_db)
        for ranking in rankings
    )
    return ResultTable(
        f"workspace_rankings_{view.response}",
        f"Factor ranking of the {view.response} S/N across the workspace",
        columns,
        rows,
    )


def unreachable_table(result: StudyResult) -> ResultTable:
    """The Cartesian points inverse kinematics could not reach: left out of the study, listed here."""
    unit = result.length_unit
    columns = (
        Column("point", kind="text"),
        Column("pose set", kind="text"),
        Column("x", unit),
        Column("y", unit),
        Column("z", unit),
        Column("reason", kind="text"),
    )
    pose_sets = () if result.workspace is None else result.workspace.pose_sets
    rows = tuple(
        (name, pose_set.prefix, *(float(value) for value in position), reason)
        for pose_set in pose_sets
        for name, position, reason in zip(
            pose_set.unreachable_names, pose_set.unreachable_positions, pose_set.unreachable_reasons, strict=True
        )
    )
    return ResultTable("unreachable_points", "Unreachable Cartesian points (left out)", columns, rows)


def workspace_tables(result: StudyResult) -> tuple[ResultTable, ...]:
    """Every workspace table of ``result`` (none without pose sets), in report order."""
    if result.workspace is None:
        return ()
    tables = []
    for view in result.workspace.responses:
        tables += [workspace_poses_table(result, view), workspace_regions_table(view), workspace_rankings_table(view)]
    if any(pose_set.unreachable_names for pose_set in result.workspace.pose_sets):
        tables.append(unreachable_table(result))
    return tuple(tables)
