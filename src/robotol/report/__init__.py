"""robotol.report: what the user reads. Tables, figures, Markdown and self-contained HTML; the only place that
rounds or formats numbers.

Public names
------------
write_study_report(result, directory, *, force=False) -> Path
    results.json, CSV tables, figures/*.png, report.md and report.html, written atomically.
study_document(result, figures=None) -> Document, findings(result)
    The study report as a document model.
Document, Heading, Paragraph, Bullets, TableBlock, FigureBlock, render_markdown, render_html
    The document model and its renderers (reusable by other reports).
Figure, png_bytes, study_figures
    Figures as PNG bytes (matplotlib Agg canvas).
Column, ResultTable, result_tables(result) -> tuple[ResultTable, ...], report_frames(result) -> dict
    A study result as the report's tables of raw values with units in the headers, or those tables as pandas
    frames by table name.
csv_text, markdown_table, html_table, format_cell, csv_cell, format_number
    Tables and number formatting.
TerminalProgress, LineProgress, progress_for
    Progress on stderr: a bar on a terminal, else a line per chunk of work (at most every 5 s).
"""

from robotol.report.document import (
    Block,
    Bullets,
    Document,
    FigureBlock,
    Heading,
    Paragraph,
    TableBlock,
    render_html,
    render_markdown,
)
from robotol.report.figures import Figure, new_figure, png_bytes, study_figures
from robotol.report.format import csv_cell, format_cell, format_number
from robotol.report.progress import LineProgress, TerminalProgress, progress_for
from robotol.report.result_tables import Column, ResultTable, report_frames, result_tables
from robotol.report.study_report import findings, study_document, write_study_report
from robotol.report.tables import csv_text, html_table, markdown_table

__all__ = [
    "Block",
    "Bullets",
    "Column",
    "Document",
    "Figure",
    "FigureBlock",
    "Heading",
    "LineProgress",
    "Paragraph",
    "ResultTable",
    "TableBlock",
    "TerminalProgress",
    "csv_cell",
    "csv_text",
    "findings",
    "format_cell",
    "format_number",
    "html_table",
    "markdown_table",
    "new_figure",
    "png_bytes",
    "progress_for",
    "render_html",
    "render_markdown",
    "report_frames",
    "result_tables",
    "study_document",
    "study_figures",
    "write_study_report",
]
