"""``robotol paper``: reproduce every table of the paper and write the side-by-side report.

Runs the paper's two study files (shipped in :mod:`robotol.paper`) through the ordinary study pipeline, compares
robotol's numbers with the printed ones and writes ``report.md``, a self-contained ``report.html``,
``results.json`` and ``figures/`` into ``--out`` (default ``paper-report``), atomically: the directory appears
complete or not at all, and an existing non-empty one is refused unless ``--force`` and robotol wrote it.
"""

from __future__ import annotations

import argparse
import gc
import importlib
import sys
from typing import Any

from robotol.atomic import atomic_directory, check_output_directory
from robotol.cli._engine import add_engine_options, machine_cores, study_executor
from robotol.cli._output import add_format_option, print_json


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


def _import_frozen(*modules: str) -> None:
    """Import ``modules`` with the cyclic garbage collector paused, then freeze what is imported.

    The command's imports (numpy, scipy.special, the pydantic models, matplotlib) leave about 10^5 long-lived
    objects and no garbage. In the collector's generations every full collection of the run would walk them
    again, about a tenth of a second over one run; frozen, they are skipped, and the run's own garbage is
    collected as usual.
    """
    enabled = gc.isenabled()
    gc.disable()
    try:
        for module in modules:
            importlib.import_module(module)
    finally:
        gc.freeze()
        if enabled:
            gc.enable()


# The report's six figures take longer to draw than the studies take to run. With a second core, a forked process
# draws the first two (the largest) while this one draws the rest; the child inherits the comparison from this
# module (nothing large is pickled, only the PNG bytes come back), and the bytes are the same wherever drawn.
_CHILD_FIGURES = (0, 1)
_SHARED: dict[str, Any] = {}


def _draw_shared(indices: tuple[int, ...]) -> tuple[Any, ...]:
    from robotol.paper.figures import paper_figures

    return paper_figures(_SHARED["comparison"], indices)


def _drawn_figures(arguments: argparse.Namespace, comparison: Any) -> tuple[Any, ...] | None:
    """The report's figures, drawn on two cores when there are two and the options allow it; None: draw them here."""
    # Imported here: every `robotol ... --help` imports this module to register the command.
    import concurrent.futures
    import multiprocessing

    from robotol.paper.figures import FIGURE_COUNT, paper_figures

    local = getattr(arguments, "scheduler", None) is None and getattr(arguments, "workers", None) != 1
    if not local or machine_cores() < 2 or "fork" not in multiprocessing.get_all_start_methods():
        return None
    _SHARED["comparison"] = comparison
    try:
        with concurrent.futures.ProcessPoolExecutor(1, mp_context=multiprocessing.get_context("fork")) as pool:
            future = pool.submit(_draw_shared, _CHILD_FIGURES)
            mine = paper_figures(comparison, [index for index in range(FIGURE_COUNT) if index not in _CHILD_FIGURES])
            try:
                theirs = future.result()
            except concurrent.futures.process.BrokenProcessPool:  # the child died: draw its figures here
                theirs = paper_figures(comparison, _CHILD_FIGURES)
    finally:
        _SHARED.clear()
    return (*theirs, *mine)


def run(arguments: argparse.Namespace) -> int:
    """Run the reproduction and write the report; print a summary (text) or results.json (json)."""
    _import_frozen("robotol.paper.report", "robotol.paper.reproduce", "robotol.paper.results_json")
    from robotol.paper.report import paper_summary_text, write_paper_files
    from robotol.paper.reproduce import STUDY_FILES, reproduce_paper, study_path
    from robotol.paper.results_json import paper_results

    # Every refusal of --out comes before any computation (docs/output-safety.md); the shipped study files are the
    # inputs it must not hold.
    inputs = [("the paper's study file", study_path(study)) for study in STUDY_FILES]
    check_output_directory(arguments.out, force=arguments.force, inputs=inputs)
    # The report always has its figures: matplotlib is needed, but not for a refusal.
    _import_frozen("matplotlib.figure", "matplotlib.backends.backend_agg")
    # The paper's studies are small (under 10^6 evaluations): without --workers they run in this process.
    with study_executor(arguments, 0) as executor:
        comparison = reproduce_paper(seed=arguments.seed, executor=executor)
    figures = _drawn_figures(arguments, comparison)
    # Only the writing happens with the staging directory in place (and the signal handlers installed).
    with atomic_directory(arguments.out, force=arguments.force, inputs=inputs) as staging:
        written = write_paper_files(comparison, staging, figures)
    if arguments.format == "json":
        print_json(paper_results(comparison))
    else:
        sys.stdout.write(paper_summary_text(comparison, arguments.out, len(written)))
    return 0
