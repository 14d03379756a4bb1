"""``robotol run STUDY.toml --out DIR [--format json] [--force] [--workers N | --scheduler ADDRESS]``: run a study
and write its report."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TYPE_CHECKING

from robotol.atomic import InputFile, check_output_directory
from robotol.cli._arguments import seed
from robotol.cli._engine import add_engine_options, study_executor
from robotol.cli._output import add_format_option, print_json
from robotol.study.config.reading import read_study_bytes

if TYPE_CHECKING:
    from robotol.study import StudyFile


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``run`` subcommand."""
    parser = subparsers.add_parser(
        "run",
        help="run a study file and write its report (results.json, CSV, figures, report.md, report.html)",
        description="Run every estimator and the analysis of a study file, and write the report into DIR "
        "atomically (a failed or interrupted run leaves no DIR). Progress goes to stderr: a bar on a terminal, "
        "else a line per chunk of work at most every 5 s (a short run prints none). Ctrl-C stops the run cleanly "
        "(exit 130, no DIR; with --force the old DIR stays as it was).",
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
    # A missing or unreadable study file is refused before the pipeline's imports (about a second).
    read_study_bytes(arguments.study)
    from robotol.report import findings, progress_for, write_study_report
    from robotol.report.iso9283_report import iso9283_files, iso9283_json_data, iso9283_sentence
    from robotol.study import load_study, planned_evaluations, read_study, result_to_json_data, run_study
    from robotol.study.iso9283 import run_iso9283
    from robotol.study.pipeline import gains_from_compiled_chain

    # The study is read first: its inputs are what --out must not hold. An output directory that cannot or must
    # not be written is refused before the (possibly long) run, not after it.
    study = read_study(arguments.study)
    if arguments.seed is not None:
        study = study.with_montecarlo_seed(arguments.seed)
    inputs = study_inputs(study)
    check_output_directory(out, force=arguments.force, inputs=inputs)
    progress = progress_for()
    try:
        resolved = load_study(study)
        planned = planned_evaluations(resolved)
        compiled = gains_from_compiled_chain(resolved, planned)
        with study_executor(arguments, planned, compiled_chain=compiled) as executor:
            result = run_study(resolved, progress=progress, executor=executor)
    finally:
        # Also on Ctrl-C: the bar's line is ended before the interruption is reported.
        progress.close()
    # The [iso9283] prediction is computed and rendered before anything is written, so that its failure leaves no DIR.
    iso9283 = None if result.config.iso9283 is None else run_iso9283(resolved)
    extra = {} if iso9283 is None else {f"iso9283/{name}": data for name, data in iso9283_files(iso9283).items()}
    write_study_report(result, out, force=arguments.force, extra_files=extra)
    if arguments.format == "json":
        data = result_to_json_data(result)
        if iso9283 is not None:
            data["iso9283"] = iso9283_json_data(iso9283)
        print_json(data)
        return 0
    counts = ", ".join(f"{name} {count}" for name, count in result.evaluation_counts().items())
    shape = f"{result.design.cases} cases x {len(result.poses.names)} poses"
    print(f"{result.config.study.name}: {shape}; evaluations: {counts}")
    for line in findings(result):
        print(f"  {line}")
    if result.optimization is not None:
        from robotol.report.optimize_text import optimization_lines

        # The answer (or why there is none); the target and method are in the report's section.
        print(f"  [optimize] {optimization_lines(result.optimization)[2]}")
    if iso9283 is not None:
        print(f"  ISO 9283: {iso9283_sentence(iso9283)} (report: {out / 'iso9283' / 'iso9283.html'})")
    print(f"report: {out / 'report.html'} (also report.md, results.json, CSV tables, figures/)")
    return 0
