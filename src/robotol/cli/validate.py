"""``robotol validate STUDY.toml [--format json]``: check a study file without running it."""

from __future__ import annotations

import argparse

from robotol.cli._output import add_format_option, print_json
from robotol.study import load_study, planned_evaluations


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``validate`` subcommand."""
    parser = subparsers.add_parser(
        "validate",
        help="check a study file (schema, robot, poses, designs) without running it",
        description="Validate a study file: the schema, the robot, inverse kinematics of Cartesian targets, the "
        "inner and outer designs and the analysis terms. Prints one OK line (then a note per factor with no "
        "first-order effect or redundant with others), or one error line (exit 2).",
    )
    parser.add_argument("study", help="the study file (TOML)")
    add_format_option(parser)
    parser.set_defaults(handler=validate_command)


def validate_command(arguments: argparse.Namespace) -> int:
    """Validate; print the one-line summary; return the exit code (errors raise and exit 2)."""
    resolved = load_study(arguments.study)
    config = resolved.study.config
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
        "no_effect": list(resolved.identifiability.no_effect),
        "redundant": [list(group) for group in resolved.identifiability.redundant],
    }
    if arguments.format == "json":
        print_json(summary)
        return 0
    print(
        f"OK {arguments.study}: study {config.study.name!r}, robot {resolved.robot.name}, "
        f"{resolved.poses.count} pose(s), {len(resolved.factors)} factors, {resolved.inner.cases} cases "
        f"({resolved.inner.array.name} x {resolved.noise.array.name}), responses {', '.join(resolved.responses)}, "
        f"estimators {', '.join(resolved.estimators)}, {planned_evaluations(resolved)} evaluations planned"
    )
    for line in resolved.identifiability.lines(resolved.factor_labels):
        print(f"note: {line}")
    return 0
