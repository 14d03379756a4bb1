"""``robotol analyze`` end to end: JSON and text output, pooling, full factorials, and bad input (exit 2)."""

import json
from pathlib import Path

import numpy as np
import pytest

from robotol.cli import main

DATA = Path(__file__).resolve().parents[1] / "data" / "analysis"


def _json(capsys, *argv):
    assert main(["analyze", *argv, "--format", "json"]) == 0
    return json.loads(capsys.readouterr().out)


def test_full_factorial_raw_anova_matches_the_hand_computation(capsys):
    # tests/analysis/test_anova.py works this 2 x 2 out by hand: SS 220.5, 84.5, 12.5, error 14 on 4 DF.
    document = _json(
        capsys,
        str(DATA / "measured_2x2.csv"),
        "--array",
        "full-factorial",
        "--factors",
        "A,B",
        "--interactions",
        "AxB",
        "--anova-on",
        "raw",
    )
    rows = {row["source"]: row for row in document["anova"]}
    assert [rows[name]["ss"] for name in ("A", "B", "AxB", "error")] == pytest.approx([220.5, 84.5, 12.5, 14.0])
    assert rows["A"]["f"] == pytest.approx(63.0)
    assert rows["error"]["df"] == 4 and rows["error"]["f"] is None
    assert set(rows["A"]) == {"source", "df", "ss", "ms", "f", "p", "contribution_percent", "pooled"}
    assert document["array"] == "L4(2^2)"
    # S/N per row: -10 log10((10^2 + 12^2) / 2) = -20.8636 dB
    assert document["sn"][0] == pytest.approx(-10 * np.log10(122.0))
    assert document["response_table"]["factors"][0]["response_means"] == pytest.approx([13.0, 23.5])


def test_orthogonal_array_with_columns_interaction_and_auto_pooling(capsys):
    argv = [str(DATA / "l8_measured.csv"), "--array", "L8", "--factors", "A,B,C", "--columns", "1,2,4"]
    document = _json(capsys, *argv, "--interactions", "AxB", "--pool", "C")
    rows = {row["source"]: row for row in document["anova"]}
    assert rows["C"]["pooled"] and rows["error"]["df"] == 4
    assert document["pooling_rule"] == "named terms pooled: C"
    assert [factor["column"] for factor in document["factors"]] == [1, 2, 4]
    assert document["response_table"]["factors"][0]["rank"] == 1
    assert "A" in document["significant"]
    # The S/N ANOVA's total SS is the spread of the 8 per-run S/N values.
    sn = np.array(document["sn"])
    assert rows["total"]["ss"] == pytest.approx(np.sum((sn - sn.mean()) ** 2))
    automatic = _json(capsys, *argv, "--interactions", "AxB", "--pool", "auto")
    assert "pool-up" in automatic["pooling_rule"]
    assert automatic["prediction"]["levels"] == [1, 1, 1]


def test_text_output_is_a_table(capsys):
    argv = [str(DATA / "l8_measured.csv"), "--array", "L8(2^7)", "--factors", "A,B,C", "--columns", "1,2,4"]
    assert main(["analyze", *argv, "--interactions", "AxB"]) == 0
    out = capsys.readouterr().out
    assert "Response table" in out and "ANOVA (on per-run S/N)" in out
    assert any(line.split()[:2] == ["error", "3"] for line in out.splitlines())
    assert "pooling: no pooling" in out


def test_saturated_design_warns(capsys):
    document = _json(capsys, str(DATA / "measured_2x2.csv"), "--array", "L4", "--factors", "A,B,C")
    assert document["anova"][-2]["df"] == 0
    assert any("saturated" in warning for warning in document["warnings"])
    assert document["lenth"]["pseudo_standard_error"] > 0


@pytest.mark.parametrize(
    ("content", "argv", "message"),
    [
        ("1,2\n3,4\n5,6\n", ["--array", "L4", "--factors", "A,B"], "3 data rows, expected 4"),
        ("1,2\n3,4\n5,x\n7,8\n", ["--array", "L4", "--factors", "A,B"], "line 3: column 2: 'x' is not a number"),
        ("1,2\n3,4\n5\n7,8\n", ["--array", "L4", "--factors", "A,B"], "line 3: 1 cells, expected 2"),
        ("1,2\n3,4\n5,6\n7,8\n", ["--array", "L5", "--factors", "A,B"], "L5"),
        ("1,2\n3,4\n5,6\n7,8\n", ["--array", "L4", "--factors", "A,B", "--columns", "1,9"], "column 9"),
        ("1,2\n3,4\n5,6\n7,8\n", ["--array", "L4", "--factors", "A,B", "--interactions", "AxZ"], "AxZ"),
        ("1,2\n3,4\n5,6\n7,8\n", ["--array", "L4", "--factors", "A,B,C", "--interactions", "AxB"], "aliased"),
        ("", ["--array", "L4", "--factors", "A,B"], "empty file"),
    ],
)
def test_bad_input_exits_2_with_one_line(tmp_path, capsys, content, argv, message):
    path = tmp_path / "data.csv"
    path.write_text(content, encoding="utf-8")
    assert main(["analyze", str(path), *argv]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    assert captured.err.startswith("robotol: error: ") and captured.err.count("\n") == 1
    assert message in captured.err


def test_the_default_columns_say_which_effects_are_aliased(tmp_path, capsys):
    # Three factors on columns 1, 2, 3 of L8: the third sits on the AxB column.
    path = tmp_path / "data.csv"
    path.write_text("1,2\n3,4\n5,6\n7,8\n1,2\n3,4\n5,6\n7,8\n", encoding="utf-8")
    assert main(["analyze", str(path), "--array", "L8", "--factors", "A,B,C"]) == 0
    assert "aliases (effect = two-factor interactions on its columns): A = BxC; B = AxC; C = AxB" in (
        capsys.readouterr().out
    )
    document = _json(capsys, str(path), "--array", "L8", "--factors", "A,B,C")
    assert {"effect": "C", "aliased_with": ["AxB"]} in document["aliases"]
    free = _json(capsys, str(path), "--array", "L8", "--factors", "A,B,C", "--columns", "1,2,4")
    assert free["aliases"] == []
    assert _json(capsys, str(path), "--array", "full-factorial", "--factors", "A,B,C")["aliases"] is None
