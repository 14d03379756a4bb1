"""``robotol run STUDY.toml --out DIR [--format json] [--force] [--workers N | --scheduler ADDRESS]``: run a study
and write its report."""

from __future__ import annotations

import argparse
from pathlib import Path

from robotol.atomic import InputFile, check_output_directory
from robotol.cli._arguments import seed
from robotol.cli._engine import add_engine_options, study_executor
from robotol.cli._output import add_format_option, print_json
from robotol.report import findings, progress_for, write_study_report
from robotol.study import StudyFile, load_study, planned_evaluations, read_study, result_to_json_data, run_study


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``run`` subcommand."""
    parser = subparsers.add_parser(
        "run",
        help="run a study file and write its report (results.json, CSV, figures, report.md, report.html)",
        description="Run every estimator and the analysis of a study file, and write the report into DIR "
        "atomically (a failed run leaves no DIR). A progress bar is drawn on stderr when it is a terminal.",
    )
    parser.add_argument("study", help="the study file (TOML); robotol init writes a starter")
    parser.add_argument(
        "--out",
        required=True,
        metavar="DIR",
        help="output directory (must not exist or be empty; never a symbolic link, the current directory, the "
        "directory of the study or robot file, or a parent of any of them)",
    )
    parser.add_argument(
        "--force",
        action="store_true",
        help="replace a non-empty DIR that robotol wrote (only once the run succeeds; see docs/output-safety.md)",
    )
    parser.add_argument(
        "--seed",
        type=seed,
        metavar="N",
        help="Monte Carlo seed, replacing [estimators.montecarlo] seed of the study file (recorded in results.json)",
    )
    add_engine_options(parser)
    add_format_option(parser)
    parser.set_defaults(handler=run_command)


def study_inputs(study: StudyFile) -> list[InputFile]:
    """The files a run of ``study`` reads, which its ``--out`` must not hold: the study file and its robot file."""
    inputs: list[InputFile] = []
    if study.path is not None:
        inputs.append(("the study file", study.path))
    robot_file = study.config.robot.file
    if robot_file is not None:
        # Relative to the study file's directory, as the study resolves it.
        inputs.append(("the robot file", study.base_directory / robot_file))
    return inputs


def run_command(arguments: argparse.Namespace) -> int:
    """Run the study; print a short summary (text) or the results JSON; return the exit code."""
    out = Path(arguments.out)
    # The study is read first: its inputs are what --out must not hold. An output directory that cannot or must
    # not be written is refused before the (possibly long) run, not after it.
    study = read_study(arguments.study)
    if arguments.seed is not None:
        study = study.with_montecarlo_seed(arguments.seed)
    inputs = study_inputs(study)
    check_output_directory(out, force=arguments.force, inputs=inputs)
    progress = progress_for()
    try:
        with study_executor(arguments, planned_evaluations(load_study(study))) as executor:
            result = run_study(study, progress=progress, executor=executor)
    finally:
        if progress is not None:
            progress.close()
    write_study_report(result, out, force=arguments.force)
    if arguments.format == "json":
        print_json(result_to_json_data(result))
        return 0
    counts = ", ".join(f"{name} {count}" for name, count in result.evaluation_counts().items())
    shape = f"{result.design.cases} cases x {len(result.poses.names)} poses"
    print(f"{result.config.study.name}: {shape}; evaluations: {counts}")
    for line in findings(result):
        print(f"  {line}")
    print(f"report: {out / 'report.html'} (also report.md, results.json, CSV tables, figures/)")
    return 0
