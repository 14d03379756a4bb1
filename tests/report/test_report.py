"""Report machinery: formatting, tables, self-contained HTML, Markdown, figures."""

import base64
import re

import numpy as np

from robotol.report import (
    Bullets,
    Column,
    Document,
    Heading,
    Paragraph,
    ResultTable,
    TableBlock,
    csv_text,
    format_cell,
    format_number,
    html_table,
    markdown_table,
    render_html,
    render_markdown,
    study_document,
)
from robotol.report.figures import study_figures
from robotol.study import run_study, study_from_text
from study_samples import TWO_FACTOR_STUDY

TABLE = ResultTable(
    "demo",
    "Demo table",
    (Column("name", kind="text"), Column("S/N", "dB", "db"), Column("share", "%", "percent"), Column("x", "cm")),
    (("a|b", 12.34567, 50.0, 0.015), ("c", float("nan"), None, 123456.0)),
    note="a note",
)

STUDY = TWO_FACTOR_STUDY + '[[factors]]\nparameter = "theta2"\ntolerances_deg = [0.15, 0.3]\n[estimators.analytic]\n'


def test_format_rounds_only_for_people():
    assert format_cell(12.34567, "db") == "12.346"
    assert format_cell(50.0, "percent") == "50.00"
    assert format_cell(float("nan"), "value") == "–"
    assert format_cell(True, "bool") == "yes"
    assert format_number(0.015) == "0.015"
    assert format_number(123456.0) == "1.235e5"
    assert format_cell(1e-9, "probability") == "< 1e-6"


def test_csv_keeps_full_precision_and_units():
    text = csv_text(TABLE)
    assert text.splitlines()[0] == "name,S/N (dB),share (%),x (cm)"
    assert "a|b,12.34567,50.0,0.015" in text
    assert "c,nan,,123456.0" in text


def test_markdown_and_html_tables():
    markdown = markdown_table(TABLE)
    assert "| name | S/N (dB) | share (%) | x (cm) |" in markdown
    assert "a\\|b" in markdown and "*a note*" in markdown
    html = html_table(TABLE)
    assert "<caption>Demo table</caption>" in html
    assert '<td class="number">12.346</td>' in html


def test_html_is_self_contained():
    result = run_study(study_from_text(STUDY, origin="r.toml", base_directory="."))
    figures = study_figures(result)
    html = render_html(study_document(result, figures))
    assert not re.search(r'(src|href)="(?!data:)', html)
    assert "http://" not in html and "https://" not in html
    sources = re.findall(r'src="data:image/png;base64,([A-Za-z0-9+/=]+)"', html)
    assert len(sources) == len(figures) == 3
    for source, figure in zip(sources, figures, strict=True):
        assert base64.b64decode(source) == figure.png


def test_document_renders_every_block():
    document = Document(
        "Title <&>", (Heading("Part"), Paragraph("text & more"), Bullets(("one", "two")), TableBlock(TABLE))
    )
    markdown = render_markdown(document)
    assert markdown.startswith("# Title <&>\n") and "- two" in markdown and "**Demo table**" in markdown
    html = render_html(document)
    assert "<title>Title &lt;&amp;&gt;</title>" in html and "<li>two</li>" in html


def test_findings_state_the_ranking():
    result = run_study(study_from_text(STUDY, origin="r.toml", base_directory="."))
    markdown = render_markdown(study_document(result))
    assert "## Findings" in markdown
    contributions = {row.source: row.contribution_percent for row in result.analysis("position").anova.term_rows}
    top = max(contributions, key=contributions.get)
    assert f"largest contributions {top} {contributions[top]:.1f} %" in markdown
    assert np.isfinite(contributions[top])


def test_unreachable_table_of_a_study_without_pose_sets_is_empty():
    # A study without [[pose_sets]] has no workspace and so no unreachable points: an empty table, not a crash.
    from robotol.report.workspace_tables import unreachable_table

    result = run_study(study_from_text(STUDY, origin="r.toml", base_directory="."))
    assert result.workspace is None
    table = unreachable_table(result)
    assert table.rows == ()
    assert [column.name for column in table.columns][:2] == ["point", "pose set"]
