"""The terminal text of ``robotol analyze``: the analysis of measured data, rounded for reading.

Public names: ``measured_document(result) -> dict``, the JSON document the command prints with ``--format json``
(levels and the predicted settings 1-based; a missing value is ``None``), of a
:class:`robotol.study.measured.MeasuredAnalysis`; ``analysis_text(document) -> str``, from that document.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from robotol.study.measured import MeasuredAnalysis


def _number(value: float | None) -> float | None:
    return None if value is None or not math.isfinite(value) else float(value)


def measured_document(result: MeasuredAnalysis) -> dict[str, Any]:
    """The JSON document of an analysis of measured data (the keys ``robotol analyze --format json`` prints)."""
    responses = result.response_table
    variance = result.anova
    prediction = result.prediction
    return {
        "data": result.source,
        "array": result.array,
        "aliases": None
        if result.aliases is None
        else [{"effect": alias.effect, "aliased_with": list(alias.aliased_with)} for alias in result.aliases],
        "factors": [
            {"name": name, "column": None if result.columns is None else result.columns[index]}
            for index, name in enumerate(result.factors)
        ],
        "sn_kind": result.sn_kind,
        "runs": result.runs,
        "replicates": result.replicates,
        "sn": [float(value) for value in result.sn],
        "response_table": {
            "grand_mean_sn": responses.grand_mean_sn,
            "grand_mean_response": responses.grand_mean_response,
            "factors": [
                {
                    "factor": line.factor,
                    "sn_means": line.sn_means.tolist(),
                    "response_means": None if line.response_means is None else line.response_means.tolist(),
                    "delta": line.delta,
                    "response_delta": line.response_delta,
                    "rank": line.rank,
                    "best_level": line.best_level + 1,
                }
                for line in responses.factors
            ],
        },
        "anova_on": result.anova_on,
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
            for row in variance.rows
        ],
        "pooling_rule": variance.pooling_rule,
        "warnings": list(variance.warnings),
        "significant": list(result.significant),
        "lenth": None
        if variance.lenth is None
        else {
            "sources": list(variance.lenth.sources),
            "effects": variance.lenth.effects.tolist(),
            "pseudo_standard_error": variance.lenth.pseudo_standard_error,
            "margin_of_error": variance.lenth.margin_of_error,
            "simultaneous_margin_of_error": variance.lenth.simultaneous_margin_of_error,
            "significant": list(variance.lenth.significant),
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
