"""The reproduction report's words: every number of the findings says what it is compared with, Table 6's finding
measures what anomaly 6 measures, and every table column carries its unit."""

import re

import numpy as np
import pytest

from robotol.paper.reproduce import reproduce_paper
from robotol.report.paper_report import _anova_table, _case_table, _evidence_table, _series_table, paper_findings


@pytest.fixture(scope="module")
def comparison():
    return reproduce_paper()


@pytest.fixture(scope="module")
def findings(comparison):
    return paper_findings(comparison)


def _finding(findings, start):
    (line,) = [line for line in findings if line.startswith(start)]
    return line


def test_every_agreement_names_both_sides(findings):
    # "X within N dB ..." must name what it is within: a printed column or robotol's own Taguchi S/N.
    comparisons = re.findall(r"(robotol's [\w -]+?) (?:is )?within ([\d.e+-]+) (dB|%) of ([^,;.]+)", " ".join(findings))
    assert len(comparisons) == 7
    for subject, _, _, reference in comparisons:
        assert reference.startswith(("the printed", "robotol's Taguchi")), (subject, reference)
    # No bare "Taguchi within" / "Monte Carlo within" without saying whose.
    for line in findings:
        assert not re.search(r"(?<!robotol's )(Taguchi|Monte Carlo|analytic) within", line), line


def test_table3_finding_compares_each_estimator_with_its_column(findings, comparison):
    table = comparison.case_tables["3"]
    line = _finding(findings, "Table 3 ")
    assert (
        f"robotol's Taguchi within {np.abs(table.taguchi_difference).max():.4f} dB of the printed Taguchi column"
        in line
    )
    assert (
        f"robotol's Monte Carlo within {np.abs(table.montecarlo_difference).max():.4f} dB of the printed Monte "
        "Carlo column" in line
    )
    assert (
        f"robotol's analytic within {np.abs(table.analytic_sn - table.taguchi_sn).max():.1e} dB of robotol's " in line
    )
    assert "0.0065 dB of the printed Taguchi column" in line and "0.0223 dB of the printed Monte Carlo column" in line


def test_table1_finding_compares_each_estimator_with_its_column(findings, comparison):
    table = comparison.case_tables["1"]
    line = _finding(findings, "Table 1 ")
    assert "robotol's Taguchi S/N rounds to the printed Taguchi column in 13 of 16 cases" in line
    assert "0.187 dB above the printed value" in line
    assert (
        f"robotol's Monte Carlo is within {np.abs(table.montecarlo_difference).max():.3f} dB of the printed Monte "
        "Carlo column" in line
    )
    assert "of robotol's Taguchi" in line


def test_table6_finding_measures_what_anomaly_6_measures(findings, comparison):
    line = _finding(findings, "ANOVA")
    anomaly = next(item for item in comparison.anomalies if item.table == "6")
    closest = re.search(r"closest: (\d+) % off", anomaly.summary).group(1)
    table = comparison.anova_tables["6"]
    main = 100.0 * abs(table.ss_relative_difference[0])
    assert f"{main:.0f}" == closest == "56"
    assert f"main-effect SS ({table.ss[0]:.4f} dB^2 each) are {closest} % below the printed 29.0870 dB^2" in line
    assert "error SS (15.2843 dB^2) is 234 % above the printed 4.5735 dB^2" in line
    assert f"no S/N data tried comes closer than {closest} %" in line
    assert "largest SS difference" not in line


def test_table4_finding_says_which_s_n_against_which_column(findings):
    line = _finding(findings, "Table 4 ")
    assert "robotol's as-published running-sum recomputation is within 0.0002 dB of the printed Taguchi column" in line
    assert "robotol's correct Taguchi S/N differs from that column by up to 9.17 dB" in line


_PURE_NUMBERS = {"case", "source", "DF", "paper F", "robotol F", "paper P", "robotol p"}


def test_every_table_column_has_a_unit(comparison):
    tables = [_case_table(table) for table in comparison.case_tables.values()]
    tables += [_anova_table(table) for table in comparison.anova_tables.values()]
    for table in tables:
        for column in table.columns:
            assert column.unit or column.name in _PURE_NUMBERS, (table.name, column.name)
    anova = _anova_table(comparison.anova_tables["2"])
    assert {column.name: column.unit for column in anova.columns}["robotol SS"] == "dB^2"
    headers = [column.header for column in _case_table(comparison.case_tables["4"]).columns]
    assert "robotol TM - paper TM (dB)" in headers and "robotol as-published - paper TM (dB)" in headers


def test_evidence_units_and_formats(comparison):
    evidence = {anomaly.number: _evidence_table(anomaly) for anomaly in comparison.anomalies}
    rows = {row[0]: row for row in evidence[2].rows}
    # Sums of squares are in dB^2, at the paper's four decimals; pure numbers are marked, never left blank.
    assert rows["SS(L1)"][1:] == ("0.8946", "0.8977", "dB^2")
    assert rows["SS(L1) - SS(L2)"][2] == "0.0010"
    for table in evidence.values():
        assert all(row[3] for row in table.rows), table.name
    f_rows = {row[0]: row for row in evidence[5].rows}
    assert f_rows["printed F of theta2 x theta4"][1:] == ("35.8194", "35.8194", "–")


def test_series_columns_use_one_format_and_printed_columns_the_papers_decimals(comparison):
    anomalies = {anomaly.number: anomaly for anomaly in comparison.anomalies}
    residual = _series_table(anomalies[3])
    # Anomaly 3's residuals span 3e-4 to 7e-3 dB: all at four decimals, not a mix of 0.0025 and 6.32e-04.
    assert all(re.fullmatch(r"-?\d\.\d{4}", row[1]) for row in residual.rows)
    assert all("e-" in row[2] for row in residual.rows)
    three_sigma = _series_table(anomalies[7])
    assert three_sigma.rows[0][-1] == "25.08" and three_sigma.rows[0][1] == f"{anomalies[7].series[0].values[0]:.4f}"


def test_table4_is_split_to_fit_the_page_in_markdown_and_html(comparison):
    from robotol.report.document import TableBlock, render_html, render_markdown
    from robotol.report.paper_report import MAX_PAGE_COLUMNS, paper_document

    document = paper_document(comparison, figures=())
    tables = [block.table for block in document.blocks if isinstance(block, TableBlock)]
    assert all(len(table.columns) <= MAX_PAGE_COLUMNS for table in tables), [len(t.columns) for t in tables]
    parts = [table for table in tables if table.name.startswith("paper_table4")]
    assert [table.name for table in parts] == ["paper_table4", "paper_table4_differences"]
    full = _case_table(comparison.case_tables["4"])
    shown = [column.name for column in parts[0].columns] + [column.name for column in parts[1].columns[1:]]
    assert shown == [column.name for column in full.columns]
    assert all(part.columns[0].name == "case" and len(part.rows) == len(full.rows) for part in parts)
    # No Markdown table row is wider than a page's worth of columns.
    for line in render_markdown(document).splitlines():
        if line.startswith("|"):
            assert line.count("|") - 1 <= MAX_PAGE_COLUMNS, line[:80]
    html = render_html(document)
    assert 'id="table-paper_table4"' in html and 'id="table-paper_table4_differences"' in html
