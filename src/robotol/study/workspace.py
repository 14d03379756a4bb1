"""The workspace view of a study with pose sets: where the robot, as toleranced, holds its accuracy and where not.

For each response, at one tolerance case (``[workspace] case``, default the analysis' reference case) and by the
response's analysis estimator, the generated poses get their S/N and RMS error; the share of them (and, for a
Cartesian set, of the volume they stand for) at or above ``[workspace] sn_threshold_db``; the regions of each
set (its two map joints, or x, y, z, cut into ``region_bins`` equal ranges) with the worst one named; and the
factor ranking (the response table's S/N range of each factor over the cases) on the worst pose, on the mean
over the poses and in each region, with whether they agree.

Per-pose columns (``sn``, ``rms``) are arrays over the generated poses in study order, so a further per-pose
quantity (a yield against a spec) is one more array of the same length.

Public names: ``PoseSetSummary``, ``FactorRanking``, ``WorkspaceRegion``, ``WorkspaceResponse``,
``WorkspaceSummary`` (all frozen), ``workspace_summary(resolved, estimates) -> WorkspaceSummary``,
``map_joints(resolved_set, chosen) -> tuple of 0-based joints``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from robotol.analysis import response_table
from robotol.display import Displayed, frame_from_columns, freeze_arrays
from robotol.evaluate.aggregate import aggregate_sn


@dataclass(frozen=True, eq=False, repr=False)
class PoseSetSummary(Displayed):
    """One generated pose set, as the results keep it.

    Attributes
    ----------
    prefix, space, method : str
        The set's name prefix, ``"joint"`` / ``"cartesian"``, and ``"grid"`` / ``"sobol"`` / ``"latin-hypercube"`` /
        ``"csv"``.
    generated : int
        Points generated; ``names`` are those kept (the reachable ones of a Cartesian set).
    names : tuple of str, (R,)
    axis_names, axis_units : tuple of str, (d,)
        ``"joint 1"``, ... (degrees or the length unit) or ``"x"``, ``"y"``, ``"z"`` (the length unit).
    coordinates : ndarray (R, d)
        Each kept pose in the set's own space (joint values in user units, or the target position).
    lower, upper : ndarray (d,)
        The set's box in those coordinates (ranges or joint limits, the Cartesian box, a CSV file's span).
    weights : ndarray (R,) or None
        Volume each pose stands for (length unit cubed), Cartesian sets only.
    box_volume : float or None
    region_axes : tuple of int
        0-based axes of ``coordinates`` the regions and maps use.
    unreachable_names : tuple of str
        The Cartesian points left out, with their ``unreachable_positions`` (U, 3) and ``unreachable_reasons``.
    """

    prefix: str
    space: str
    method: str
    generated: int
    names: tuple[str, ...]
    axis_names: tuple[str, ...]
    axis_units: tuple[str, ...]
    coordinates: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    weights: np.ndarray | None
    box_volume: float | None
    region_axes: tuple[int, ...]
    unreachable_names: tuple[str, ...]
    unreachable_positions: np.ndarray
    unreachable_reasons: tuple[str, ...]

    def __post_init__(self) -> None:
        freeze_arrays(self)

    def _summary_lines(self) -> list[str]:
        lines = [
            f"PoseSetSummary {self.prefix!r}: {self.method} in {self.space} space, {len(self.names)} of "
            f"{self.generated} poses kept"
        ]
        for axis, (name, unit) in enumerate(zip(self.axis_names, self.axis_units, strict=True)):
            lines.append(f"  {name}: {self.lower[axis]:.6g} .. {self.upper[axis]:.6g} {unit}")
        if self.unreachable_names:
            lines.append(f"  {len(self.unreachable_names)} unreachable (unreachable_names, unreachable_reasons)")
        return lines

    def to_frame(self) -> Any:
        """One row per kept pose: ``pose`` (name), one column per axis (``joint1``, ... or ``x``, ``y``, ``z``: the
        ``axis_names`` without spaces, in ``axis_units``) and, for a Cartesian set, ``weight`` (the volume it stands
        for, length unit cubed)."""
        columns: dict[str, Any] = {"pose": self.names}
        units: dict[str, str] = {}
        for axis, (name, unit) in enumerate(zip(self.axis_names, self.axis_units, strict=True)):
            column = name.replace(" ", "")
            columns[column] = self.coordinates[:, axis]
            units[column] = unit
        if self.weights is not None:
            columns["weight"] = self.weights
            units["weight"] = "length unit^3"
        return frame_from_columns("PoseSetSummary.to_frame", columns, units)


@dataclass(frozen=True)
class FactorRanking:
    """The factors ordered by their effect on the S/N (largest first) over one scope of poses.

    Attributes
    ----------
    scope : str
        ``"worst pose"``, ``"mean"`` or a region's label.
    factors : tuple of str
        Factor names, largest effect first.
    effects_db : tuple of float
        Each factor's S/N range over its levels (the response table's delta), dB, in the same order.
    """

    scope: str
    factors: tuple[str, ...]
    effects_db: tuple[float, ...]


@dataclass(frozen=True)
class WorkspaceRegion:
    """A region of one pose set: a box of its region axes.

    Attributes
    ----------
    pose_set : str
        The set's prefix.
    label : str
        The region in words, e.g. ``"joint 2 -45..0 deg, joint 3 -200..-150 deg"``.
    axes, units : tuple of str
    low, high : tuple of float
        The region's ranges along ``axes``.
    poses : int
    mean_sn, worst_sn : float
        Mean and lowest per-pose S/N at the workspace case, dB.
    share_above : float or None
        Share of its poses at or above the threshold (``None`` without one).
    ranking : FactorRanking
        On the mean over the region's poses.
    """

    pose_set: str
    label: str
    axes: tuple[str, ...]
    units: tuple[str, ...]
    low: tuple[float, ...]
    high: tuple[float, ...]
    poses: int
    mean_sn: float
    worst_sn: float
    share_above: float | None
    ranking: FactorRanking


@dataclass(frozen=True, eq=False, repr=False)
class WorkspaceResponse(Displayed):
    """The workspace view of one response.

    Attributes
    ----------
    response, estimator, unit : str
    case : int
        0-based tolerance case the per-pose values are taken at.
    pose_names : tuple of str, (G,)
        The generated poses, in study order.
    pose_sets : tuple of str, (G,)
        Each pose's set prefix.
    sn : ndarray (G,)
        Per-pose S/N at ``case``, dB.
    rms : ndarray (G,)
        Per-pose RMS error at ``case`` (the response unit).
    threshold_db : float or None
    share_poses : float or None
        Share of the generated poses with ``sn >= threshold_db``.
    share_volume : float or None
        Share of the volume the Cartesian poses stand for with ``sn >= threshold_db`` (``None`` without a
        Cartesian set or a threshold).
    worst_pose : str
    regions : tuple of WorkspaceRegion
    worst_region : int
        Index in ``regions`` of the lowest mean S/N.
    ranking_worst_pose, ranking_mean : FactorRanking
    rankings_agree : bool
        Whether the worst pose, the mean and every region rank the factors in the same order.
    """

    response: str
    estimator: str
    unit: str
    case: int
    pose_names: tuple[str, ...]
    pose_sets: tuple[str, ...]
    sn: np.ndarray
    rms: np.ndarray
    threshold_db: float | None
    share_poses: float | None
    share_volume: float | None
    worst_pose: str
    regions: tuple[WorkspaceRegion, ...]
    worst_region: int
    ranking_worst_pose: FactorRanking
    ranking_mean: FactorRanking
    rankings_agree: bool

    def disagreements(self) -> tuple[FactorRanking, ...]:
        """The rankings (worst pose, regions) whose order differs from the mean's."""
        candidates = (self.ranking_worst_pose, *(region.ranking for region in self.regions))
        return tuple(item for item in candidates if item.factors != self.ranking_mean.factors)

    def __post_init__(self) -> None:
        freeze_arrays(self)

    def _summary_lines(self) -> list[str]:
        lines = [
            f"WorkspaceResponse {self.response} ({self.estimator} S/N at case {self.case + 1}): "
            f"{len(self.pose_names)} poses"
        ]
        if self.threshold_db is not None and self.share_poses is not None:
            lines.append(f"  {100 * self.share_poses:.1f} % of the poses at or above {self.threshold_db:g} dB")
        worst = self.pose_names.index(self.worst_pose)
        lines.append(f"  worst pose {self.worst_pose}: {self.sn[worst]:.3f} dB (RMS {self.rms[worst]:.4g} {self.unit})")
        if self.regions:
            region = self.regions[self.worst_region]
            lines.append(f"  worst region {region.pose_set}: {region.label} (mean {region.mean_sn:.3f} dB)")
        lines.append(f"  factor ranking (mean): {' > '.join(self.ranking_mean.factors)}")
        if not self.rankings_agree:
            lines.append(f"  {len(self.disagreements())} rankings differ (disagreements())")
        return lines

    def to_frame(self) -> Any:
        """One row per generated pose: ``pose``, ``pose_set`` (its prefix), ``sn`` (dB), ``rms_error`` (the
        response's unit)."""
        return frame_from_columns(
            "WorkspaceResponse.to_frame",
            {"pose": self.pose_names, "pose_set": self.pose_sets, "sn": self.sn, "rms_error": self.rms},
            {"sn": "dB", "rms_error": self.unit},
        )


@dataclass(frozen=True, eq=False, repr=False)
class WorkspaceSummary(Displayed):
    """The pose sets and the workspace view of each response."""

    pose_sets: tuple[PoseSetSummary, ...]
    responses: tuple[WorkspaceResponse, ...]

    def _summary_lines(self) -> list[str]:
        sets = ", ".join(f"{item.prefix} ({len(item.names)})" for item in self.pose_sets)
        lines = [f"WorkspaceSummary: pose sets {sets}"]
        for item in self.responses:
            share = "" if item.share_poses is None else f"{100 * item.share_poses:.1f} % at or above "
            threshold = "" if item.threshold_db is None else f"{item.threshold_db:g} dB, "
            lines.append(f"  {item.response}: {share}{threshold}worst pose {item.worst_pose}")
        lines.append("  .response(name) for the per-pose view; to_frame() for every pose")
        return lines

    def to_frame(self) -> Any:
        """One row per response and generated pose: ``response``, then :meth:`WorkspaceResponse.to_frame`'s
        columns (``rms_error`` in the row's ``unit``)."""
        columns: dict[str, list[Any]] = {name: [] for name in ("response", "pose", "pose_set", "sn", "rms_error")}
        columns["unit"] = []
        for item in self.responses:
            count = len(item.pose_names)
            columns["response"] += [item.response] * count
            columns["pose"] += list(item.pose_names)
            columns["pose_set"] += list(item.pose_sets)
            columns["sn"] += item.sn.tolist()
            columns["rms_error"] += item.rms.tolist()
            columns["unit"] += [item.unit] * count
        return frame_from_columns("WorkspaceSummary.to_frame", columns, {"sn": "dB"})

    def response(self, name: str) -> WorkspaceResponse:
        """The view of response ``name``."""
        for item in self.responses:
            if item.response == name:
                return item
        raise KeyError(name)


def map_joints(pose_set, chosen: Sequence[int] | None) -> tuple[int, ...]:
    """The region and map axes of a resolved pose set (0-based): the chosen joints (1-based) of a joint set, or by
    default its first two axes whose values vary; x, y, z that vary for a Cartesian set."""
    coordinates = np.asarray(pose_set.coordinates)
    varying = [axis for axis in range(coordinates.shape[1]) if np.ptp(coordinates[:, axis]) > 0.0]
    if pose_set.space == "joint":
        if chosen is not None:
            return tuple(joint - 1 for joint in chosen)
        return tuple(varying[:2])
    return tuple(varying)


def _ranking(levels: np.ndarray, sn: np.ndarray, names: tuple[str, ...], scope: str) -> FactorRanking:
    table = response_table(levels, sn, list(names))
    order = sorted(table.factors, key=lambda line: (-line.delta, names.index(line.factor)))
    return FactorRanking(scope, tuple(line.factor for line in order), tuple(float(line.delta) for line in order))


def _share(above: np.ndarray, weights: np.ndarray | None = None) -> float:
    if weights is None:
        return float(np.mean(above))
    return float(np.sum(weights[above]) / np.sum(weights))


def _format_range(low: float, high: float) -> str:
    return f"{low:.4g}..{high:.4g}"


def _regions(
    summary: PoseSetSummary,
    sn_all: np.ndarray,
    case: int,
    columns: np.ndarray,
    levels: np.ndarray,
    names: tuple[str, ...],
    threshold: float | None,
    bins: int,
) -> list[WorkspaceRegion]:
    """The regions of one set: a box per combination of ``bins`` equal ranges of each region axis."""
    axes = summary.region_axes
    coordinates = summary.coordinates[:, list(axes)] if axes else np.zeros((len(summary.names), 0))
    low = summary.lower[list(axes)]
    high = summary.upper[list(axes)]
    span = np.where(high > low, high - low, 1.0)
    cell = np.clip(np.floor((coordinates - low) / span * bins).astype(int), 0, bins - 1)
    keys = np.ravel_multi_index(cell.T, (bins,) * len(axes)) if axes else np.zeros(len(summary.names), dtype=int)
    regions = []
    for key in np.unique(keys):
        members = keys == key
        index = np.unravel_index(key, (bins,) * len(axes)) if axes else ()
        region_low = tuple(float(low[a] + span[a] * index[a] / bins) for a in range(len(axes)))
        region_high = tuple(float(low[a] + span[a] * (index[a] + 1) / bins) for a in range(len(axes)))
        parts = [
            f"{summary.axis_names[axis]} {_format_range(region_low[a], region_high[a])} {summary.axis_units[axis]}"
            for a, axis in enumerate(axes)
        ]
        label = f"{summary.prefix}: " + (", ".join(parts) if parts else "all poses")
        per_case = sn_all[:, columns[members]]
        sn = per_case[case]
        regions.append(
            WorkspaceRegion(
                pose_set=summary.prefix,
                label=label,
                axes=tuple(summary.axis_names[axis] for axis in axes),
                units=tuple(summary.axis_units[axis] for axis in axes),
                low=region_low,
                high=region_high,
                poses=int(members.sum()),
                mean_sn=float(aggregate_sn(sn, None, "mean")),
                worst_sn=float(aggregate_sn(sn, None, "worst")),
                share_above=None if threshold is None else _share(sn >= threshold),
                ranking=_ranking(levels, aggregate_sn(per_case, None, "mean"), names, label),
            )
        )
    return regions


def _pose_set_summaries(resolved) -> tuple[PoseSetSummary, ...]:
    section = resolved.study.config.workspace
    chosen = None if section is None else section.map_joints
    return tuple(
        PoseSetSummary(
            prefix=item.prefix,
            space=item.space,
            method=item.method,
            generated=item.generated,
            names=item.names,
            axis_names=item.axis_names,
            axis_units=item.axis_units,
            coordinates=np.asarray(item.coordinates),
            lower=np.asarray(item.lower),
            upper=np.asarray(item.upper),
            weights=item.weights,
            box_volume=item.box_volume,
            region_axes=map_joints(item, chosen),
            unreachable_names=item.unreachable_names,
            unreachable_positions=np.asarray(item.unreachable_positions),
            unreachable_reasons=item.unreachable_reasons,
        )
        for item in resolved.pose_sets
    )


def workspace_summary(resolved, estimates: Sequence) -> WorkspaceSummary:
    """The workspace view of every response of a resolved study with pose sets (``estimates``: its SNEstimates)."""
    section = resolved.study.config.workspace
    threshold = None if section is None else section.sn_threshold_db
    bins = 2 if section is None else section.region_bins
    sets = _pose_set_summaries(resolved)
    position = {name: index for index, name in enumerate(resolved.poses.names)}
    names = resolved.factor_names
    levels = np.asarray(resolved.inner.levels)
    responses = []
    for response in resolved.responses:
        plan = resolved.analysis_plan(response)
        estimate = next(item for item in estimates if item.response == response and item.estimator == plan.estimator)
        case = plan.reference_case if resolved.workspace_case is None else resolved.workspace_case
        pose_names = tuple(name for item in sets for name in item.names)
        prefixes = tuple(item.prefix for item in sets for _ in item.names)
        columns = np.array([position[name] for name in pose_names], dtype=int)
        sn_all = np.asarray(estimate.sn)
        sn = sn_all[case, columns]
        rms = np.sqrt(np.asarray(estimate.mean_square)[case, columns])
        share_poses = share_volume = None
        if threshold is not None:
            share_poses = _share(sn >= threshold)
            cartesian = [item for item in sets if item.weights is not None]
            if cartesian:
                weights = np.concatenate([item.weights for item in cartesian])
                kept = np.concatenate([[position[name] for name in item.names] for item in cartesian]).astype(int)
                share_volume = _share(sn_all[case, kept] >= threshold, weights)
        regions = []
        for item in sets:
            item_columns = np.array([position[name] for name in item.names], dtype=int)
            regions.extend(_regions(item, sn_all, case, item_columns, levels, names, threshold, bins))
        worst = int(np.argmin(sn))
        ranking_worst = _ranking(levels, sn_all[:, columns[worst]], names, f"worst pose {pose_names[worst]}")
        ranking_mean = _ranking(levels, aggregate_sn(sn_all[:, columns], None, "mean"), names, "mean")
        agree = all(
            ranking.factors == ranking_mean.factors for ranking in (ranking_worst, *(r.ranking for r in regions))
        )
        responses.append(
            WorkspaceResponse(
                response=response,
                estimator=estimate.estimator,
                unit=estimate.unit,
                case=int(case),
                pose_names=pose_names,
                pose_sets=prefixes,
                sn=sn,
                rms=rms,
                threshold_db=threshold,
                share_poses=share_poses,
                share_volume=share_volume,
                worst_pose=pose_names[worst],
                regions=tuple(regions),
                worst_region=int(np.argmin([region.mean_sn for region in regions])),
                ranking_worst_pose=ranking_worst,
                ranking_mean=ranking_mean,
                rankings_agree=agree,
            )
        )
    return WorkspaceSummary(pose_sets=sets, responses=tuple(responses))
