"""analyze_measurements: the analysis of measured data that ``robotol analyze`` is a shell over."""

import ast
import json
from pathlib import Path

import numpy as np
import pytest

import robotol.study.measured as measured
from robotol.analysis.measured import read_measurements
from robotol.cli import main
from robotol.errors import DataFileError, DesignError, UnknownNameError
from robotol.report.analysis_text import measured_document
from robotol.study import MeasuredAnalysis, analyze_measurements

DATA = Path(__file__).resolve().parents[1] / "data" / "analysis"
TWO_BY_TWO = DATA / "measured_2x2.csv"
L8 = DATA / "l8_measured.csv"


def test_the_hand_computed_two_by_two():
    # tests/analysis/test_anova.py works this 2 x 2 out by hand: SS 220.5, 84.5, 12.5, error 14 on 4 DF.
    result = analyze_measurements(
        TWO_BY_TWO, array="full-factorial", factors=["A", "B"], interactions=["AxB"], anova_on="raw"
    )
    assert isinstance(result, MeasuredAnalysis)
    assert [result.anova.row(name).ss for name in ("A", "B", "AxB")] == pytest.approx([220.5, 84.5, 12.5])
    assert result.anova.error.ss == pytest.approx(14.0) and result.anova.error.df == 4
    assert result.array == "L4(2^2)" and result.columns is None and result.aliases is None
    assert result.levels.tolist() == [[0, 0], [0, 1], [1, 0], [1, 1]]
    assert (result.runs, result.replicates) == (4, 2)
    assert result.sn[0] == pytest.approx(-10 * np.log10(122.0))
    # The raw-response ANOVA makes no S/N prediction.
    assert result.prediction is None
    assert not result.sn.flags.writeable and not result.levels.flags.writeable


def test_an_array_of_values_is_analysed_as_the_file_is():
    from_file = analyze_measurements(L8, array="L8", factors="ABC", columns=[1, 2, 4], interactions=[("A", "B")])
    values = read_measurements(L8).values
    from_array = analyze_measurements(
        np.array(values), array="L8", factors="ABC", columns=[1, 2, 4], interactions=["AxB"]
    )
    assert from_array.source == "<array>"
    np.testing.assert_array_equal(from_array.sn, from_file.sn)
    assert [row.ss for row in from_array.anova.rows] == [row.ss for row in from_file.anova.rows]
    assert from_file.significant == from_array.significant and "A" in from_file.significant
    assert from_file.prediction.settings[0].tolist() == [0, 0, 0]
    assert from_file.columns == (1, 2, 4) and from_file.aliases == ()
    one_column = analyze_measurements(values[:, 0], array="L8", factors="ABC", columns=[1, 2, 4])
    assert one_column.replicates == 1


def test_the_default_columns_name_the_aliases():
    result = analyze_measurements(L8, array="L8", factors=["A", "B", "C"])
    assert result.columns == (1, 2, 3)
    assert {(alias.effect, tuple(alias.aliased_with)) for alias in result.aliases} >= {("C", ("AxB",))}


@pytest.mark.parametrize(
    ("keywords", "error", "message"),
    [
        ({"array": "full-factorial", "columns": [1, 2]}, DesignError, "columns do not apply to a full factorial"),
        ({"array": "L4", "levels": [2, 2]}, DesignError, "levels apply only to a full factorial"),
        ({"array": "full-factorial", "levels": [2]}, DesignError, "gives 1 counts for 2 factors"),
        ({"array": "L4", "columns": [1]}, DesignError, "gives 1 columns for 2 factors"),
        ({"array": "L4", "columns": [1, 4]}, DesignError, r"column 4 is not a column of L4\(2\^3\) \(1 .. 3\)"),
        ({"array": "L4", "columns": [2, 2]}, DesignError, "assign one column to two factors"),
        ({"array": "L4", "factors": []}, DesignError, "factors is empty"),
        ({"array": "L4", "anova_on": "mean"}, UnknownNameError, "anova_on 'mean'; valid: sn, raw"),
        ({"array": "L4", "interactions": ["AxZ"]}, UnknownNameError, "AxZ"),
        ({"array": "L8"}, DataFileError, "4 data rows, expected 8"),
    ],
)
def test_bad_arguments_are_one_line_errors(keywords, error, message):
    arguments = {"factors": ["A", "B"], **keywords}
    with pytest.raises(error, match=message):
        analyze_measurements(TWO_BY_TWO, **arguments)


@pytest.mark.parametrize(
    ("values", "message"),
    [
        (np.ones((4, 2, 1)), r"must be \(runs, replicates\)"),
        (np.array([[1.0, np.nan]] * 4), "finite"),
        (np.ones((3, 2)), "3 data rows, expected 4"),
    ],
)
def test_bad_values_are_refused(values, message):
    with pytest.raises(DataFileError, match=message):
        analyze_measurements(values, array="L4", factors=["A", "B"])


def test_robotol_analyze_prints_the_document_of_the_library_result(monkeypatch, capsys):
    calls = []
    original = measured.analyze_measurements

    def spy(*arguments, **keywords):
        calls.append((arguments, keywords))
        return original(*arguments, **keywords)

    monkeypatch.setattr(measured, "analyze_measurements", spy)
    argv = [str(L8), "--array", "L8", "--factors", "A,B,C", "--columns", "1,2,4", "--interactions", "AxB"]
    assert main(["analyze", *argv, "--pool", "C,auto", "--format", "json"]) == 0
    printed = json.loads(capsys.readouterr().out)
    (arguments, keywords) = calls[0]
    assert keywords["columns"] == [1, 2, 4] and keywords["pool"] == ["C"] and keywords["auto_pool"] is True
    expected = measured_document(original(*arguments, **keywords))
    assert printed == json.loads(json.dumps(expected))


def test_the_cli_module_holds_no_analysis_of_its_own():
    source = (Path(measured.__file__).parents[1] / "cli" / "analyze.py").read_text(encoding="utf-8")
    imported = {node.module for node in ast.walk(ast.parse(source)) if isinstance(node, ast.ImportFrom) and node.module}
    assert not {name for name in imported if name.startswith(("robotol.analysis", "robotol.design"))}
    assert {"robotol.study.measured", "robotol.report.analysis_text"} <= imported
