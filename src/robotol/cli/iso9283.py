"""``robotol iso9283 STUDY.toml [--out DIR] [--format json] [--force]``: ISO 9283 AP and RP predicted from a study.

Runs the study's ``[iso9283]`` section (:func:`robotol.study.iso9283.run_iso9283`): a population of simulated
robots, each with fixed deviations drawn from the tolerances, visits the five poses of the test cube ``cycles``
times with per-cycle joint noise. Prints the headline sentence and the per-pose table (or, with
``--format json``, the JSON document of :func:`robotol.report.iso9283_report.iso9283_json_data`); with ``--out``
also writes iso9283.json, CSV tables, figures, iso9283.md and iso9283.html into DIR atomically.

Exit status 2 with a one-line message for a study without ``[iso9283]`` and for any bad value in it.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from robotol.atomic import check_output_directory
from robotol.cli._output import add_format_option, print_json
from robotol.cli.run import study_inputs
from robotol.study.config.reading import read_study_bytes


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``iso9283`` subcommand."""
    parser = subparsers.add_parser(
        "iso9283",
        help="ISO 9283 pose accuracy (AP) and repeatability (RP) predicted from the study's [iso9283] section",
        description="Simulate a population of robots built to the study's tolerances, each visiting the five "
        "poses of an ISO 9283 test cube with per-cycle joint noise, and report AP and RP per pose, their "
        "distributions and the fraction of robots within the datasheet limits.",
    )
    parser.add_argument("study", metavar="study.toml", help="a study file with an [iso9283] section")
    parser.add_argument(
        "--out", metavar="DIR", help="also write the report into DIR (must not exist or be empty, as for run)"
    )
    parser.add_argument("--force", action="store_true", help="replace a non-empty DIR (only once the run succeeds)")
    add_format_option(parser)
    parser.set_defaults(handler=_run)


def _run(arguments: argparse.Namespace) -> int:
    out = None if arguments.out is None else Path(arguments.out)
    # A missing or unreadable study file is refused before the pipeline's imports.
    read_study_bytes(arguments.study)
    from robotol.report import progress_for
    from robotol.report.iso9283_report import iso9283_files, iso9283_json_data, iso9283_text, write_files
    from robotol.study import read_study
    from robotol.study.iso9283 import run_iso9283

    # The study is read first: its inputs are what --out must not hold; --out is checked before the run.
    study = read_study(arguments.study)
    if out is not None:
        check_output_directory(out, force=arguments.force, inputs=study_inputs(study))
    progress = progress_for()
    if progress is not None:
        progress.label = "robots"
    try:
        result = run_iso9283(study, progress=progress)
    finally:
        if progress is not None:
            progress.close()
    if out is not None:
        write_files(iso9283_files(result), out, force=arguments.force)
    if arguments.format == "json":
        print_json(iso9283_json_data(result))
    else:
        print(iso9283_text(result))
        if out is not None:
            print(f"report: {out / 'iso9283.html'} (also iso9283.md, iso9283.json, CSV tables, figures/)")
    return 0
