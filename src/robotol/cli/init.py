"""``robotol init [--robot NAME] --out study.toml [--force]``: write a commented starter study file."""

from __future__ import annotations

import argparse
import os
from pathlib import Path

from robotol.atomic import check_output_file, write_text_atomic
from robotol.errors import OutputError
from robotol.study import starter_study
from robotol.study.starter import report_directory_name

STARTER_MARKER = "# A robotol study file"
"""How every starter file begins: ``--force`` overwrites only a file that begins so (one ``init`` wrote)."""


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``init`` subcommand."""
    parser = subparsers.add_parser(
        "init",
        help="write a commented starter study file that validates and runs",
        description="Write a commented starter study file for a built-in robot (see robotol robots list).",
    )
    parser.add_argument("--robot", default="planar2", metavar="NAME", help="built-in robot (default: planar2)")
    parser.add_argument(
        "--out",
        required=True,
        metavar="FILE",
        help="the study file to write (e.g. study.toml); a directory, or a path ending in '/', is an error (write "
        "DIR/study.toml); its parent directory must exist",
    )
    parser.add_argument(
        "--force",
        action="store_true",
        help=f"overwrite an existing starter file (only one that robotol init wrote: it begins {STARTER_MARKER!r})",
    )
    parser.set_defaults(handler=init_command)


def _study_path(out: str, robot: str, *, force: bool) -> Path:
    """The file ``--out`` names, checked before anything is written (``robotol.atomic.check_output_file``).

    A directory (existing, or written with a trailing slash) is an error; so is the robot file given as
    ``--robot``, and, even with ``--force``, an existing file that ``init`` did not write.
    """
    target = Path(out)
    example = target / "study.toml"
    if out.endswith(("/", os.sep)):
        raise OutputError(f"{out}: ends in '/', a directory; --out names the study file to write (e.g. {example})")
    if os.path.isdir(target) and not os.path.islink(target):
        raise OutputError(
            f"{out or repr(out)}: is a directory, expected a file path; --out names the study file to write "
            f"(e.g. {example})"
        )
    # A --robot naming an existing file is read; it is not a built-in robot's name.
    inputs = [("the robot file --robot names", robot)] if os.path.lexists(robot) else []
    return check_output_file(target, force=force, inputs=inputs, marker=STARTER_MARKER)


def init_command(arguments: argparse.Namespace) -> int:
    """Write the starter file; refuse to overwrite unless ``--force`` (and then only a file ``init`` wrote)."""
    target = _study_path(arguments.out, arguments.robot, force=arguments.force)
    text = starter_study(arguments.robot, file_name=target.name)
    write_text_atomic(target, text)
    print(f"wrote {target} (robot {arguments.robot}); next: robotol validate {target}, then")
    print(f"  robotol run {target} --out {report_directory_name(target.name)}")
    return 0
