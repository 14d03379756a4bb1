"""``robotol validate STUDY.toml [--workers N] [--format json]``: check a study file without running it, and
estimate its run time on N workers."""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING

from robotol.cli._engine import add_engine_options, chosen_workers
from robotol.cli._output import add_format_option, print_json
from robotol.study.config.reading import read_study_bytes

if TYPE_CHECKING:
    from robotol.study.planning import RunPlan


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``validate`` subcommand."""
    parser = subparsers.add_parser(
        "validate",
        help="check a study file (schema, robot, poses, designs) without running it",
        description="Validate a study file: the schema, the robot, inverse kinematics of Cartesian targets, the "
        "inner and outer designs and the analysis terms. Prints one OK line (with the planned evaluations, the "
        "memory budget and, above 10^8 evaluations or with --workers, the run time on the workers estimated by a "
        "short calibration; then a line per pose set), or one error line (exit 2).",
    )
    parser.add_argument("study", help="the study file (TOML)")
    add_engine_options(parser, scheduler=False)
    add_format_option(parser)
    parser.set_defaults(handler=validate_command)


def validate_command(arguments: argparse.Namespace) -> int:
    """Validate; print the one-line summary; return the exit code (errors raise and exit 2)."""
    # A missing or unreadable study file is refused before the pipeline's imports (about a second).
    read_study_bytes(arguments.study)
    from robotol.report.metric_text import rpy_warning_lines
    from robotol.study import load_study, planned_evaluations
    from robotol.study.planning import plan_run
    from robotol.study.rpy_check import inflated_rpy_poses

    resolved = load_study(arguments.study)
    config = resolved.study.config
    # The time is estimated for a long study, or for any study when --workers asks about its workers.
    workers = chosen_workers(arguments, planned_evaluations(resolved))
    plan = plan_run(resolved, workers=workers, estimate_time=True if arguments.workers is not None else None)
    summary = {
        "valid": True,
        "study": config.study.name,
        "robot": resolved.robot.name,
        "poses": resolved.poses.count,
        "factors": len(resolved.factors),
        "cases": resolved.inner.cases,
        "inner_array": resolved.inner.array.name,
        "outer_array": resolved.noise.array.name,
        "responses": list(resolved.responses),
        "estimators": list(resolved.estimators),
        "planned_evaluations": plan.evaluations,
        "memory_budget_bytes": plan.memory_bytes,
        "workers": plan.workers,
        "evaluations_per_second": plan.rate,
        "estimated_seconds": plan.seconds,
        "estimate_basis": plan.basis,
        "unreachable_points": sum(len(pose_set.unreachable_names) for pose_set in resolved.pose_sets),
        "pose_sets": [
            {
                "name": pose_set.prefix,
                "space": pose_set.space,
                "method": pose_set.method,
                "points": pose_set.generated,
                "poses": pose_set.count,
                "unreachable": list(pose_set.unreachable_names),
            }
            for pose_set in resolved.pose_sets
        ],
        "no_effect": list(resolved.identifiability.no_effect),
        "redundant": [list(group) for group in resolved.identifiability.redundant],
    }
    # Poses where the "rpy" orientation metric overstates the error (near pitch = +-90 deg).
    flagged = inflated_rpy_poses(resolved.poses.names, resolved.nominal_rpy_deg, resolved.rpy_inflation)
    if resolved.rpy_inflation is not None:
        summary["rpy_warnings"] = [
            {
                "pose": item.pose,
                "pitch_deg": item.pitch_deg,
                "margin_deg": item.margin_deg,
                "inflation": item.inflation,
            }
            for item in flagged
        ]
    if arguments.format == "json":
        print_json(summary)
        return 0
    print(
        f"OK {arguments.study}: study {config.study.name!r}, robot {resolved.robot.name}, "
        f"{resolved.poses.count} pose(s), {len(resolved.factors)} factors, {resolved.inner.cases} cases "
        f"({resolved.inner.array.name} x {resolved.noise.array.name}), responses {', '.join(resolved.responses)}, "
        f"estimators {', '.join(resolved.estimators)}, {plan.evaluations} evaluations planned; {_plan_text(plan)}"
    )
    for line in rpy_warning_lines(flagged):
        print(f"warning: {line}")
    for pose_set in resolved.pose_sets:
        left_out = len(pose_set.unreachable_names)
        unreachable = f", {left_out} unreachable left out ({_listed(pose_set.unreachable_names)})" if left_out else ""
        print(
            f"  pose set {pose_set.prefix!r}: {pose_set.space} {pose_set.method}, {pose_set.generated} points, "
            f"{pose_set.count} poses{unreachable}"
        )
    for line in resolved.identifiability.lines(resolved.factor_labels):
        print(f"note: {line}")
    return 0


def _listed(names: tuple[str, ...], most: int = 5) -> str:
    shown = ", ".join(names[:most])
    return shown if len(names) <= most else f"{shown} and {len(names) - most} more"


def _plan_text(plan: RunPlan) -> str:
    """The run's cost in one line: memory budget and, for a long run, the estimated time and how it was found."""
    memory = f"memory budget {plan.memory_bytes / 2**20:g} MiB per worker"
    if plan.seconds is None:
        return memory
    return f"{memory}; estimated run time {_duration(plan.seconds)} on {plan.workers} worker(s) ({plan.basis})"


def _duration(seconds: float) -> str:
    from robotol.report.format import format_number

    if seconds < 120:
        return f"{format_number(seconds, 2)} s"
    if seconds < 7200:
        return f"{format_number(seconds / 60, 2)} min"
    return f"{format_number(seconds / 3600, 3)} h"
