"""``robotol arrays``: the orthogonal-array catalogue, triangular tables and array choice.

- ``arrays list [--format json]``: every catalogue array (JSON: list of ``{"name", "runs", "levels"}``).
- ``arrays show NAME [--format json]``: one array with 1-based levels (JSON: ``{"name", "runs", "levels", "table"}``).
- ``arrays interactions NAME``: the triangular table (1-based columns).
- ``arrays choose --levels 2,2,2,3 --interactions 1x2,1x3 [--format json]``: the chosen array and assignment.
Factors and columns are 1-based here, as in Taguchi's tables.
"""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING

from robotol.cli._arguments import positive_integer
from robotol.cli._output import add_format_option, print_json
from robotol.errors import DesignError
from robotol.files import parse_integer
from robotol.options import DEFAULT_SEARCH_LIMIT

if TYPE_CHECKING:
    from robotol.design.assignment import Assignment


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``arrays`` subcommand and its actions."""
    parser = subparsers.add_parser(
        "arrays",
        help="orthogonal arrays: list, show, interaction tables, choose an array and assign columns",
        description="The orthogonal-array catalogue: arrays list, arrays show NAME (1-based levels), arrays "
        "interactions NAME (the triangular table), arrays choose --levels ... [--interactions ...] (the smallest "
        "array that holds the factors with the interactions kept free, and its column assignment).",
    )
    actions = parser.add_subparsers(dest="arrays_action", metavar="ACTION")
    parser.set_defaults(handler=_missing_action)

    listing = actions.add_parser("list", help="list the catalogue")
    add_format_option(listing)
    listing.set_defaults(handler=_list)

    show = actions.add_parser("show", help="print one array (1-based levels)")
    show.add_argument("name", metavar="NAME", help="array name, e.g. L8 or L18(2^1 3^7)")
    add_format_option(show)
    show.set_defaults(handler=_show)

    interactions = actions.add_parser("interactions", help="print the triangular (interaction) table")
    interactions.add_argument("name", metavar="NAME", help="array name, e.g. L8 or L27")
    add_format_option(interactions)
    interactions.set_defaults(handler=_interactions)

    choose = actions.add_parser("choose", help="choose the smallest array that fits and assign its columns")
    choose.add_argument("--levels", required=True, metavar="2,2,3", help="level count of each factor")
    choose.add_argument(
        "--interactions", default="", metavar="1x2,1x3", help="two-factor interactions to estimate (1-based factors)"
    )
    choose.add_argument(
        "--search-limit",
        type=positive_integer,
        default=DEFAULT_SEARCH_LIMIT,
        metavar="N",
        help=f"most placements tried per array before the search stops with an error (default {DEFAULT_SEARCH_LIMIT})",
    )
    add_format_option(choose)
    choose.set_defaults(handler=_choose)


def _missing_action(arguments: argparse.Namespace) -> int:
    raise DesignError("arrays needs an action: list, show, interactions or choose")


def _list(arguments: argparse.Namespace) -> int:
    from robotol.design.catalogue import catalogue_names, get_array

    arrays = [get_array(name) for name in catalogue_names()]
    if arguments.format == "json":
        print_json([{"name": a.name, "runs": a.runs, "levels": list(a.levels)} for a in arrays])
        return 0
    width = max(len(array.name) for array in arrays)
    print(f"{'array':<{width}}  runs  columns  strength  provenance")
    for array in arrays:
        source = "constructed" if array.provenance.startswith("constructed") else "stored"
        print(f"{array.name:<{width}}  {array.runs:>4}  {array.columns:>7}  {array.strength():>8}  {source}")
    return 0


def _show(arguments: argparse.Namespace) -> int:
    from robotol.design.catalogue import get_array

    array = get_array(arguments.name)
    table = array.one_based().tolist()
    if arguments.format == "json":
        print_json({"name": array.name, "runs": array.runs, "levels": list(array.levels), "table": table})
        return 0
    width = len(str(array.columns))
    print(f"{array.name}: {array.runs} runs, strength {array.strength()}")
    print(f"source: {array.provenance}")
    run_width = len(str(array.runs))
    print(" " * (run_width + 1) + " ".join(f"{column + 1:>{width}}" for column in range(array.columns)))
    for run, row in enumerate(table, start=1):
        print(f"{run:>{run_width}} " + " ".join(f"{level:>{width}}" for level in row))
    return 0


def _interactions(arguments: argparse.Namespace) -> int:
    from robotol.design.catalogue import get_array
    from robotol.design.interactions import interaction_table

    array = get_array(arguments.name)
    table = interaction_table(array)
    if arguments.format == "json":
        cells = [
            {"columns": [first + 1, second + 1], "carriers": [c + 1 for c in table.carriers(first, second)]}
            for first in range(array.columns)
            for second in range(first + 1, array.columns)
        ]
        print_json({"name": array.name, "interactions": cells})
        return 0
    texts = [
        ["" if second <= first else ",".join(str(c + 1) for c in table.carriers(first, second)) or "-"
         for second in range(array.columns)]
        for first in range(array.columns)
    ]  # fmt: skip
    width = max(len(str(array.columns)), *(len(text) for row in texts for text in row))
    print(f"{array.name}: column(s) carrying the interaction of row column x column column ('-': none)")
    print(" " * (width + 1) + " ".join(f"{column + 1:>{width}}" for column in range(1, array.columns)))
    for first in range(array.columns - 1):
        line = [f"{texts[first][second]:>{width}}" for second in range(1, array.columns)]
        print(f"{first + 1:>{width}} " + " ".join(line))
    return 0


def _parse_levels(text: str) -> list[int]:
    try:
        levels = [parse_integer(part) for part in text.split(",") if part.strip()]
    except ValueError:
        raise DesignError(f"--levels {text!r}: expected comma-separated integers >= 2, e.g. 2,2,3") from None
    if not levels or any(level < 2 for level in levels):
        raise DesignError(f"--levels {text!r}: expected comma-separated integers >= 2, e.g. 2,2,3")
    return levels


def _parse_interactions(text: str, factors: int) -> list[tuple[int, int]]:
    pairs = []
    for part in (piece.strip() for piece in text.split(",")):
        if not part:
            continue
        pieces = part.lower().split("x")
        try:
            first, second = (parse_integer(piece) for piece in pieces)
        except ValueError:
            raise DesignError(f"--interactions {part!r}: expected IxJ with 1-based factor numbers, e.g. 1x2") from None
        if not (1 <= first <= factors and 1 <= second <= factors) or first == second:
            raise DesignError(f"--interactions {part!r}: factors must be two different numbers in 1 .. {factors}")
        pairs.append((first - 1, second - 1))
    return pairs


def _placement_text(assignment: Assignment) -> list[str]:
    lines = []
    for placement in assignment.factors:
        columns = ",".join(str(column + 1) for column in placement.columns)
        note = {"column": "", "dummy": " (dummy level)", "merged": " (merged into one 4-level column)"}[placement.kind]
        lines.append(f"  F{placement.factor + 1} ({placement.levels} levels) -> column {columns}{note}")
    return lines


def _choose(arguments: argparse.Namespace) -> int:
    from robotol.design.assignment import SearchLimitError, choose_array

    levels = _parse_levels(arguments.levels)
    try:
        assignment = choose_array(
            levels, _parse_interactions(arguments.interactions, len(levels)), search_limit=arguments.search_limit
        )
    except SearchLimitError as error:
        raise DesignError(
            f"{error.problem}; raise it with --search-limit (now {error.limit}, e.g. --search-limit {error.limit * 10})"
        ) from None
    if arguments.format == "json":
        print_json(
            {
                "array": assignment.array.name,
                "runs": assignment.array.runs,
                "factors": [
                    {
                        "factor": p.factor + 1,
                        "levels": p.levels,
                        "columns": [c + 1 for c in p.columns],
                        "kind": p.kind,
                        "level_map": [level + 1 for level in p.level_map],
                    }
                    for p in assignment.factors
                ],
                "interactions": [
                    {"factors": [a + 1, b + 1], "columns": [c + 1 for c in i.columns]}
                    for i in assignment.interactions
                    for a, b in [i.factors]
                ],
                "free_columns": [c + 1 for c in assignment.free_columns],
                "aliases": [{"effect": a.effect, "aliased_with": list(a.aliased_with)} for a in assignment.aliases],
                "proved_smallest": assignment.proved_smallest,
            }
        )
        return 0
    print(f"array: {assignment.array.name} ({assignment.array.runs} runs)")
    print("smallest: every catalogue array with fewer runs was searched completely and none holds this design")
    print("factors:")
    print("\n".join(_placement_text(assignment)))
    if assignment.interactions:
        print("interactions:")
        for interaction in assignment.interactions:
            first, second = interaction.factors
            columns = ",".join(str(column + 1) for column in interaction.columns) or "none (orthogonal to all)"
            print(f"  F{first + 1}xF{second + 1} -> column {columns}")
    print("free columns: " + (", ".join(str(column + 1) for column in assignment.free_columns) or "none"))
    if assignment.aliases:
        print("aliases:")
        for alias in assignment.aliases:
            print(f"  {alias.effect} = {' = '.join(alias.aliased_with)}")
    return 0
