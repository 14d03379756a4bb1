"""``robotol init [--robot NAME | --robot FILE.urdf [--base LINK --tip LINK]] --out study.toml [--force]``: write a
commented starter study file."""

from __future__ import annotations

import argparse
import os
from pathlib import Path

from robotol.atomic import check_output_file, write_text_atomic
from robotol.cli.robots import add_chain_options
from robotol.errors import OutputError

STARTER_MARKER = "# A robotol study file"
"""How every starter file begins: ``--force`` overwrites only a file that begins so (one ``init`` wrote)."""


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``init`` subcommand."""
    parser = subparsers.add_parser(
        "init",
        help="write a commented starter study file that validates and runs",
        description="Write a commented starter study file for a built-in robot (see robotol robots list), or for "
        "the chain of a URDF file with joint-placement factors.",
    )
    parser.add_argument(
        "--robot",
        default="planar2",
        metavar="NAME",
        help="built-in robot (default: planar2), or a URDF file (FILE.urdf)",
    )
    add_chain_options(parser)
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
    from robotol.kinematics.robot_file import is_urdf_path
    from robotol.report.starter import report_directory_name, starter_study, starter_urdf_study

    target = _study_path(arguments.out, arguments.robot, force=arguments.force)
    if is_urdf_path(arguments.robot):
        # The study file names the URDF relative to itself, so that both can move together.
        reference = Path(os.path.relpath(Path(arguments.robot).resolve(), target.resolve().parent)).as_posix()
        text = starter_urdf_study(
            arguments.robot,
            reference=reference,
            base_link=arguments.base,
            tip_link=arguments.tip,
            file_name=target.name,
        )
    else:
        if arguments.base is not None or arguments.tip is not None:
            raise OutputError(f"--base and --tip apply to a URDF robot (--robot FILE.urdf); got {arguments.robot}")
        text = starter_study(arguments.robot, file_name=target.name, study_directory=target.parent)
    write_text_atomic(target, text)
    print(f"wrote {target} (robot {arguments.robot}); next: robotol validate {target}, then")
    print(f"  robotol run {target} --out {report_directory_name(target.name)}")
    return 0
