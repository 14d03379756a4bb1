"""``robotol paper``: reproduce every table of the paper and write the side-by-side report.

Runs the paper's two study files (shipped in :mod:`robotol.paper`) through the ordinary study pipeline, compares
robotol's numbers with the printed ones and writes ``report.md``, a self-contained ``report.html``,
``results.json`` and ``figures/`` into ``--out`` (default ``paper-report``), atomically: the directory appears
complete or not at all, and an existing non-empty one is refused unless ``--force`` and robotol wrote it.
"""

from __future__ import annotations

import argparse
import sys

from robotol.atomic import atomic_directory, check_output_directory
from robotol.cli._engine import add_engine_options, study_executor
from robotol.cli._output import add_format_option, print_json
from robotol.cli._paper_drawing import drawing_process, drawn_figures, import_frozen


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``paper`` subcommand."""
    from robotol.paper import DEFAULT_SEED

    parser = subparsers.add_parser(
        "paper",
        help="reproduce the paper's tables and write the comparison report",
        description="Reproduce Tables 1-6 of the paper (two-link arm and Rhino robot) with the Taguchi, Monte Carlo "
        "and analytic estimators, compare them with the printed values, explain the paper's anomalies, and write "
        "report.md, report.html, results.json and figures/ into DIR.",
    )
    parser.add_argument("--out", default="paper-report", metavar="DIR", help="output directory (default: paper-report)")
    parser.add_argument(
        "--seed",
        type=int,
        default=DEFAULT_SEED,
        metavar="N",
        help=f"Monte Carlo seed of both studies (default: {DEFAULT_SEED})",
    )
    parser.add_argument(
        "--force",
        action="store_true",
        help="replace a non-empty DIR that robotol wrote (never the current directory or a parent of it; see "
        "docs/output-safety.md)",
    )
    add_engine_options(parser)
    add_format_option(parser)
    parser.set_defaults(handler=run)


def run(arguments: argparse.Namespace) -> int:
    """Run the reproduction and write the report; print a summary (text) or results.json (json)."""
    import_frozen("robotol.paper.report", "robotol.paper.reproduce", "robotol.paper.results_json")
    from robotol.paper.report import paper_summary_text, write_paper_files
    from robotol.paper.reproduce import STUDY_FILES, reproduce_paper, study_path
    from robotol.paper.results_json import paper_results

    # Every refusal of --out comes before any computation (docs/output-safety.md); the shipped study files are the
    # inputs it must not hold.
    inputs = [("the paper's study file", study_path(study)) for study in STUDY_FILES]
    check_output_directory(arguments.out, force=arguments.force, inputs=inputs)
    # The report always has its figures: matplotlib is needed, but not for a refusal.
    with drawing_process(arguments) as drawing:
        # The paper's studies are small (under 10^6 evaluations): without --workers they run in this process.
        with study_executor(arguments, 0) as executor:
            comparison = reproduce_paper(seed=arguments.seed, executor=executor)
        figures = drawn_figures(drawing, comparison)
    # Only the writing happens with the staging directory in place (and the signal handlers installed).
    with atomic_directory(arguments.out, force=arguments.force, inputs=inputs) as staging:
        written = write_paper_files(comparison, staging, figures)
    if arguments.format == "json":
        print_json(paper_results(comparison))
    else:
        sys.stdout.write(paper_summary_text(comparison, arguments.out, len(written)))
    return 0
