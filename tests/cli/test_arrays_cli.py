"""End to end: ``robotol arrays list|show|interactions|choose``."""

import json

import pytest

from robotol.cli import main
from robotol.design import catalogue_names, get_array


def run(capsys, *argv):
    code = main(list(argv))
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def test_list_json_names_runs_and_levels(capsys):
    code, out, _ = run(capsys, "arrays", "list", "--format", "json")
    assert code == 0
    listing = json.loads(out)
    assert [entry["name"] for entry in listing] == list(catalogue_names())
    l18 = next(entry for entry in listing if entry["name"] == "L18(2^1 3^7)")
    assert l18 == {"name": "L18(2^1 3^7)", "runs": 18, "levels": [2] + [3] * 7}


def test_list_text_has_one_line_per_array(capsys):
    code, out, _ = run(capsys, "arrays", "list")
    assert code == 0
    assert len(out.strip().splitlines()) == len(catalogue_names()) + 1
    assert "L81(3^40)" in out


def test_show_json_table_is_one_based(capsys):
    code, out, _ = run(capsys, "arrays", "show", "L8", "--format", "json")
    assert code == 0
    shown = json.loads(out)
    assert shown["name"] == "L8(2^7)" and shown["runs"] == 8 and shown["levels"] == [2] * 7
    assert shown["table"] == get_array("L8").one_based().tolist()
    assert shown["table"][7] == [2, 2, 1, 2, 1, 1, 2]


def test_show_text_prints_every_run(capsys):
    code, out, _ = run(capsys, "arrays", "show", "L9")
    assert code == 0
    lines = out.strip().splitlines()
    assert lines[-1].split() == ["9", "3", "3", "2", "1"]


def test_interactions_text_is_the_triangular_table(capsys):
    code, out, _ = run(capsys, "arrays", "interactions", "L8")
    assert code == 0
    rows = out.strip().splitlines()
    assert rows[2].split() == ["1", "3", "2", "5", "4", "7", "6"]
    assert rows[-1].split() == ["6", "1"]


def test_interactions_json_three_level(capsys):
    code, out, _ = run(capsys, "arrays", "interactions", "L9", "--format", "json")
    assert code == 0
    cells = json.loads(out)["interactions"]
    assert {"columns": [1, 2], "carriers": [3, 4]} in cells


def test_choose_text_and_json(capsys):
    code, out, _ = run(capsys, "arrays", "choose", "--levels", "2,2,2,3", "--interactions", "1x2,1x3")
    assert code == 0
    assert out.startswith("array: L16(2^15) (16 runs)")
    assert "F1xF2 -> column 3" in out
    code, out, _ = run(
        capsys, "arrays", "choose", "--levels", "2,2,2,3", "--interactions", "1x2,1x3", "--format", "json"
    )
    chosen = json.loads(out)
    assert chosen["array"] == "L16(2^15)"
    assert [f["columns"] for f in chosen["factors"][:3]] == [[1], [2], [4]]
    assert chosen["factors"][3]["kind"] == "merged"
    assert chosen["interactions"] == [{"factors": [1, 2], "columns": [3]}, {"factors": [1, 3], "columns": [5]}]


@pytest.mark.parametrize(
    "argv",
    [
        ["arrays", "show", "L7"],
        ["arrays", "interactions", "nonsense"],
        ["arrays", "choose", "--levels", "2,x"],
        ["arrays", "choose", "--levels", "1,2"],
        ["arrays", "choose", "--levels", "2,2", "--interactions", "1x3"],
        ["arrays", "choose", "--levels", "2,2", "--interactions", "1-2"],
        ["arrays", "choose", "--levels", "9,9"],
        ["arrays"],
    ],
)
def test_bad_input_gives_one_line_error_and_exit_2(capsys, argv):
    code, out, err = run(capsys, *argv)
    assert code == 2
    assert out == ""
    assert err.startswith("robotol: error: ") and err.count("\n") == 1


def test_choose_states_that_the_array_is_proved_smallest(capsys):
    assert main(["arrays", "choose", "--levels", "2,2,2,3", "--interactions", "1x2,1x3", "--format", "json"]) == 0
    assert json.loads(capsys.readouterr().out)["proved_smallest"] is True
    assert main(["arrays", "choose", "--levels", "2,2,2,3", "--interactions", "1x2,1x3"]) == 0
    assert "smallest: every catalogue array with fewer runs was searched completely" in capsys.readouterr().out


def test_choose_search_limit_is_validated_and_used(capsys):
    assert (
        main(["arrays", "choose", "--levels", "3,3,2,3,2", "--interactions", "2x4,1x3,1x5", "--search-limit", "10"])
        == 2
    )
    error = capsys.readouterr().err
    assert error.startswith("robotol: error: ") and error.count("\n") == 1
    assert "raise it with --search-limit (now 10" in error
    with pytest.raises(SystemExit) as raised:
        main(["arrays", "choose", "--levels", "2,2", "--search-limit", "0"])
    assert raised.value.code == 2
