"""``robotol analyze DATA.csv --array NAME --factors A,B,C``: Taguchi analysis of measured data.

DATA.csv has one row per run of the (inner) array and one column per repeated measurement (format in
``robotol.analysis.measured``). Factors go on the array's columns 1, 2, 3, ... in order unless ``--columns`` gives
them (1-based); the output lists the effects that share a column with a two-factor interaction (``aliases``).
``--array full-factorial`` uses the full factorial of ``--levels`` (default 2 levels per factor),
first factor slowest. Interactions are computed from the level table directly (any balanced design); an interaction
aliased with another term is refused with a one-line error.

The ANOVA is run on the per-run S/N (Taguchi's analysis) unless ``--anova-on raw`` asks for the raw responses
(replicates as error). Levels are shown 1-based, as in Taguchi's tables.
"""

from __future__ import annotations

import argparse
import math
from typing import TYPE_CHECKING

from robotol.cli._arguments import number
from robotol.cli._output import add_format_option, print_json
from robotol.errors import DesignError
from robotol.files import parse_integer
from robotol.options import MEASURED_DATA, SN_KINDS

if TYPE_CHECKING:
    import numpy as np

FULL_FACTORIAL_NAMES = ("full-factorial", "full")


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


def _level_table(arguments: argparse.Namespace, factors: list[str]) -> tuple[str, np.ndarray, list[int] | None]:
    from robotol.design import full_factorial, get_array

    if arguments.array.lower() in FULL_FACTORIAL_NAMES:
        if arguments.columns:
            raise DesignError("--columns does not apply to --array full-factorial (one column per factor)")
        levels = _integers(arguments.levels, "--levels") if arguments.levels else [2] * len(factors)
        if len(levels) != len(factors):
            raise DesignError(f"--levels {arguments.levels!r} gives {len(levels)} counts for {len(factors)} factors")
        array = full_factorial(levels)
        return array.name, array.table, None
    if arguments.levels:
        raise DesignError("--levels applies only to --array full-factorial; an array fixes its own levels")
    array = get_array(arguments.array)
    columns = _integers(arguments.columns, "--columns") if arguments.columns else list(range(1, len(factors) + 1))
    if len(columns) != len(factors):
        raise DesignError(f"--columns {arguments.columns!r} gives {len(columns)} columns for {len(factors)} factors")
    bad = [column for column in columns if not 1 <= column <= array.columns]
    if bad:
        raise DesignError(f"column {bad[0]} is not a column of {array.name} (1 .. {array.columns})")
    if len(set(columns)) != len(columns):
        raise DesignError(f"--columns {arguments.columns!r} assigns one column to two factors")
    return array.name, array.table[:, [column - 1 for column in columns]], columns


def _aliases(arguments: argparse.Namespace, factors: list[str], columns: list[int] | None) -> list[dict] | None:
    """The effects that share columns with unrequested two-factor interactions (None for a full factorial)."""
    if columns is None:
        return None
    from robotol.analysis import parse_term
    from robotol.design import get_array
    from robotol.design.resolution import describe_placement

    pairs = []
    for item in _split(arguments.interactions):
        term = parse_term(item, factors)
        if len(term) == 2:
            pairs.append(term)
    placement = describe_placement(get_array(arguments.array), [column - 1 for column in columns], pairs, names=factors)
    return [{"effect": alias.effect, "aliased_with": list(alias.aliased_with)} for alias in placement.aliases]


def _number(value: float) -> float | None:
    return None if value is None or not math.isfinite(value) else float(value)


def _run(arguments: argparse.Namespace) -> int:
    import numpy as np

    from robotol.analysis import anova, measured_sn, predict, read_measurements, response_table
    from robotol.report.analysis_text import analysis_text

    factors = _split([arguments.factors])
    if not factors:
        raise DesignError("--factors is empty; give the factor names, comma-separated")
    array_name, table, columns = _level_table(arguments, factors)
    measurements = read_measurements(arguments.data, runs=table.shape[0])
    sn = measured_sn(measurements, arguments.sn)
    interactions = _split(arguments.interactions)
    pool_items = _split(arguments.pool)
    auto_pool = "auto" in pool_items
    pool = [item for item in pool_items if item != "auto"]
    values = sn if arguments.anova_on == "sn" else measurements.values
    result = anova(table, values, factors, interactions, pool=pool, auto_pool=auto_pool, alpha=arguments.alpha)
    responses = response_table(table, sn, factors, measurements.values)
    significant = result.significant(arguments.alpha)
    best = np.array([line.best_level for line in responses.factors])
    prediction = predict(table, sn, factors, significant, best) if arguments.anova_on == "sn" else None

    document = {
        "data": str(arguments.data),
        "array": array_name,
        "aliases": _aliases(arguments, factors, columns),
        "factors": [
            {"name": name, "column": None if columns is None else columns[index]} for index, name in enumerate(factors)
        ],
        "sn_kind": arguments.sn,
        "runs": measurements.runs,
        "replicates": measurements.replicates,
        "sn": [float(value) for value in sn],
        "response_table": {
            "grand_mean_sn": responses.grand_mean_sn,
            "grand_mean_response": responses.grand_mean_response,
            "factors": [
                {
                    "factor": line.factor,
                    "sn_means": line.sn_means.tolist(),
                    "response_means": line.response_means.tolist(),
                    "delta": line.delta,
                    "response_delta": line.response_delta,
                    "rank": line.rank,
                    "best_level": line.best_level + 1,
                }
                for line in responses.factors
            ],
        },
        "anova_on": arguments.anova_on,
        "anova": [
            {
                "source": row.source,
                "df": row.df,
                "ss": row.ss,
                "ms": _number(row.ms),
                "f": _number(row.f),
                "p": _number(row.p),
                "contribution_percent": _number(row.contribution_percent),
                "pooled": row.pooled,
            }
            for row in result.rows
        ],
        "pooling_rule": result.pooling_rule,
        "warnings": list(result.warnings),
        "significant": list(significant),
        "lenth": None
        if result.lenth is None
        else {
            "sources": list(result.lenth.sources),
            "effects": result.lenth.effects.tolist(),
            "pseudo_standard_error": result.lenth.pseudo_standard_error,
            "margin_of_error": result.lenth.margin_of_error,
            "simultaneous_margin_of_error": result.lenth.simultaneous_margin_of_error,
            "significant": list(result.lenth.significant),
        },
        "prediction": None
        if prediction is None
        else {
            "levels": (prediction.settings[0] + 1).tolist(),
            "terms": list(prediction.terms),
            "predicted_sn": float(prediction.predicted[0]),
            "observed_sn": _number(float(prediction.observed[0])),
        },
    }
    if arguments.format == "json":
        print_json(document)
    else:
        print(analysis_text(document))
    return 0
