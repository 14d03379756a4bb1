"""``robotol validate STUDY.toml [--workers N] [--format json]``: check a study file without running it, and
estimate its run time on N workers."""

from __future__ import annotations

import argparse

from robotol.cli._engine import add_engine_options, chosen_workers
from robotol.cli._output import add_format_option, print_json
from robotol.evaluate.budget import DEFAULT_MEMORY_BYTES
from robotol.study import load_study, planned_evaluations
from robotol.study.run_time import estimate_run_time


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``validate`` subcommand."""
    parser = subparsers.add_parser(
        "validate",
        help="check a study file (schema, robot, poses, designs) without running it",
        description="Validate a study file: the schema, the robot, inverse kinematics of Cartesian targets, the "
        "inner and outer designs and the analysis terms. Prints one OK line, or one error line (exit 2).",
    )
    parser.add_argument("study", help="the study file (TOML)")
    add_engine_options(parser, scheduler=False)
    add_format_option(parser)
    parser.set_defaults(handler=validate_command)


def validate_command(arguments: argparse.Namespace) -> int:
    """Validate; print the one-line summary; return the exit code (errors raise and exit 2)."""
    resolved = load_study(arguments.study)
    config = resolved.study.config
    run_time = estimate_run_time(resolved, chosen_workers(arguments, planned_evaluations(resolved)))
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
        "planned_evaluations": planned_evaluations(resolved),
        "memory_budget_bytes": DEFAULT_MEMORY_BYTES,
        "workers": run_time.workers,
        "evaluations_per_second": run_time.rate,
        "estimated_seconds": run_time.seconds,
    }
    if arguments.format == "json":
        print_json(summary)
        return 0
    print(
        f"OK {arguments.study}: study {config.study.name!r}, robot {resolved.robot.name}, "
        f"{resolved.poses.count} pose(s), {len(resolved.factors)} factors, {resolved.inner.cases} cases "
        f"({resolved.inner.array.name} x {resolved.noise.array.name}), responses {', '.join(resolved.responses)}, "
        f"estimators {', '.join(resolved.estimators)}, {planned_evaluations(resolved)} evaluations planned "
        f"(about {_duration(run_time.seconds)} on {run_time.workers} worker(s) at {run_time.rate:.3g} evaluations/s "
        f"each; memory budget {DEFAULT_MEMORY_BYTES // 2**20} MiB per worker)"
    )
    return 0


def _duration(seconds: float) -> str:
    """A run time in words: seconds, minutes or hours."""
    if seconds < 90:
        return f"{max(seconds, 0.1):.2g} s"
    if seconds < 5400:
        return f"{seconds / 60:.2g} min"
    return f"{seconds / 3600:.2g} h"
