"""The terminal text of ``robotol analyze``: the analysis of measured data, rounded for reading.

Public names: ``analysis_text(document) -> str``, from the JSON document the command prints with ``--format json``
(levels and the predicted settings 1-based; a missing value is ``None``).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any


def _cell(value: float | None, width: int = 10, digits: int = 4) -> str:
    return f"{'-':>{width}}" if value is None else f"{value:>{width}.{digits}f}"


def _alias_lines(aliases: list[Mapping[str, Any]] | None) -> list[str]:
    # On an orthogonal array a factor's column may also carry an interaction of two others: say so, as the study
    # report does, since its effect then reads as that factor's.
    if aliases is None:
        return []
    if not aliases:
        return ["aliases: none (no main effect or requested interaction shares a column with a two-factor interaction)"]
    return [
        "aliases (effect = two-factor interactions on its columns): "
        + "; ".join(f"{alias['effect']} = {' = '.join(alias['aliased_with'])}" for alias in aliases)
    ]


def analysis_text(document: Mapping[str, Any]) -> str:
    """Header, S/N per run, response table, ANOVA (pooling, warnings, Lenth, significant terms), prediction."""
    lines = [
        f"data: {document['data']}  ({document['runs']} runs x {document['replicates']} measurements)",
        f"array: {document['array']}  factors: "
        + ", ".join(
            factor["name"] + ("" if factor["column"] is None else f" (column {factor['column']})")
            for factor in document["factors"]
        ),
        f"S/N: {document['sn_kind']}-the-better (dB)",
        *_alias_lines(document.get("aliases")),
        "",
        "S/N per run:",
        "  " + "  ".join(f"{index + 1}: {value:.4f}" for index, value in enumerate(document["sn"])),
        "",
        "Response table (mean S/N in dB per level; levels 1-based):",
    ]
    table = document["response_table"]
    level_count = max(len(line["sn_means"]) for line in table["factors"])
    name_width = max(8, *(len(line["factor"]) for line in table["factors"]))
    header = f"  {'factor':<{name_width}}" + "".join(f"{'level ' + str(level + 1):>10}" for level in range(level_count))
    lines.append(header + f"{'delta':>10}{'rank':>6}{'best':>6}")
    for line in table["factors"]:
        means = "".join(_cell(value) for value in line["sn_means"]) + " " * 10 * (level_count - len(line["sn_means"]))
        lines.append(
            f"  {line['factor']:<{name_width}}{means}{_cell(line['delta'])}{line['rank']:>6}{line['best_level']:>6}"
        )
    lines += ["", f"ANOVA (on {'per-run S/N' if document['anova_on'] == 'sn' else 'raw responses'}):"]
    source_width = max(8, *(len(row["source"]) for row in document["anova"]))
    lines.append(f"  {'source':<{source_width}}{'DF':>5}{'SS':>12}{'MS':>12}{'F':>11}{'p':>11}{'rho %':>9}  pooled")
    for row in document["anova"]:
        lines.append(
            f"  {row['source']:<{source_width}}{row['df']:>5}{_cell(row['ss'], 12)}{_cell(row['ms'], 12)}"
            f"{_cell(row['f'], 11, 3)}{_cell(row['p'], 11, 5)}{_cell(row['contribution_percent'], 9, 2)}"
            f"  {'yes' if row['pooled'] else ''}".rstrip()
        )
    lines.append(f"  pooling: {document['pooling_rule']}")
    for warning in document["warnings"]:
        lines.append(f"  warning: {warning}")
    if document["lenth"] is not None:
        lenth = document["lenth"]
        lines.append(
            f"  Lenth: PSE {lenth['pseudo_standard_error']:.4f}, ME {lenth['margin_of_error']:.4f}, "
            f"SME {lenth['simultaneous_margin_of_error']:.4f}"
        )
    lines.append(f"  significant: {', '.join(document['significant']) or 'none'}")
    if document["prediction"] is not None:
        prediction = document["prediction"]
        observed = prediction["observed_sn"]
        pairs = zip(document["factors"], prediction["levels"], strict=True)
        settings = ", ".join(f"{factor['name']}={level}" for factor, level in pairs)
        terms = ", ".join(prediction["terms"]) or "the mean"
        lines += [
            "",
            f"Prediction at the best level of each factor ({settings}):",
            f"  predicted S/N {prediction['predicted_sn']:.4f} dB from {terms}; "
            + ("no run at these levels" if observed is None else f"observed {observed:.4f} dB"),
        ]
    return "\n".join(lines)
