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
Figure, png_bytes, study_figures, warm_up_drawing
    Figures as PNG bytes (matplotlib Agg canvas); ``warm_up_drawing()`` loads what the first figure would.
Column, ResultTable, result_tables(result) -> tuple[ResultTable, ...], report_frames(result) -> dict
    A study result as the report's tables of raw values with units in the headers, or those tables as pandas
    frames by table name.
csv_text, markdown_table, html_table, format_cell, csv_cell, format_number
    Tables and number formatting.
TerminalProgress, LineProgress, progress_for
    Progress on stderr: a bar on a terminal, else a line per chunk of work (at most every 5 s).
starter_study(robot_name) -> str, starter_urdf_study(urdf, *, reference), report_directory_name(file_name)
    The commented starter study file ``robotol init`` writes, and the report directory it suggests.
"""

from __future__ import annotations

from robotol._lazy import lazy_attributes

# Names are resolved on first use (as in ``robotol.study``): ``robotol init`` needs the starter text, not the
# document model, the figures and the study result they import (about a second).
_PUBLIC = {
    "Block": "robotol.report.document",
    "Bullets": "robotol.report.document",
    "Document": "robotol.report.document",
    "FigureBlock": "robotol.report.document",
    "Heading": "robotol.report.document",
    "Paragraph": "robotol.report.document",
    "TableBlock": "robotol.report.document",
    "render_html": "robotol.report.document",
    "render_markdown": "robotol.report.document",
    "Figure": "robotol.report.figures",
    "new_figure": "robotol.report.figures",
    "png_bytes": "robotol.report.figures",
    "study_figures": "robotol.report.figures",
    "warm_up_drawing": "robotol.report.figures",
    "csv_cell": "robotol.report.format",
    "format_cell": "robotol.report.format",
    "format_number": "robotol.report.format",
    "LineProgress": "robotol.report.progress",
    "TerminalProgress": "robotol.report.progress",
    "progress_for": "robotol.report.progress",
    "report_directory_name": "robotol.report.starter",
    "starter_study": "robotol.report.starter",
    "starter_urdf_study": "robotol.report.starter",
    "Column": "robotol.report.study_tables",
    "ResultTable": "robotol.report.study_tables",
    "report_frames": "robotol.report.study_tables",
    "result_tables": "robotol.report.study_tables",
    "findings": "robotol.report.study_report",
    "study_document": "robotol.report.study_report",
    "write_study_report": "robotol.report.study_report",
    "csv_text": "robotol.report.tables",
    "html_table": "robotol.report.tables",
    "markdown_table": "robotol.report.tables",
}

__all__ = sorted(_PUBLIC)


__getattr__, __dir__ = lazy_attributes(globals(), _PUBLIC)
