"""The report of the paper reproduction: every table beside the printed one, the text's numbers, the anomalies.

Built on the report's document model (:mod:`robotol.report`) and figure machinery; this module only
decides what the reproduction shows and how its numbers are rounded (S/N to the paper's printed decimals plus
robotol's four, differences to four decimals).

Public names: ``paper_document(comparison, figures=None) -> Document``, ``paper_findings(comparison)``,
``write_paper_files(comparison, directory) -> tuple[Path, ...]``, ``paper_summary_text(comparison, directory)``,
``FIGURE_DIRECTORY``.
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from robotol.paper.comparison import (
    Anomaly,
    AnovaTableComparison,
    CaseTableComparison,
    PaperComparison,
)
from robotol.paper.figures import paper_figures
from robotol.paper.results_json import paper_results_text
from robotol.report import (
    Block,
    Bullets,
    Column,
    Document,
    Figure,
    FigureBlock,
    Heading,
    Paragraph,
    ResultTable,
    TableBlock,
    format_cell,
    render_html,
    render_markdown,
)

FIGURE_DIRECTORY = "figures"
_STUDY_NAMES = {"two_link": "two-link arm", "rhino": "Rhino robot"}
_TITLE = (
    "robotol reproduction of 'Tolerance specification of robot kinematic parameters using an experimental design "
    "technique: the Taguchi method'"
)


MAX_PAGE_COLUMNS = 13
"""Widest case table shown in one piece (Tables 1 and 3); a wider one (Table 4) is shown in two parts."""


def _db(value: float, decimals: int = 4) -> str:
    return "" if value is None or not math.isfinite(value) else f"{value:.{decimals}f}"


def _signed(value: float, decimals: int = 4) -> str:
    return "" if not math.isfinite(value) else f"{value:+.{decimals}f}"


_PURE_NUMBER = "–"


def _evidence(value: float | None, unit: str) -> str:
    # Percentages to two decimals (as the paper prints them), every other non-integer to four (the paper's SS, MS,
    # F and dB), magnitudes below 1e-3 in scientific notation so they keep their digits.
    if value is None:
        return ""
    if not math.isfinite(value):
        return "–"
    if value != 0 and abs(value) < 1e-3:
        return f"{value:.2e}"
    if unit == "%":
        return f"{value:.2f}"
    if unit != "dB" and float(value).is_integer() and abs(value) < 1e6:
        return str(int(value))
    return f"{value:.4f}"


def _column_format(values: np.ndarray, printed: bool = False) -> str:
    # One format per column: scientific when every nonzero value is below 1e-3, else four decimals; a printed
    # column keeps the paper's decimals (the fewest, up to four, that show every value exactly).
    finite = values[np.isfinite(values)]
    if printed:
        decimals = next((d for d in range(4) if np.allclose(np.round(finite, d), finite, rtol=0, atol=1e-9)), 4)
        return f".{decimals}f"
    nonzero = np.abs(finite[finite != 0])
    return ".2e" if nonzero.size and nonzero.max() < 1e-3 else ".4f"


def _case_table(table: CaseTableComparison) -> ResultTable:
    printed = table.printed
    decimals = printed.decimals
    columns = [Column("case", kind="int")]
    columns += [Column(name, unit, kind="db") for name, unit in zip(printed.factors, printed.units, strict=True)]
    columns += [
        Column("paper MC", "dB", kind="db"),
        Column("paper TM", "dB", kind="db"),
        Column("robotol TM", "dB", kind="db"),
        Column("robotol MC", "dB", kind="db"),
        Column("robotol analytic", "dB", kind="db"),
        Column("robotol TM - paper TM", "dB", kind="db"),
        Column("robotol MC - paper MC", "dB", kind="db"),
    ]
    if table.as_published_sn is not None:
        columns += [
            Column("robotol as-published", "dB", kind="db"),
            Column("robotol as-published - paper TM", "dB", kind="db"),
        ]
    rows = []
    for index, case in enumerate(printed.case_numbers):
        row: list[int | str] = [case]
        # Tolerances as the paper prints them: three decimals for lengths, two for angles.
        row += [
            f"{value:.2f}" if unit == "deg" else f"{value:.3f}"
            for value, unit in zip(printed.tolerances[index], printed.units, strict=True)
        ]
        row += [
            _db(printed.montecarlo_sn[index], decimals),
            _db(printed.taguchi_sn[index], decimals),
            _db(table.taguchi_sn[index]),
            _db(table.montecarlo_sn[index]),
            _db(table.analytic_sn[index]),
            _signed(table.taguchi_difference[index]),
            _signed(table.montecarlo_difference[index]),
        ]
        if table.as_published_sn is not None:
            row += [
                _db(table.as_published_sn[index]),
                _signed(table.as_published_sn[index] - printed.taguchi_sn[index]),
            ]
        rows.append(tuple(row))
    note = (
        f"TM = Taguchi (outer array), MC = Monte Carlo ({table.montecarlo_samples:,} samples per case, normal, "
        "sigma = tolerance, common random numbers), analytic = first-order propagation. "
        f"The paper prints {decimals} decimals."
    )
    if table.as_published_sn is not None:
        note += (
            " robotol's TM, MC and analytic columns are the correct S/N; robotol as-published = robotol's "
            "recomputation of the paper's running sum (anomaly 4), not an S/N."
        )
    return ResultTable(
        f"paper_table{printed.table}", f"Table {printed.table}: {printed.title}", tuple(columns), tuple(rows), note
    )


def _anova_table(table: AnovaTableComparison) -> ResultTable:
    printed = table.printed
    columns = (
        Column("source", kind="text"),
        Column("DF", kind="int"),
        Column("paper SS", "dB^2", kind="value"),
        Column("robotol SS", "dB^2", kind="value"),
        Column("SS difference", "%", kind="percent"),
        Column("paper MS", "dB^2", kind="value"),
        Column("robotol MS", "dB^2", kind="value"),
        Column("paper F", kind="value"),
        Column("robotol F", kind="value"),
        Column("paper P", kind="text"),
        Column("robotol p", kind="value"),
        Column("contribution", "%", kind="percent"),
    )
    rows = []
    for index, source in enumerate(table.sources):
        rows.append(
            (
                source,
                int(table.df[index]),
                f"{printed.ss[index]:.4f}",
                f"{table.ss[index]:.4f}",
                f"{100.0 * table.ss_relative_difference[index]:+.2f}",
                f"{printed.ms[index]:.4f}",
                f"{table.ms[index]:.4f}",
                f"{printed.f[index]:.4f}" if math.isfinite(printed.f[index]) else "",
                f"{table.f[index]:.4f}" if math.isfinite(table.f[index]) else "",
                printed.p[index],
                format_cell(table.p[index], "probability") if math.isfinite(table.p[index]) else "",
                f"{table.contribution_percent[index]:.2f}" if math.isfinite(table.contribution_percent[index]) else "",
            )
        )
    return ResultTable(
        f"paper_table{printed.table}",
        f"Table {printed.table}: {printed.title}, printed against computed",
        columns,
        tuple(rows),
        f"robotol's ANOVA on {table.data}. SS difference = (robotol SS - paper SS) / paper SS. DF, F and p are "
        "pure numbers; the paper prints P as a bound.",
    )


def _improvements_table(comparison: PaperComparison) -> ResultTable:
    columns = (
        Column("table", kind="text"),
        Column("case", kind="text"),
        Column("reference", kind="int"),
        Column("what the text says", kind="text"),
        Column("paper", "%", kind="percent"),
        Column("robotol TM", "%", kind="percent"),
        Column("robotol TM at printed precision", "%", kind="percent"),
        Column("robotol MC", "%", kind="percent"),
        Column("RMS error reduction", "%", kind="percent"),
        Column("reproduces", kind="text"),
        Column("as published", "%", kind="percent"),
    )
    rows = tuple(
        (
            item.printed.table,
            " or ".join(str(case) for case in item.printed.equivalent_cases),
            item.printed.reference,
            item.printed.text,
            f"{item.printed.percent:.2f}",
            f"{item.percent:.2f}",
            f"{item.percent_at_printed_precision:.2f}",
            f"{item.montecarlo_percent:.2f}",
            f"{item.rms_reduction_percent:.2f}",
            "yes" if item.reproduces else "no",
            "–" if item.as_published_percent is None else f"{item.as_published_percent:.2f}",
        )
        for item in comparison.improvements
    )
    return ResultTable(
        "paper_improvements",
        "Percentage improvements of the text",
        columns,
        rows,
        "The paper's formula (S/N_case - S/N_ref) / S/N_ref x 100, a ratio of dB values; 'at printed precision' "
        "applies it to robotol's S/N rounded to the table's decimals, as the paper did. The RMS error reduction "
        "(1 - 10^(-(S/N_case - S/N_ref)/20)) x 100 is the physically meaningful figure. 'as published' applies the "
        "formula to the as-published recomputation of Table 4 (anomaly 4), which gives the printed 28.57 %.",
    )


def _choices_table(comparison: PaperComparison) -> ResultTable:
    columns = (
        Column("choice", kind="int"),
        Column("paper cases", kind="text"),
        Column("paper", "%", kind="percent"),
        Column("robotol cases", kind="text"),
        Column("robotol tightens", kind="text"),
        Column("robotol TM", "%", kind="percent"),
        Column("RMS error reduction", "%", kind="percent"),
        Column("agrees", kind="text"),
    )
    rows = tuple(
        (
            int(item.printed.choice or 0),
            " or ".join(str(case) for case in item.printed.equivalent_cases),
            f"{item.printed.percent:.2f}",
            " or ".join(str(case + 1) for case in item.computed.cases),
            " or ".join(", ".join(names) for names in item.computed.factors),
            f"{item.computed.paper_percent:.2f}",
            f"{item.computed.rms_reduction_percent:.2f}",
            "yes" if item.agrees else "no",
        )
        for item in comparison.choices
    )
    return ResultTable(
        "paper_choices",
        "Section 4.1's choices: the best way to tighten k factors (two-link, position)",
        columns,
        rows,
        "robotol's best cases from its Taguchi S/N, ties within the study's tie tolerance.",
    )


def _evaluations_table(comparison: PaperComparison) -> ResultTable:
    evaluations = comparison.evaluations
    printed = evaluations.printed
    columns = (Column("estimator", kind="text"), Column("robotol", kind="value"), Column("paper", kind="text"))
    rows = (
        (
            "Taguchi (forward kinematics)",
            evaluations.taguchi,
            f"{printed.taguchi:,} ({printed.cases} x {printed.outer_runs})",
        ),
        (
            "Monte Carlo (forward kinematics)",
            f"{evaluations.montecarlo:,}",
            f"{printed.montecarlo:,} ({printed.cases} x {printed.samples_per_case:,})",
        ),
        ("ratio Monte Carlo / Taguchi", f"{evaluations.ratio:g}", f"{printed.ratio} to 1"),
        ("analytic (parameter Jacobians)", f"{evaluations.analytic:,}", "–"),
    )
    return ResultTable(
        "paper_evaluations",
        "Kinematics evaluations of the Rhino study (one response)",
        columns,
        rows,
        printed.where,
    )


def _evidence_table(anomaly: Anomaly) -> ResultTable:
    columns = (
        Column("quantity", kind="text"),
        Column("robotol", kind="value"),
        Column("paper", kind="value"),
        Column("unit", kind="text"),
    )
    rows = []
    for item in anomaly.quantities:
        unit = item.unit
        rows.append((item.label, _evidence(item.computed, unit), _evidence(item.printed, unit), unit or _PURE_NUMBER))
    return ResultTable(
        f"anomaly{anomaly.number}_evidence",
        f"Anomaly {anomaly.number}: evidence",
        columns,
        tuple(rows),
        f"unit {_PURE_NUMBER}: a pure number (F ratio, p value, count, or 1 = yes / 0 = no)."
        if any(row[-1] == _PURE_NUMBER for row in rows)
        else "",
    )


def _series_table(anomaly: Anomaly) -> ResultTable:
    columns = [Column(anomaly.index_label, kind="text")]
    columns += [Column(series.label, series.unit, kind="value") for series in anomaly.series]
    formats = [
        _column_format(np.asarray(series.values, dtype=float), printed=series.key.startswith("printed"))
        for series in anomaly.series
    ]
    rows = []
    for position, label in enumerate(anomaly.index):
        rows.append(
            (
                label,
                *(
                    f"{float(series.values[position]):{style}}"
                    for series, style in zip(anomaly.series, formats, strict=True)
                ),
            )
        )
    return ResultTable(
        f"anomaly{anomaly.number}_series",
        f"Anomaly {anomaly.number}: per {anomaly.index_label}",
        tuple(columns),
        tuple(rows),
    )


# Series already shown in full elsewhere (the case tables or a figure) are not repeated as tables.
_SERIES_TABLES = {3, 6, 7}


def _table1_agreement(table: CaseTableComparison) -> int:
    return int(np.count_nonzero(np.round(table.taguchi_sn, table.printed.decimals) == table.printed.taguchi_sn))


def _table6_finding(table: AnovaTableComparison, anomaly: Anomaly) -> str:
    # Worded as anomaly 6 measures it: the printed main-effect SS against robotol's, the error row separately.
    relative = 100.0 * np.asarray(table.ss_relative_difference)
    main = [index for index, source in enumerate(table.sources) if source != "Error"]
    error = table.sources.index("Error")
    worst = max(main, key=lambda index: abs(relative[index]))
    printed_main = {f"{table.printed.ss[index]:.4f}" for index in main}
    computed_main = {f"{table.ss[index]:.4f}" for index in main}
    if len(printed_main) == 1 and len(computed_main) == 1:
        main_text = (
            f"robotol's main-effect SS ({computed_main.pop()} dB^2 each) are {abs(relative[worst]):.0f} % "
            f"{'below' if relative[worst] < 0 else 'above'} the printed {printed_main.pop()} dB^2"
        )
    else:
        main_text = (
            f"robotol's main-effect SS differ from the printed ones by up to {abs(relative[worst]):.0f} % "
            f"({table.sources[worst]})"
        )
    return (
        f"Table 6 cannot be reproduced: {main_text}, its error SS ({table.ss[error]:.4f} dB^2) is "
        f"{abs(relative[error]):.0f} % {'below' if relative[error] < 0 else 'above'} the printed "
        f"{table.printed.ss[error]:.4f} dB^2; no S/N data tried comes closer than "
        f"{anomaly.quantity('best_relative_error').computed:.0f} % to the printed main-effect SS "
        f"(anomaly {anomaly.number})."
    )


def paper_findings(comparison: PaperComparison) -> tuple[str, ...]:
    """The headline of the reproduction in a few sentences, every number computed.

    Each number says what it is compared with: robotol's estimators against the paper's printed columns, or
    robotol's analytic S/N against robotol's own Taguchi S/N.
    """
    table1 = comparison.case_tables["1"]
    table3 = comparison.case_tables["3"]
    table4 = comparison.case_tables["4"]
    ss_worst = {
        key: float(np.max(np.abs(table.ss_relative_difference))) * 100.0
        for key, table in comparison.anova_tables.items()
    }
    reproduced = [item for item in comparison.improvements if item.reproduces]
    not_reproduced = [item for item in comparison.improvements if not item.reproduces]
    anomaly_numbers = {anomaly.table: anomaly.number for anomaly in comparison.anomalies}
    evaluations = comparison.evaluations
    published = table4.as_published_sn if table4.as_published_sn is not None else table4.taguchi_sn
    return (
        f"Table 1 (two-link, position): robotol's Taguchi S/N rounds to the printed Taguchi column in "
        f"{_table1_agreement(table1)} of {table1.printed.cases} cases; in case 13 it is "
        f"{abs(table1.taguchi_difference[12]):.3f} dB {'above' if table1.taguchi_difference[12] > 0 else 'below'} "
        f"the printed value (anomaly {anomaly_numbers['1']}), cases 8 "
        "and 12 sit on the rounding boundary; robotol's Monte Carlo is within "
        f"{np.abs(table1.montecarlo_difference).max():.3f} dB of the printed Monte Carlo column; robotol's analytic "
        f"is within {np.abs(table1.analytic_sn - table1.taguchi_sn).max():.1e} dB of robotol's Taguchi.",
        f"Table 3 (Rhino, position): robotol's Taguchi within {np.abs(table3.taguchi_difference).max():.4f} dB of the "
        "printed Taguchi column, robotol's Monte Carlo within "
        f"{np.abs(table3.montecarlo_difference).max():.4f} dB of the printed Monte Carlo column; robotol's analytic "
        f"within {np.abs(table3.analytic_sn - table3.taguchi_sn).max():.1e} dB of robotol's Taguchi.",
        "Table 4 (Rhino, orientation) is not an S/N: robotol's as-published running-sum recomputation is within "
        f"{np.abs(published - table4.printed.taguchi_sn).max():.4f} dB of the printed Taguchi column, robotol's "
        f"correct Taguchi S/N differs from that column by up to {np.abs(table4.taguchi_difference).max():.2f} dB "
        f"(anomaly {anomaly_numbers['4']}).",
        f"ANOVA: robotol's SS within {ss_worst['2']:.2f} % of the printed SS in Table 2 and within "
        f"{ss_worst['5']:.2f} % in Table 5. "
        + _table6_finding(
            comparison.anova_tables["6"], next(anomaly for anomaly in comparison.anomalies if anomaly.table == "6")
        ),
        f"Improvements: {len(reproduced)} of {len(comparison.improvements)} printed percentages reproduce; "
        + ", ".join(
            f"the printed {item.printed.percent:.2f} % (Table {item.printed.table}, case {item.printed.case}) "
            f"is {item.percent:.2f} % from robotol's Taguchi S/N"
            + (
                ""
                if item.as_published_percent is None
                else f" (robotol's as-published recomputation gives {item.as_published_percent:.2f} %)"
            )
            for item in not_reproduced
        )
        + ".",
        f"Evaluations (Rhino): robotol's Taguchi {evaluations.taguchi:,}, Monte Carlo {evaluations.montecarlo:,}, "
        f"ratio {evaluations.ratio:g} (printed: {evaluations.printed.taguchi:,} and "
        f"{evaluations.printed.montecarlo:,}, {evaluations.printed.ratio} to 1).",
        f"{len(comparison.anomalies)} anomalies of the paper are shown below, each with the evidence robotol computed.",
    )


def _page_parts(table: ResultTable) -> tuple[ResultTable, ...]:
    """A case table split so that each part fits a page: the S/N values, then (repeating the case column) the
    differences from the paper. Table 4 has 15 columns, wider than a printed page or a Markdown viewer."""
    if len(table.columns) <= MAX_PAGE_COLUMNS:
        return (table,)
    names = [column.name for column in table.columns]
    split = names.index("robotol analytic") + 1
    first = ResultTable(
        table.name, table.title, table.columns[:split], tuple(row[:split] for row in table.rows), table.note
    )
    second = ResultTable(
        f"{table.name}_differences",
        f"{table.title} (continued: robotol against the paper, by case)",
        (table.columns[0], *table.columns[split:]),
        tuple((row[0], *row[split:]) for row in table.rows),
    )
    return (first, second)


def _section_case(table: CaseTableComparison, figures: dict[str, Figure]) -> list[Block]:
    heading = f"Table {table.table}: {_STUDY_NAMES[table.printed.study]}, {table.printed.response}"
    blocks: list[Block] = [Heading(heading), *(TableBlock(part) for part in _page_parts(_case_table(table)))]
    if f"table{table.table}" in figures:
        blocks.append(FigureBlock(figures[f"table{table.table}"]))
    return blocks


def paper_document(comparison: PaperComparison, figures: tuple[Figure, ...] | None = None) -> Document:
    """The reproduction report as a :class:`Document` (figures drawn if not given)."""
    drawn = {figure.name: figure for figure in (paper_figures(comparison) if figures is None else figures)}
    studies = " and ".join(Path(path).name for path in comparison.study_files.values())
    blocks: list[Block] = [
        Paragraph(
            f"robotol {comparison.robotol_version}, Monte Carlo seed {comparison.seed}. The paper's two case studies "
            f"were run as ordinary study files ({studies}, shipped in robotol/paper/studies/) through the same "
            "pipeline as 'robotol run'. Lengths in cm (two-link) and inches (Rhino), angles in degrees, S/N in dB "
            "(smaller-the-better, -10 log10 mean y^2)."
        ),
        Heading("Findings"),
        Bullets(paper_findings(comparison)),
    ]
    blocks += _section_case(comparison.case_tables["1"], drawn)
    blocks += [
        Heading("Table 2: ANOVA, two-link arm, position"),
        TableBlock(_anova_table(comparison.anova_tables["2"])),
    ]
    blocks += _section_case(comparison.case_tables["3"], drawn)
    blocks += _section_case(comparison.case_tables["4"], drawn)
    blocks += [
        Heading("Table 5: ANOVA, Rhino robot, position"),
        TableBlock(_anova_table(comparison.anova_tables["5"])),
        Heading("Table 6: ANOVA, Rhino robot, orientation"),
        TableBlock(_anova_table(comparison.anova_tables["6"])),
    ]
    if "anova" in drawn:
        blocks.append(FigureBlock(drawn["anova"]))
    blocks += [
        Heading("Percentage improvements and choices"),
        TableBlock(_improvements_table(comparison)),
        TableBlock(_choices_table(comparison)),
        Heading("Evaluation counts"),
        TableBlock(_evaluations_table(comparison)),
        Heading("Anomalies of the paper"),
    ]
    anomaly_figures = {3: "table3_residual", 7: "three_sigma"}
    for anomaly in comparison.anomalies:
        blocks += [
            Heading(f"{anomaly.number}. {anomaly.title}", level=3),
            Paragraph(anomaly.summary),
            Paragraph(anomaly.explanation),
            TableBlock(_evidence_table(anomaly)),
        ]
        if anomaly.series and anomaly.number in _SERIES_TABLES:
            blocks.append(TableBlock(_series_table(anomaly)))
        name = anomaly_figures.get(anomaly.number)
        if name in drawn:
            blocks.append(FigureBlock(drawn[name]))
    return Document(_TITLE, tuple(blocks))


def write_paper_files(
    comparison: PaperComparison, directory: str | os.PathLike[str], figures: Sequence[Figure] | None = None
) -> tuple[Path, ...]:
    """Write ``report.md``, ``report.html``, ``results.json`` and ``figures/*.png`` into an existing ``directory``.

    The caller makes it atomic (``robotol.atomic.atomic_directory``); returns the files written, relative to it.
    ``figures`` are the report's figures already drawn (:func:`robotol.paper.figures.paper_figures`, in report
    order); by default they are drawn here.
    """
    root = Path(directory)
    figures = paper_figures(comparison) if figures is None else tuple(figures)
    document = paper_document(comparison, figures)
    (root / FIGURE_DIRECTORY).mkdir(exist_ok=True)
    written = []
    for figure in figures:
        path = Path(FIGURE_DIRECTORY) / f"{figure.name}.png"
        (root / path).write_bytes(figure.png)
        written.append(path)
    outputs = {
        "results.json": paper_results_text(comparison),
        "report.md": render_markdown(document, FIGURE_DIRECTORY),
        "report.html": render_html(document),
    }
    for name, text in outputs.items():
        (root / name).write_text(text, encoding="utf-8")
        written.append(Path(name))
    return tuple(written)


def paper_summary_text(comparison: PaperComparison, directory: str | os.PathLike[str], files: int = 0) -> str:
    """What ``robotol paper`` prints: the findings, one line per anomaly, and where the report is."""
    lines = [f"robotol {comparison.robotol_version}: the paper reproduced (Monte Carlo seed {comparison.seed})", ""]
    lines += [f"- {finding}" for finding in paper_findings(comparison)]
    lines += ["", "Anomalies:"]
    for anomaly in comparison.anomalies:
        where = "text" if anomaly.table == "text" else f"Table {anomaly.table}"
        lines.append(f"  {anomaly.number}. [{where}] {anomaly.summary}")
    written = f" ({files} files)" if files else ""
    lines += ["", f"Report written to {directory}/{written}: report.md, report.html, results.json, {FIGURE_DIRECTORY}/"]
    return "\n".join(lines) + "\n"
