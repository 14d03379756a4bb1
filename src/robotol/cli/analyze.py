"""``robotol analyze DATA.csv --array NAME --factors A,B,C``: Taguchi analysis of measured data.

DATA.csv has one row per run of the (inner) array and one column per repeated measurement (format in
``robotol.analysis.measured``). Factors go on the array's columns 1, 2, 3, ... in order unless ``--columns`` gives
them (1-based); the output lists the effects that share a column with a two-factor interaction (``aliases``).
``--array full-factorial`` uses the full factorial of ``--levels`` (default 2 levels per factor),
first factor slowest. Interactions are computed from the level table directly (any balanced design); an interaction
aliased with another term is refused with a one-line error.

The ANOVA is run on the per-run S/N (Taguchi's analysis) unless ``--anova-on raw`` asks for the raw responses
(replicates as error). Levels are shown 1-based, as in Taguchi's tables.

A shell over :func:`robotol.study.measured.analyze_measurements` (the analysis) and
:func:`robotol.report.analysis_text.measured_document` (its JSON document): it parses the flags and prints.
"""

from __future__ import annotations

import argparse

from robotol.cli._arguments import number
from robotol.cli._output import add_format_option, print_json
from robotol.errors import DesignError
from robotol.files import parse_integer
from robotol.options import MEASURED_DATA, SN_KINDS


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``analyze`` subcommand."""
    parser = subparsers.add_parser(
        "analyze",
        help="analyse measured data: S/N per run, response table, ANOVA with interactions and pooling",
        description="Taguchi analysis of measured data: one CSV row per run of the array, one column per repeated "
        "measurement (header row optional).",
    )
    parser.add_argument("data", metavar="DATA.csv", help="measured data: one row per run, one column per repeat")
    parser.add_argument(
        "--array",
        required=True,
        metavar="NAME",
        help="orthogonal array (L4, L8, L9, L18, ... or L8(2^7)), or 'full-factorial' with --levels",
    )
    parser.add_argument("--factors", required=True, metavar="A,B,C", help="factor names, comma-separated")
    parser.add_argument("--columns", metavar="1,2,4", help="1-based array column of each factor (default 1, 2, 3, ...)")
    parser.add_argument(
        "--levels", metavar="2,2,3", help="level count of each factor for --array full-factorial (default 2 each)"
    )
    parser.add_argument(
        "--interactions", action="append", default=[], metavar="AxB", help="interactions (comma-separated or repeated)"
    )
    parser.add_argument("--sn", choices=SN_KINDS, default="smaller", help="S/N kind (default: smaller)")
    parser.add_argument(
        "--pool",
        action="append",
        default=[],
        metavar="TERMS",
        help="terms to pool into error (comma-separated), or 'auto' for the pool-up rule",
    )
    parser.add_argument(
        "--anova-on",
        choices=MEASURED_DATA,
        default="sn",
        help="ANOVA of the per-run S/N (default) or of the raw responses",
    )
    parser.add_argument("--alpha", type=number, default=0.05, help="significance level (default 0.05)")
    add_format_option(parser)
    parser.set_defaults(handler=_run)


def _split(items: list[str]) -> list[str]:
    return [part.strip() for item in items for part in item.split(",") if part.strip()]


def _integers(text: str, what: str) -> list[int]:
    try:
        return [parse_integer(part) for part in text.split(",") if part.strip()]
    except ValueError:
        raise DesignError(f"{what} {text!r}: expected comma-separated whole numbers") from None


def _design_options(arguments: argparse.Namespace, factors: list[str]) -> dict:
    """``columns`` and ``levels`` from their flags, each refused where it does not apply (in the flags' words)."""
    from robotol.study.measured import FULL_FACTORIAL_NAMES

    if arguments.array.lower() in FULL_FACTORIAL_NAMES:
        if arguments.columns:
            raise DesignError("--columns does not apply to --array full-factorial (one column per factor)")
        levels = _integers(arguments.levels, "--levels") if arguments.levels else None
        if levels is not None and len(levels) != len(factors):
            raise DesignError(f"--levels {arguments.levels!r} gives {len(levels)} counts for {len(factors)} factors")
        return {"levels": levels}
    if arguments.levels:
        raise DesignError("--levels applies only to --array full-factorial; an array fixes its own levels")
    if not arguments.columns:
        return {}
    columns = _integers(arguments.columns, "--columns")
    if len(columns) != len(factors):
        raise DesignError(f"--columns {arguments.columns!r} gives {len(columns)} columns for {len(factors)} factors")
    if len(set(columns)) != len(columns):
        raise DesignError(f"--columns {arguments.columns!r} assigns one column to two factors")
    return {"columns": columns}


def _run(arguments: argparse.Namespace) -> int:
    from robotol.report.analysis_text import analysis_text, measured_document
    from robotol.study.measured import analyze_measurements

    factors = _split([arguments.factors])
    if not factors:
        raise DesignError("--factors is empty; give the factor names, comma-separated")
    pool = _split(arguments.pool)
    result = analyze_measurements(
        arguments.data,
        array=arguments.array,
        factors=factors,
        **_design_options(arguments, factors),
        interactions=_split(arguments.interactions),
        sn=arguments.sn,
        pool=[item for item in pool if item != "auto"],
        auto_pool="auto" in pool,
        anova_on=arguments.anova_on,
        alpha=arguments.alpha,
    )
    document = measured_document(result)
    if arguments.format == "json":
        print_json(document)
    else:
        print(analysis_text(document))
    return 0
