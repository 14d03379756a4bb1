"""The ISO 9283 prediction for people and programs: tables, figures, the headline sentence, JSON and the report.

Lengths are shown in the limits' unit (``[iso9283.limits] unit``, default the robot's length unit), angles in
degrees; the JSON document uses the same units and says so.

Public names: ``iso9283_tables(result)``, ``iso9283_figures(result)``, ``iso9283_sentence(result)``,
``iso9283_document(result, figures=None)``, ``iso9283_json_data(result)``, ``iso9283_text(result)``,
``write_iso9283_report(result, directory, *, force=False)``, ``iso9283_files(result)``.
"""

from __future__ import annotations

import math
import os
from pathlib import Path
from typing import Any

import numpy as np

from robotol.atomic import atomic_directory
from robotol.options import METRES_PER_UNIT
from robotol.report.document import (
    Bullets,
    Document,
    FigureBlock,
    Heading,
    Paragraph,
    TableBlock,
    render_html,
    render_markdown,
)
from robotol.report.figures import Figure, new_figure, png_bytes
from robotol.report.format import format_number
from robotol.report.study_report import FIGURE_DIRECTORY
from robotol.report.study_tables import Column, ResultTable
from robotol.report.tables import csv_text, markdown_table
from robotol.strict_json import json_text
from robotol.study.iso9283 import Iso9283StudyResult

_COUNT_WORDS = {1: "one", 2: "two", 3: "three", 4: "four", 5: "five"}


def _scale(result: Iso9283StudyResult) -> float:
    """Robot length unit -> display unit."""
    return METRES_PER_UNIT[result.robot.length_unit] / METRES_PER_UNIT[result.plan.display_unit]


def _percent(fraction: float) -> str:
    return f"{100.0 * fraction:.1f} %"


def iso9283_sentence(result: Iso9283StudyResult) -> str:
    """The headline: the fraction of units within the limits at every evaluated pose (or the mean AP and RP)."""
    statistics, unit, scale = result.statistics, result.plan.display_unit, _scale(result)
    count = len(result.pose_names)
    where = f"at all {_COUNT_WORDS.get(count, str(count))} poses"
    if count < 5:
        where = f"at all {_COUNT_WORDS.get(count, str(count))} reachable poses"
    if count == 1:
        where = "at the one reachable pose"
    parts = []
    # A limit given, the share of robots within it at every pose is counted.
    if statistics.ap_limit is not None:
        assert statistics.ap_within_all is not None
        parts.append(
            f"{_percent(statistics.ap_within_all)} of robots meet AP <= "
            f"{format_number(statistics.ap_limit * scale)} {unit}"
        )
    if statistics.rp_limit is not None:
        assert statistics.rp_within_all is not None
        parts.append(
            f"{_percent(statistics.rp_within_all)} meet RP <= {format_number(statistics.rp_limit * scale)} {unit}"
        )
    if not parts:
        worst_ap = float(np.max(statistics.ap_mean)) * scale
        worst_rp = float(np.max(statistics.rp_mean)) * scale
        return (
            f"with these tolerances the mean AP is at most {format_number(worst_ap)} {unit} and the mean RP at most "
            f"{format_number(worst_rp)} {unit} over the poses (no datasheet limits given)"
        )
    sentence = f"with these tolerances {' and '.join(parts)} {where}"
    if statistics.both_within_all is not None:
        sentence += f" ({_percent(statistics.both_within_all)} meet both)"
    return sentence


def _quantile_name(level: float) -> str:
    return f"q{format_number(100.0 * level, 6)}"


def iso9283_tables(result: Iso9283StudyResult) -> tuple[ResultTable, ...]:
    """The cube's poses, position AP and RP per pose, and the orientation figures per pose (raw values)."""
    plan, statistics, unit, scale = result.plan, result.statistics, result.plan.display_unit, _scale(result)
    robot = result.robot
    cube = plan.cube
    revolute = ~robot.prismatic
    pose_rows = []
    for index, name in enumerate(cube.names):
        joints = cube.joints[index]
        shown = [None] * robot.n_joints
        if joints is not None:
            values = np.array(joints, dtype=float)
            values[revolute] = np.degrees(values[revolute])
            shown = values.tolist()
        pose_rows.append((name, *cube.positions[index].tolist(), joints is not None, *shown))
    joint_unit = ["deg" if is_revolute else robot.length_unit for is_revolute in revolute]
    poses = ResultTable(
        name="iso9283_poses",
        title="ISO 9283 test cube: commanded poses",
        columns=(
            Column("pose", kind="text"),
            *(Column(axis, robot.length_unit) for axis in ("x", "y", "z")),
            Column("reached", kind="bool"),
            *(Column(f"q{joint + 1}", joint_unit[joint]) for joint in range(robot.n_joints)),
        ),
        rows=tuple(pose_rows),
        note="; ".join(cube.unreachable),
    )
    levels = statistics.quantile_levels
    rows = []
    for index, name in enumerate(result.pose_names):
        ap = [statistics.ap_mean[index], *statistics.ap_quantiles[:, index], statistics.ap_max[index]]
        rp = [statistics.rp_mean[index], *statistics.rp_quantiles[:, index], statistics.rp_max[index]]
        within = [
            None if statistics.ap_within is None else 100.0 * float(statistics.ap_within[index]),
            None if statistics.rp_within is None else 100.0 * float(statistics.rp_within[index]),
        ]
        rows.append((name, *(float(value) * scale for value in ap), *(float(value) * scale for value in rp), *within))
    quantile_columns = [_quantile_name(level) for level in levels]
    position = ResultTable(
        name="iso9283_position",
        title="ISO 9283 pose accuracy AP and repeatability RP per pose, over the simulated robots",
        columns=(
            Column("pose", kind="text"),
            Column("AP mean", unit),
            *(Column(f"AP {name}", unit) for name in quantile_columns),
            Column("AP max", unit),
            Column("RP mean", unit),
            *(Column(f"RP {name}", unit) for name in quantile_columns),
            Column("RP max", unit),
            Column("within AP limit", "%", kind="percent"),
            Column("within RP limit", "%", kind="percent"),
        ),
        rows=tuple(rows),
        note=f"{result.units.robots} robots x {result.units.cycles} cycles; q<p>: the p % quantile over the robots",
    )
    accuracy = np.degrees(statistics.orientation_accuracy_mean)
    repeatability = np.degrees(statistics.orientation_repeatability_mean)
    orientation = ResultTable(
        name="iso9283_orientation",
        title="ISO 9283 orientation accuracy (mean |APa|, |APb|, |APc|) and repeatability (mean RPa, RPb, RPc)",
        columns=(
            Column("pose", kind="text"),
            *(Column(f"|AP{axis}| mean", "deg") for axis in "abc"),
            *(Column(f"RP{axis} mean", "deg") for axis in "abc"),
        ),
        rows=tuple(
            (name, *accuracy[index].tolist(), *repeatability[index].tolist())
            for index, name in enumerate(result.pose_names)
        ),
        note="a, b, c: angles about x, y, z (R = Rz(c) Ry(b) Rx(a)); RP = 3 sample standard deviations",
    )
    return poses, position, orientation


def _distribution_figure(result: Iso9283StudyResult, which: str) -> Figure:
    scale, unit = _scale(result), result.plan.display_unit
    values = (result.units.ap if which == "ap" else result.units.rp) * scale
    limit = result.statistics.ap_limit if which == "ap" else result.statistics.rp_limit
    label = "AP" if which == "ap" else "RP"
    figure = new_figure(figsize=(6.4, 3.8))
    axes = figure.add_subplot()
    top = float(values.max())
    if limit is not None:
        top = max(top, limit * scale * 1.05)
    # As a list: matplotlib's type hints take a sequence of floats for the bin edges, not an array.
    bins = np.linspace(0.0, top if top > 0 else 1.0, 41).tolist()
    for index, name in enumerate(result.pose_names):
        axes.hist(values[:, index], bins=bins, histtype="step", linewidth=1.2, label=name)
    if limit is not None:
        axes.axvline(limit * scale, color="#d62728", linestyle="--", linewidth=1.4)
        axes.text(
            limit * scale,
            axes.get_ylim()[1] * 0.95,
            f" limit {format_number(limit * scale)} {unit}",
            color="#d62728",
            va="top",
            fontsize="small",
        )
    axes.set_xlabel(f"{label} ({unit})")
    axes.set_ylabel("robots")
    axes.grid(True, alpha=0.3)
    axes.legend(fontsize="small", title="pose", title_fontsize="small")
    title = f"ISO 9283 {label} of {result.units.robots} simulated robots per pose ({result.units.cycles} cycles)"
    axes.set_title(title, fontsize="medium")
    figure.tight_layout()
    return Figure(f"iso9283_{which}", title, png_bytes(figure))


def iso9283_figures(result: Iso9283StudyResult) -> tuple[Figure, ...]:
    """The AP and RP distributions over the robots, one curve per pose, with the limits drawn."""
    return _distribution_figure(result, "ap"), _distribution_figure(result, "rp")


def _settings(result: Iso9283StudyResult) -> tuple[str, ...]:
    plan, robot = result.plan, result.robot
    cube = plan.cube.cube
    unit = robot.length_unit
    how = "the largest reachable one in the given box" if plan.cube_from_box else "as given"
    tool = "positions only" if plan.cube.tool_rotation is None else "one tool orientation at every pose"
    factors = ", ".join(
        f"{factor.parameter} {format_number(factor.user_tolerances[level - 1])} {'deg' if factor.is_angle else unit}"
        for factor, level in zip(plan.resolved.factors, plan.levels, strict=True)
    )
    spread = (
        "uniform on +-tolerance"
        if plan.distribution == "uniform"
        else f"{plan.distribution}, sigma = tolerance / {plan.k:g}"
    )
    noise = "none"
    if plan.noise is not None:
        # Joints with the same noise are listed together: "joints 1, 2, 3 normal (sigma 0.001 deg)".
        groups: dict[str, list[int]] = {}
        for joint, (kind, value) in enumerate(zip(plan.noise.kinds, plan.noise.values, strict=True), start=1):
            if kind == "none":
                continue
            angle = not bool(robot.prismatic[joint - 1])
            shown = math.degrees(value) if angle else value
            what = {"normal": "sigma", "uniform": "half-width", "quantisation": "step"}[kind]
            groups.setdefault(f"{kind} ({what} {format_number(shown)} {'deg' if angle else unit})", []).append(joint)
        noise = "; ".join(
            f"{'joint' if len(joints) == 1 else 'joints'} {', '.join(map(str, joints))} {text}"
            for text, joints in groups.items()
        )
    return (
        f"Robot {robot.name} ({robot.length_unit}); test cube ({how}): centre "
        f"{', '.join(format_number(value) for value in cube.centre)} {unit}, edge {format_number(cube.edge)} {unit}; "
        f"{tool}.",
        f"{result.units.robots} simulated robots (seed {plan.section.seed}), {result.units.cycles} cycles per pose; "
        f"{result.units.evaluations} forward-kinematics evaluations.",
        f"Per-unit deviations ({spread}): {factors}.",
        f"Per-cycle joint noise: {noise}.",
    )


def iso9283_document(result: Iso9283StudyResult, figures: tuple[Figure, ...] | None = None) -> Document:
    """The ISO 9283 report as a :class:`Document`."""
    drawn = iso9283_figures(result) if figures is None else figures
    poses, position, orientation = iso9283_tables(result)
    sentence = iso9283_sentence(result)
    # Only the first letter: str.capitalize would lower-case "AP" and "RP".
    blocks: list = [Paragraph(sentence[0].upper() + sentence[1:] + "."), Bullets(_settings(result))]
    if result.plan.cube.unreachable:
        blocks.append(Heading("Unreachable poses"))
        blocks.append(Bullets(result.plan.cube.unreachable))
    blocks += [Heading("Test cube"), TableBlock(poses)]
    blocks += [Heading("Position accuracy and repeatability"), TableBlock(position)]
    blocks += [FigureBlock(figure) for figure in drawn]
    blocks += [Heading("Orientation"), TableBlock(orientation)]
    blocks.append(
        Paragraph(
            "Simulated, not measured: the commanded pose is the nominal robot's, each cycle adds independent joint "
            "noise to the unit's fixed deviations; no approach path, settling, load or temperature (docs/iso9283.md)."
        )
    )
    return Document(f"robotol ISO 9283 prediction: {result.config.study.name}", tuple(blocks))


def _per_pose(names: tuple[str, ...], values: np.ndarray, scale: float = 1.0) -> dict[str, float]:
    return {name: float(value) * scale for name, value in zip(names, values, strict=True)}


def iso9283_json_data(result: Iso9283StudyResult) -> dict[str, Any]:
    """The prediction as JSON data (lengths in ``length_unit``, angles in degrees); NaN never occurs."""
    statistics, scale, names = result.statistics, _scale(result), result.pose_names
    cube = result.plan.cube
    quantiles = {
        _quantile_name(level): {
            "ap": _per_pose(names, statistics.ap_quantiles[row], scale),
            "rp": _per_pose(names, statistics.rp_quantiles[row], scale),
        }
        for row, level in enumerate(statistics.quantile_levels)
    }

    def limit(value: float | None) -> float | None:
        return None if value is None else value * scale

    return {
        "study": result.config.study.name,
        "robotol_version": result.robotol_version,
        "robot": result.robot.name,
        "length_unit": result.plan.display_unit,
        "angle_unit": "deg",
        "robots": result.units.robots,
        "cycles": result.units.cycles,
        "seed": result.plan.section.seed,
        "evaluations": result.units.evaluations,
        "cube": {
            "centre": (cube.cube.centre * scale).tolist(),
            "edge": cube.cube.edge * scale,
            "from_box": result.plan.cube_from_box,
            "poses": {
                name: (position * scale).tolist() for name, position in zip(cube.names, cube.positions, strict=True)
            },
            "unreachable": list(cube.unreachable),
        },
        "poses": list(names),
        "ap_mean": _per_pose(names, statistics.ap_mean, scale),
        "ap_max": _per_pose(names, statistics.ap_max, scale),
        "rp_mean": _per_pose(names, statistics.rp_mean, scale),
        "rp_max": _per_pose(names, statistics.rp_max, scale),
        "quantiles": quantiles,
        "orientation_accuracy_mean_deg": {
            name: dict(zip(("a", "b", "c"), np.degrees(row).tolist(), strict=True))
            for name, row in zip(names, statistics.orientation_accuracy_mean, strict=True)
        },
        "orientation_repeatability_mean_deg": {
            name: dict(zip(("a", "b", "c"), np.degrees(row).tolist(), strict=True))
            for name, row in zip(names, statistics.orientation_repeatability_mean, strict=True)
        },
        "limits": {"ap": limit(statistics.ap_limit), "rp": limit(statistics.rp_limit)},
        "within": {
            "ap_all_poses": statistics.ap_within_all,
            "rp_all_poses": statistics.rp_within_all,
            "both_all_poses": statistics.both_within_all,
            "ap_per_pose": None if statistics.ap_within is None else _per_pose(names, statistics.ap_within),
            "rp_per_pose": None if statistics.rp_within is None else _per_pose(names, statistics.rp_within),
        },
        "sentence": iso9283_sentence(result),
    }


def _compact(table: ResultTable, levels: tuple[float, ...]) -> ResultTable:
    """The per-pose position table with only the mean, the highest quantile, the maximum and the fractions."""
    top = _quantile_name(max(levels))
    keep = ("pose", "AP mean", f"AP {top}", "AP max", "RP mean", f"RP {top}", "RP max")
    indices = [index for index, column in enumerate(table.columns) if column.name in keep or column.unit == "%"]
    return ResultTable(
        name=table.name,
        title=table.title,
        columns=tuple(table.columns[index] for index in indices),
        rows=tuple(tuple(row[index] for index in indices) for row in table.rows),
        note=table.note,
    )


def iso9283_text(result: Iso9283StudyResult) -> str:
    """Terminal text: the headline, the settings and the per-pose position table (mean, top quantile, max)."""
    position = _compact(iso9283_tables(result)[1], result.statistics.quantile_levels)
    lines = [f"{result.config.study.name}: {iso9283_sentence(result)}"]
    lines += [f"  {line}" for line in _settings(result)]
    lines += [f"  {message}" for message in result.plan.cube.unreachable]
    lines += ["", markdown_table(position).rstrip()]
    return "\n".join(lines)


def iso9283_files(result: Iso9283StudyResult) -> dict[str, bytes]:
    """Every file of the ISO 9283 report, by relative path: JSON, CSV tables, figures, Markdown and HTML."""
    figures = iso9283_figures(result)
    document = iso9283_document(result, figures)
    files = {"iso9283.json": json_text(iso9283_json_data(result)).encode()}
    for table in iso9283_tables(result):
        files[f"{table.name}.csv"] = csv_text(table).encode()
    for figure in figures:
        files[f"{FIGURE_DIRECTORY}/{figure.name}.png"] = figure.png
    files["iso9283.md"] = render_markdown(document, FIGURE_DIRECTORY).encode()
    files["iso9283.html"] = render_html(document).encode()
    return files


def write_files(files: dict[str, bytes], directory: str | os.PathLike[str], *, force: bool = False) -> Path:
    """Write ``files`` (relative path -> bytes) into ``directory`` atomically."""
    with atomic_directory(directory, force=force) as staging:
        for name, content in files.items():
            path = staging / name
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_bytes(content)
    return Path(directory)


def write_iso9283_report(result: Iso9283StudyResult, directory: str | os.PathLike[str], *, force: bool = False) -> Path:
    """Write the ISO 9283 report into ``directory`` atomically (it appears complete or not at all)."""
    return write_files(iso9283_files(result), directory, force=force)
