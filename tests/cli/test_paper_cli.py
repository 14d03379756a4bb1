"""End to end: ``robotol paper`` reproduces the paper's tables within the tolerances of docs/paper.md and reports every
anomaly of docs/paper.md; its HTML report renders in a real headless browser.

The command runs once for the whole module (it takes a few seconds); every test reads what it wrote.
"""

import importlib.util
import io
import json
import re
import sys
from pathlib import Path

import numpy as np
import pytest

from robotol.cli import main
from robotol.paper.printed import ANOVA_TABLES, CASE_TABLES, IMPROVEMENTS


def _load_browser_helper():
    # The report tests' headless-Chromium helper (tests/report/browser.py), shared rather than copied.
    path = Path(__file__).resolve().parents[1] / "report" / "browser.py"
    specification = importlib.util.spec_from_file_location("report_browser_helper", path)
    module = importlib.util.module_from_spec(specification)
    specification.loader.exec_module(module)
    return module


browser = _load_browser_helper()


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    """(output directory, stdout, results.json) of one ``robotol paper --out DIR`` run."""
    directory = tmp_path_factory.mktemp("paper") / "paper-report"
    capture = pytest.MonkeyPatch()
    buffer = io.StringIO()
    capture.setattr(sys, "stdout", buffer)
    try:
        code = main(["paper", "--out", str(directory)])
    finally:
        capture.undo()
    assert code == 0
    results = json.loads((directory / "results.json").read_text(encoding="utf-8"))
    return directory, buffer.getvalue(), results


def _rows(results, table):
    return results["tables"][table]["rows"]


def _column(results, table, key):
    return np.array([row[key] for row in _rows(results, table)], dtype=float)


def test_writes_every_output_file(report):
    directory, _, _ = report
    for name in ("report.md", "report.html", "results.json"):
        assert (directory / name).stat().st_size > 0
    figures = sorted(path.name for path in (directory / "figures").glob("*.png"))
    assert figures == sorted(
        ["table1.png", "table3.png", "table4.png", "anova.png", "table3_residual.png", "three_sigma.png"]
    )
    for path in (directory / "figures").glob("*.png"):
        assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    # No staging leftovers next to the output.
    assert [path.name for path in directory.parent.iterdir()] == ["paper-report"]


def test_results_json_has_the_issue_shape(report):
    _, _, results = report
    assert {"robotol_version", "seed", "tables", "improvements", "evaluations", "anomalies"} <= set(results)
    assert isinstance(results["robotol_version"], str) and results["seed"] == 0
    assert set(results["tables"]) == {"1", "2", "3", "4", "5", "6"}
    case_keys = {"case", "tolerances", "taguchi_sn", "montecarlo_sn", "analytic_sn", "paper_taguchi_sn"}
    for key, printed in CASE_TABLES.items():
        rows = _rows(results, key)
        assert [row["case"] for row in rows] == list(range(1, printed.cases + 1))
        for row, tolerances in zip(rows, printed.tolerances, strict=True):
            assert case_keys | {"paper_montecarlo_sn"} <= set(row)
            assert list(row["tolerances"]) == list(printed.factors)
            assert list(row["tolerances"].values()) == pytest.approx(list(tolerances))
    assert list(_rows(results, "1")[0]["tolerances"]) == ["L1", "L2", "theta1", "theta2"]
    assert all("as_published_sn" in row for row in _rows(results, "4"))
    anova_keys = {"source", "df", "ss", "ms", "f", "p", "paper_ss", "paper_f"}
    for key, printed in ANOVA_TABLES.items():
        rows = _rows(results, key)
        assert [row["source"] for row in rows] == list(printed.sources)
        assert rows[-1]["source"] == "Error"
        assert all(anova_keys <= set(row) for row in rows)
        assert [row["df"] for row in rows] == list(printed.df)
    for entry in results["improvements"]:
        assert {"table", "case", "reference", "percent", "paper_percent"} <= set(entry)
    assert results["evaluations"]["taguchi"] == 512 and results["evaluations"]["montecarlo"] == 320_000


def test_table1_taguchi_to_the_printed_two_decimals_except_the_anomalies(report):
    _, _, results = report
    computed = _column(results, "1", "taguchi_sn")
    printed = CASE_TABLES["1"].taguchi_sn
    regular = [index for index in range(16) if index + 1 not in (8, 12, 13)]
    np.testing.assert_array_equal(np.round(computed[regular], 2), printed[regular])
    # Cases 8 and 12 sit on the rounding boundary (19.295): within a hundredth of the printed 19.29.
    assert np.all(np.abs(computed[[7, 11]] - 19.295) < 0.001)
    # Case 13: 23.51 against the printed 23.32 (anomaly 1).
    assert round(computed[12], 2) == 23.51


def test_table3_taguchi_within_a_hundredth_db(report):
    _, _, results = report
    np.testing.assert_allclose(_column(results, "3", "taguchi_sn"), CASE_TABLES["3"].taguchi_sn, atol=0.01)


@pytest.mark.parametrize("table", ["1", "3"])
def test_monte_carlo_within_a_tenth_db(report, table):
    # Seed-dependent, as the estimator's own test: the default seed 0 is one that keeps every case within 0.1 dB.
    _, _, results = report
    np.testing.assert_allclose(_column(results, table, "montecarlo_sn"), CASE_TABLES[table].montecarlo_sn, atol=0.1)


@pytest.mark.parametrize("table", ["1", "3", "4"])
def test_analytic_agrees_with_monte_carlo(report, table):
    _, _, results = report
    np.testing.assert_allclose(
        _column(results, table, "analytic_sn"), _column(results, table, "montecarlo_sn"), atol=0.1
    )


def test_table4_as_published_recomputation_matches_the_print(report):
    _, _, results = report
    np.testing.assert_allclose(_column(results, "4", "as_published_sn"), CASE_TABLES["4"].taguchi_sn, atol=2.5e-4)
    correct = _column(results, "4", "taguchi_sn")
    assert correct[0] - correct[-1] == pytest.approx(20 * np.log10(2), abs=0.01)


@pytest.mark.parametrize("table", ["2", "5"])
def test_anova_sums_of_squares_within_one_percent(report, table):
    _, _, results = report
    for row in _rows(results, table):
        assert row["ss"] == pytest.approx(row["paper_ss"], rel=0.01), row["source"]


def test_table6_is_reported_as_not_reproduced(report):
    _, _, results = report
    assert any(abs(row["ss"] - row["paper_ss"]) / row["paper_ss"] > 0.3 for row in _rows(results, "6"))


def test_improvement_percentages_reproduce_where_the_notes_say(report):
    _, _, results = report
    by_paper = {entry["paper_percent"]: entry for entry in results["improvements"]}
    assert sorted(by_paper) == sorted(item.percent for item in IMPROVEMENTS)
    for percent in (17.48, 27.14, 31.60, 8.00, 15.15):
        assert by_paper[percent]["percent"] == pytest.approx(percent, abs=0.02)
        assert by_paper[percent]["reproduces"] is True
    # 2.57 reproduces from the S/N at the printed two decimals, as the paper computed it.
    assert by_paper[2.57]["percent_at_printed_precision"] == pytest.approx(2.57, abs=0.005)
    # 22.41 rests on the misprinted case 13 and 28.57 on the wrong Table 4: neither reproduces.
    assert by_paper[22.41]["reproduces"] is False and by_paper[28.57]["reproduces"] is False
    assert [choice["agrees"] for choice in results["choices"]] == [True, True, True, True]


def test_every_anomaly_of_the_notes_is_reported_with_evidence(report):
    _, _, results = report
    anomalies = results["anomalies"]
    assert len(anomalies) == 7
    assert [entry["table"] for entry in anomalies] == ["1", "2", "3", "4", "5", "6", "text"]
    for entry in anomalies:
        assert entry["summary"] and entry["explanation"] and entry["evidence"]
    evidence = {entry["number"]: entry["evidence"] for entry in anomalies}
    assert evidence[1]["case13_taguchi"]["computed"] == pytest.approx(23.51, abs=0.005)
    assert abs(evidence[2]["ss_gap"]["computed"]) < 1e-9 and evidence[2]["ss_gap"]["printed"] == pytest.approx(0.001)
    assert evidence[3]["max_abs_residual"]["computed"] > 10 * evidence[3]["printing_half_unit"]["computed"]
    assert evidence[4]["drop_case1_to_case32"]["printed"] == pytest.approx(16.99, abs=0.01)
    assert evidence[4]["improvement_case18_as_published"]["computed"] == pytest.approx(28.57, abs=0.01)
    assert evidence[5]["f_computed"]["computed"] == pytest.approx(39.1, abs=0.5)
    assert evidence[6]["best_relative_error"]["computed"] > 0.3
    assert all(evidence[6][f"p_theta{index}"]["computed"] < 0.01 for index in range(1, 6))
    assert evidence[7]["offset_sigma_third"]["computed"] == pytest.approx(9.54, abs=0.1)
    assert evidence[7]["offset_uniform"]["computed"] == pytest.approx(4.77, abs=0.1)


def test_markdown_report_shows_every_table_and_anomaly(report):
    directory, _, _ = report
    text = (directory / "report.md").read_text(encoding="utf-8")
    for table in ("1", "2", "3", "4", "5", "6"):
        assert f"**Table {table}:" in text
    for number in range(1, 8):
        assert re.search(rf"^### {number}\. ", text, flags=re.MULTILINE)
    for name in ("table1", "table3", "table4", "anova", "table3_residual", "three_sigma"):
        assert f"(figures/{name}.png)" in text
    assert "320000" in text.replace(",", "") and "625" in text


def test_summary_on_standard_output(report):
    directory, output, _ = report
    assert output.startswith("robotol ")
    assert "Anomalies:" in output and str(directory) in output
    assert len(re.findall(r"^  \d\. \[", output, flags=re.MULTILINE)) == 7
    # Each agreement names both sides; Table 6 is measured as anomaly 6 measures it.
    assert "robotol's Taguchi within 0.0065 dB of the printed Taguchi column" in output
    assert "robotol's Monte Carlo within 0.0223 dB of the printed Monte Carlo column" in output
    assert "robotol's analytic within 5.5e-06 dB of robotol's Taguchi" in output
    assert "main-effect SS (12.8617 dB^2 each) are 56 % below the printed 29.0870 dB^2" in output
    assert "closest: 56 % off" in output and "largest SS difference" not in output


def test_existing_output_is_refused_without_force(report, capsys):
    directory, _, _ = report
    before = (directory / "results.json").read_bytes()
    assert main(["paper", "--out", str(directory)]) == 2
    assert "not empty" in capsys.readouterr().err
    assert (directory / "results.json").read_bytes() == before


@browser.skip_without_chromium
def test_html_report_renders_its_tables_and_figures_in_chromium(report, tmp_path):
    directory, _, _ = report
    html = (directory / "report.html").read_text(encoding="utf-8")
    assert "http://" not in html and "https://" not in html  # self-contained
    page = tmp_path / "probe.html"
    page.write_text(browser.with_image_probe(html), encoding="utf-8")
    dom = browser.dump_dom(page)
    # The probe script records on <body> how many images the page has and how many decoded.
    assert 'data-images="6"' in dom and 'data-images-decoded="6"' in dom
    for table in ("1", "2", "3", "4", "5", "6"):
        assert f'id="table-paper_table{table}"' in dom
    assert dom.count("<table") >= 6 + 7  # the six paper tables and an evidence table per anomaly
    # Table 1 has its 16 cases as rows.
    table1 = dom[dom.index('id="table-paper_table1"') :]
    table1 = table1[: table1.index("</table>")]
    assert table1.count("<tr>") == 1 + 16
    for number in range(1, 8):
        assert re.search(rf"<h3>{number}\. ", dom)


def test_missing_parent_directory_is_a_one_line_error(tmp_path, capsys):
    assert main(["paper", "--out", str(tmp_path / "no" / "such" / "dir")]) == 2
    error = capsys.readouterr().err
    assert error.startswith("robotol: error: ") and error.count("\n") == 1
    assert not (tmp_path / "no").exists()


def test_seed_and_json_format(tmp_path, capsys, report):
    _, _, default = report
    assert main(["paper", "--out", str(tmp_path / "out"), "--seed", "3", "--format", "json"]) == 0
    printed_json = json.loads(capsys.readouterr().out)
    written = json.loads((tmp_path / "out" / "results.json").read_text(encoding="utf-8"))
    assert printed_json == written and written["seed"] == 3
    # The seed moves the Monte Carlo column only.
    assert _column(written, "1", "taguchi_sn").tolist() == _column(default, "1", "taguchi_sn").tolist()
    assert _column(written, "1", "montecarlo_sn").tolist() != _column(default, "1", "montecarlo_sn").tolist()


def test_negative_seed_is_a_one_line_error(tmp_path, capsys):
    assert main(["paper", "--out", str(tmp_path / "out"), "--seed", "-1"]) == 2
    error = capsys.readouterr().err
    assert error == "robotol: error: Monte Carlo seed -1: expected an integer from 0 to 2^63 - 1\n"
    assert not (tmp_path / "out").exists() and list(tmp_path.iterdir()) == []


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads the process table from /proc")
def test_killing_the_command_leaves_no_process_behind(tmp_path):
    import os
    import signal
    import subprocess
    import time

    from robotol.cli._engine import machine_cores

    if machine_cores() < 2:
        pytest.skip("one core: robotol paper starts no other process")
    out = tmp_path / "out"
    command = subprocess.Popen(
        [sys.executable, "-m", "robotol", "paper", "--out", str(out)],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )

    def children() -> list[int]:
        found = []
        for entry in os.listdir("/proc"):
            if entry.isdigit():
                try:
                    with open(f"/proc/{entry}/cmdline", "rb") as file:
                        if str(out).encode() in file.read():
                            found.append(int(entry))
                except OSError:
                    continue
        return [pid for pid in found if pid != command.pid]

    deadline = time.monotonic() + 30
    while not children() and command.poll() is None and time.monotonic() < deadline:
        time.sleep(0.01)
    if command.poll() is not None:
        pytest.skip("the command ended before its drawing process could be seen")
    command.send_signal(signal.SIGKILL)  # no chance to shut its pool down
    command.wait()
    deadline = time.monotonic() + 10
    while children() and time.monotonic() < deadline:
        time.sleep(0.05)
    assert children() == []
    assert not out.exists()
