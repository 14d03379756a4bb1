"""A small report document model rendered to Markdown and to one self-contained HTML file.

A :class:`Document` is a title and a sequence of blocks (headings, paragraphs, bullet lists, tables, figures).
``render_markdown`` refers to figures as files next to the report; ``render_html`` embeds them as base64 data
URIs and inlines its style sheet, so the HTML file needs nothing else (no network, no other file).

Public names: ``Heading``, ``Paragraph``, ``Bullets``, ``TableBlock``, ``FigureBlock``, ``Block``, ``Document``,
``render_markdown(document, figure_directory="figures")``, ``render_html(document)``.
"""

from __future__ import annotations

import base64
import html
from dataclasses import dataclass

from robotol.report.figures import Figure
from robotol.report.study_tables import ResultTable
from robotol.report.tables import html_table, markdown_table


@dataclass(frozen=True)
class Heading:
    """A section heading (``level`` 2 or more; the document title is level 1)."""

    text: str
    level: int = 2


@dataclass(frozen=True)
class Paragraph:
    """A paragraph of plain text (no markup)."""

    text: str


@dataclass(frozen=True)
class Bullets:
    """A bullet list of plain-text items."""

    items: tuple[str, ...]


@dataclass(frozen=True)
class TableBlock:
    """A result table."""

    table: ResultTable


@dataclass(frozen=True)
class FigureBlock:
    """A rendered figure."""

    figure: Figure


Block = Heading | Paragraph | Bullets | TableBlock | FigureBlock


@dataclass(frozen=True)
class Document:
    """A report: ``title`` and ``blocks`` in order."""

    title: str
    blocks: tuple[Block, ...]

    @property
    def figures(self) -> tuple[Figure, ...]:
        """The figures of the document, in order."""
        return tuple(block.figure for block in self.blocks if isinstance(block, FigureBlock))

    @property
    def tables(self) -> tuple[ResultTable, ...]:
        """The tables of the document, in order."""
        return tuple(block.table for block in self.blocks if isinstance(block, TableBlock))


def render_markdown(document: Document, figure_directory: str = "figures") -> str:
    """The document as Markdown; figure ``f`` is linked as ``<figure_directory>/<f.name>.png``."""
    parts = [f"# {document.title}", ""]
    for block in document.blocks:
        if isinstance(block, Heading):
            parts += [f"{'#' * max(2, block.level)} {block.text}", ""]
        elif isinstance(block, Paragraph):
            parts += [block.text, ""]
        elif isinstance(block, Bullets):
            parts += [*(f"- {item}" for item in block.items), ""]
        elif isinstance(block, TableBlock):
            parts += [f"**{block.table.title}**", "", markdown_table(block.table)]
        elif isinstance(block, FigureBlock):
            parts += [f"![{block.figure.title}]({figure_directory}/{block.figure.name}.png)", ""]
    return "\n".join(parts).rstrip() + "\n"


_STYLE = """
body { font-family: system-ui, -apple-system, "Segoe UI", Roboto, Helvetica, Arial, sans-serif; margin: 2em auto;
       max-width: 70em; padding: 0 1em; color: #222; line-height: 1.45; }
h1 { font-size: 1.6em; border-bottom: 2px solid #ddd; padding-bottom: 0.2em; }
h2 { font-size: 1.3em; margin-top: 1.8em; border-bottom: 1px solid #eee; }
h3 { font-size: 1.1em; margin-top: 1.4em; }
table.result { border-collapse: collapse; margin: 0.8em 0; font-size: 0.9em; }
table.result caption { text-align: left; font-weight: 600; padding: 0.3em 0; }
table.result th, table.result td { border: 1px solid #ccc; padding: 0.25em 0.6em; }
table.result th { background: #f3f3f3; }
td.number { text-align: right; font-variant-numeric: tabular-nums; }
td.text { text-align: left; }
p.note { font-size: 0.85em; color: #555; margin-top: -0.4em; }
figure { margin: 1em 0; }
figure img { max-width: 100%; height: auto; border: 1px solid #eee; }
figcaption { font-size: 0.85em; color: #555; }
.table-wrap { overflow-x: auto; }
"""


def _figure_html(figure: Figure) -> str:
    data = base64.b64encode(figure.png).decode("ascii")
    title = html.escape(figure.title)
    return (
        f'<figure id="figure-{html.escape(figure.name)}"><img alt="{title}" src="data:image/png;base64,{data}">'
        f"<figcaption>{title}</figcaption></figure>\n"
    )


def render_html(document: Document) -> str:
    """The document as one self-contained HTML5 file: inline CSS, figures as data URIs, no external resource."""
    title = html.escape(document.title)
    parts = [
        "<!DOCTYPE html>",
        '<html lang="en">',
        "<head>",
        '<meta charset="utf-8">',
        '<meta name="viewport" content="width=device-width, initial-scale=1">',
        f"<title>{title}</title>",
        f"<style>{_STYLE}</style>",
        "</head>",
        "<body>",
        f"<h1>{title}</h1>",
    ]
    for block in document.blocks:
        if isinstance(block, Heading):
            level = min(6, max(2, block.level))
            parts.append(f"<h{level}>{html.escape(block.text)}</h{level}>")
        elif isinstance(block, Paragraph):
            parts.append(f"<p>{html.escape(block.text)}</p>")
        elif isinstance(block, Bullets):
            parts.append("<ul>" + "".join(f"<li>{html.escape(item)}</li>" for item in block.items) + "</ul>")
        elif isinstance(block, TableBlock):
            parts.append(f'<div class="table-wrap">{html_table(block.table)}</div>')
        elif isinstance(block, FigureBlock):
            parts.append(_figure_html(block.figure))
    parts += ["</body>", "</html>"]
    return "\n".join(parts) + "\n"
