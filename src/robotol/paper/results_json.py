"""The reproduction's ``results.json``: every number of :class:`robotol.paper.comparison.PaperComparison`.

The shape (documented in docs/paper.md): ``robotol_version``, ``seed``, ``tables`` ("1", "3",
"4" per-case rows; "2", "5", "6" ANOVA rows), ``improvements``, ``evaluations`` and ``anomalies``. Numbers are full
precision; NaN and infinities become ``null`` so the file is strict JSON. Table rows are in the paper's case order;
``tolerances`` keys are the paper's factor names, values in the table's units (cm or degrees).

Public names: ``paper_results``, ``paper_results_text``.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from robotol.paper.comparison import (
    Anomaly,
    AnovaTableComparison,
    CaseTableComparison,
    ChoiceComparison,
    ImprovementComparison,
    PaperComparison,
)
from robotol.strict_json import json_text, json_value


def _number(value: Any) -> float | str | None:
    return json_value(float(value))


def _case_rows(table: CaseTableComparison) -> dict[str, Any]:
    printed = table.printed
    rows = []
    for index, case in enumerate(printed.case_numbers):
        row: dict[str, Any] = {
            "case": case,
            "tolerances": {
                name: float(printed.tolerances[index, column]) for column, name in enumerate(printed.factors)
            },
            "taguchi_sn": _number(table.taguchi_sn[index]),
            "montecarlo_sn": _number(table.montecarlo_sn[index]),
            "analytic_sn": _number(table.analytic_sn[index]),
            "paper_taguchi_sn": float(printed.taguchi_sn[index]),
            "paper_montecarlo_sn": float(printed.montecarlo_sn[index]),
            "taguchi_difference": _number(table.taguchi_difference[index]),
            "montecarlo_difference": _number(table.montecarlo_difference[index]),
            "montecarlo_interval": [_number(value) for value in table.montecarlo_interval[index]],
        }
        if table.as_published_sn is not None:
            row["as_published_sn"] = _number(table.as_published_sn[index])
        rows.append(row)
    return {
        "title": printed.title,
        "where": printed.where,
        "study": printed.study,
        "response": printed.response,
        "factors": list(printed.factors),
        "units": dict(zip(printed.factors, printed.units, strict=True)),
        "montecarlo_samples": table.montecarlo_samples,
        "rows": rows,
    }


def _anova_rows(table: AnovaTableComparison) -> dict[str, Any]:
    printed = table.printed
    rows = []
    for index, source in enumerate(table.sources):
        rows.append(
            {
                "source": source,
                "df": int(table.df[index]),
                "ss": _number(table.ss[index]),
                "ms": _number(table.ms[index]),
                "f": _number(table.f[index]),
                "p": _number(table.p[index]),
                "contribution_percent": _number(table.contribution_percent[index]),
                "paper_df": int(printed.df[index]),
                "paper_ss": float(printed.ss[index]),
                "paper_ms": float(printed.ms[index]),
                "paper_f": _number(printed.f[index]),
                "paper_p": printed.p[index],
                "ss_relative_difference": _number(table.ss_relative_difference[index]),
            }
        )
    return {
        "title": printed.title,
        "where": printed.where,
        "study": printed.study,
        "response": printed.response,
        "data": table.data,
        "rows": rows,
    }


def _improvement(item: ImprovementComparison) -> dict[str, Any]:
    printed = item.printed
    return {
        "table": printed.table,
        "case": printed.case,
        "reference": printed.reference,
        "percent": _number(item.percent),
        "paper_percent": printed.percent,
        "percent_at_printed_precision": _number(item.percent_at_printed_precision),
        "montecarlo_percent": _number(item.montecarlo_percent),
        "rms_reduction_percent": _number(item.rms_reduction_percent),
        "reproduces": item.reproduces,
        "as_published_percent": None if item.as_published_percent is None else _number(item.as_published_percent),
        "equivalent_cases": list(printed.equivalent_cases),
        "choice": printed.choice,
        "text": printed.text,
        "where": printed.where,
    }


def _choice(item: ChoiceComparison) -> dict[str, Any]:
    return {
        "choice": item.printed.choice,
        "tightened_count": item.computed.tightened_count,
        "paper_cases": list(item.printed.equivalent_cases),
        "paper_percent": item.printed.percent,
        "cases": [case + 1 for case in item.computed.cases],
        "factors": [list(names) for names in item.computed.factors],
        "sn": _number(item.computed.sn),
        "percent": _number(item.computed.paper_percent),
        "rms_reduction_percent": _number(item.computed.rms_reduction_percent),
        "agrees": item.agrees,
        "text": item.printed.text,
    }


def _anomaly(item: Anomaly) -> dict[str, Any]:
    entry: dict[str, Any] = {
        "table": item.table,
        "summary": item.summary,
        "number": item.number,
        "title": item.title,
        "explanation": item.explanation,
        "evidence": {
            quantity.key: {
                "label": quantity.label,
                "computed": _number(quantity.computed),
                "printed": None if quantity.printed is None else _number(quantity.printed),
                "unit": quantity.unit,
            }
            for quantity in item.quantities
        },
    }
    if item.series:
        entry["series"] = {
            "index_label": item.index_label,
            "index": list(item.index),
            "values": {
                series.key: {
                    "label": series.label,
                    "unit": series.unit,
                    "values": [_number(value) for value in np.asarray(series.values)],
                }
                for series in item.series
            },
        }
    return entry


def paper_results(comparison: PaperComparison) -> dict[str, Any]:
    """The ``results.json`` document of the reproduction, as plain JSON data."""
    tables: dict[str, Any] = {}
    for key in ("1", "2", "3", "4", "5", "6"):
        if key in comparison.case_tables:
            tables[key] = _case_rows(comparison.case_tables[key])
        else:
            tables[key] = _anova_rows(comparison.anova_tables[key])
    evaluations = comparison.evaluations
    return {
        "robotol_version": comparison.robotol_version,
        "seed": comparison.seed,
        "tables": tables,
        "improvements": [_improvement(item) for item in comparison.improvements],
        "choices": [_choice(item) for item in comparison.choices],
        "evaluations": {
            "taguchi": evaluations.taguchi,
            "montecarlo": evaluations.montecarlo,
            "analytic": evaluations.analytic,
            "ratio": evaluations.ratio,
            "paper_taguchi": evaluations.printed.taguchi,
            "paper_montecarlo": evaluations.printed.montecarlo,
            "paper_ratio": evaluations.printed.ratio,
            "study": "rhino",
            "where": evaluations.printed.where,
        },
        "anomalies": [_anomaly(item) for item in comparison.anomalies],
        "study_files": dict(comparison.study_files),
    }


def paper_results_text(comparison: PaperComparison) -> str:
    """``results.json`` as text (strict JSON, indented, ending with a newline)."""
    return json_text(paper_results(comparison))
