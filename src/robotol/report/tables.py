"""Rendering :class:`robotol.report.study_tables.ResultTable` as CSV, Markdown and HTML.

Public names: ``csv_text(table)``, ``markdown_table(table)``, ``html_table(table)``.
"""

from __future__ import annotations

import csv
import html
import io

from robotol.report.format import csv_cell, format_cell
from robotol.report.study_tables import ResultTable


def csv_text(table: ResultTable) -> str:
    """The table as CSV: a header row with units, then raw values at full precision."""
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow([column.header for column in table.columns])
    for row in table.rows:
        writer.writerow([csv_cell(value) for value in row])
    return buffer.getvalue()


def _markdown_escape(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def markdown_table(table: ResultTable, *, title_level: int = 0) -> str:
    """The table as a GitHub-flavoured Markdown table (rounded for reading), with its note below it."""
    lines = []
    if title_level:
        lines += [f"{'#' * title_level} {table.title}", ""]
    headers = [_markdown_escape(column.header) for column in table.columns]
    lines.append("| " + " | ".join(headers) + " |")
    aligns = ["---" if column.kind == "text" else "---:" for column in table.columns]
    lines.append("| " + " | ".join(aligns) + " |")
    for row in table.rows:
        cells = [
            _markdown_escape(format_cell(value, column.kind)) for value, column in zip(row, table.columns, strict=True)
        ]
        lines.append("| " + " | ".join(cells) + " |")
    if table.note:
        lines += ["", f"*{_markdown_escape(table.note)}*"]
    return "\n".join(lines) + "\n"


def html_table(table: ResultTable, *, caption: bool = True) -> str:
    """The table as an HTML ``<table>`` (rounded for reading; numbers right-aligned), note as a caption line."""
    parts = [f'<table class="result" id="table-{html.escape(table.name)}">']
    if caption:
        parts.append(f"<caption>{html.escape(table.title)}</caption>")
    parts.append("<thead><tr>" + "".join(f"<th>{html.escape(column.header)}</th>" for column in table.columns))
    parts.append("</tr></thead><tbody>")
    for row in table.rows:
        cells = []
        for value, column in zip(row, table.columns, strict=True):
            css = "text" if column.kind == "text" else "number"
            cells.append(f'<td class="{css}">{html.escape(format_cell(value, column.kind))}</td>')
        parts.append("<tr>" + "".join(cells) + "</tr>")
    parts.append("</tbody></table>")
    if table.note:
        parts.append(f'<p class="note">{html.escape(table.note)}</p>')
    return "\n".join(parts) + "\n"
