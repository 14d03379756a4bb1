"""``robotol run STUDY.toml --out DIR [--format json] [--force]``: run a study and write its report."""

from __future__ import annotations

import argparse
import os
import tempfile
from collections.abc import Sequence
from pathlib import Path

from robotol.cli._arguments import seed
from robotol.cli._output import add_format_option, print_json
from robotol.errors import OutputError
from robotol.report import findings, progress_for, write_study_report
from robotol.study import read_study, result_to_json_data, run_study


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
        help="output directory (must not exist or be empty; never the current directory, the study file's "
        "directory or a parent of either)",
    )
    parser.add_argument("--force", action="store_true", help="replace a non-empty DIR (only once the run succeeds)")
    parser.add_argument(
        "--seed",
        type=seed,
        metavar="N",
        help="Monte Carlo seed, replacing [estimators.montecarlo] seed of the study file (recorded in results.json)",
    )
    add_format_option(parser)
    parser.set_defaults(handler=run_command)


def check_output_directory(out: Path, *, force: bool, keep: Sequence[Path] = ()) -> None:
    """Refuse an output directory that cannot or must not be written, before any work; raises :class:`OutputError`.

    Refused: a name that is not UTF-8; an existing file; a non-empty directory without ``force``; a parent that
    is missing, is not a directory or cannot be written (a temporary directory is created in it and removed, as
    the atomic write will do); and, even with ``force``, the current directory or one of its parents, or a
    directory holding any of ``keep`` (the study file: ``--out`` must not be its directory or any parent of it),
    since replacing it would delete the user's files.
    """
    try:
        str(out).encode("utf-8")
    except UnicodeEncodeError:
        # Bytes that are not UTF-8 arrive as surrogates; the report's messages and links could not print them.
        raise OutputError(
            f"--out {os.fsencode(out)!r}: the directory name is not valid UTF-8; choose a UTF-8 name"
        ) from None
    if out.exists() and not out.is_dir():
        raise OutputError(f"{out}: exists and is not a directory")
    if out.is_dir() and any(out.iterdir()) and not force:
        raise OutputError(f"{out}: directory exists and is not empty (use --force to replace it)")
    target = _absolute(out)
    working = _absolute(Path.cwd())
    if target == working or target in working.parents:
        raise OutputError(f"{out}: is the current directory or one of its parents; choose a new output directory")
    for path in keep:
        # Both the path as given and its target when it is a symbolic link: replacing either directory loses it.
        for location in {Path(os.path.abspath(path)), _absolute(path)}:
            if target in location.parents:
                raise OutputError(
                    f"{out}: holds the study file {path}; --out must be a new directory, not the study file's "
                    "directory or one of its parents"
                )
    _check_parent(out)


def _check_parent(out: Path) -> None:
    """Refuse ``out`` when its parent is missing, not a directory, or not writable (probed as the write will be)."""
    parent = out.parent if str(out.parent) else Path(".")
    if not parent.is_dir():
        what = " (it is a file)" if parent.exists() else ""
        raise OutputError(
            f"{out}: the parent directory {parent} does not exist{what}; create it or choose another --out"
        )
    try:
        # The same kind of name the atomic write stages into: also catches a name too long for the file system.
        probe = tempfile.mkdtemp(prefix=f".{out.name}.", suffix=".tmp", dir=parent)
    except OSError as error:
        raise OutputError(f"{out}: cannot write in {parent}: {error.strerror or error}") from None
    os.rmdir(probe)


def _absolute(path: Path) -> Path:
    """``path`` made absolute with symbolic links resolved (it need not exist)."""
    try:
        return path.resolve()
    except (OSError, RuntimeError):
        # A symbolic-link loop: the normalised path still compares correctly with real directories.
        return Path(os.path.abspath(path))


def run_command(arguments: argparse.Namespace) -> int:
    """Run the study; print a short summary (text) or the results JSON; return the exit code."""
    out = Path(arguments.out)
    # Refuse an output directory that cannot or must not be replaced before the (possibly long) run, not after it.
    check_output_directory(out, force=arguments.force, keep=[Path(arguments.study)])
    study = read_study(arguments.study)
    if arguments.seed is not None:
        study = study.with_montecarlo_seed(arguments.seed)
    progress = progress_for()
    try:
        result = run_study(study, progress=progress)
    finally:
        # Also on Ctrl-C: the bar's line is ended before the interruption is reported.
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
