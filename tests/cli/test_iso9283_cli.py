"""End to end: ``robotol iso9283`` and ``robotol run`` on a study with an [iso9283] section."""

import json
from pathlib import Path

import pytest

from robotol.cli import main

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "puma560_iso9283.toml"


def _run(capsys, *argv):
    code = main(list(argv))
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def _variant(tmp_path, **replacements):
    text = EXAMPLE.read_text(encoding="utf-8").replace("robots = 2000", "robots = 100")
    for old, new in replacements.items():
        assert old in text, old
        text = text.replace(old, new)
    path = tmp_path / "study.toml"
    path.write_text(text, encoding="utf-8")
    return path


def test_text_output_has_the_sentence_and_a_row_per_pose(capsys, tmp_path):
    code, out, err = _run(capsys, "iso9283", str(_variant(tmp_path)))
    assert code == 0 and err == ""
    first = out.splitlines()[0]
    assert "with these tolerances" in first
    assert "of robots meet AP <= 0.5 mm and" in first and "meet RP <= 0.05 mm at all five poses" in first
    for pose in ("P1", "P2", "P3", "P4", "P5"):
        assert f"| {pose} |" in out


def test_json_and_report_files(capsys, tmp_path):
    out_directory = tmp_path / "report"
    code, out, _ = _run(capsys, "iso9283", str(_variant(tmp_path)), "--out", str(out_directory), "--format", "json")
    assert code == 0
    data = json.loads(out)
    assert data["robots"] == 100 and data["cycles"] == 30 and data["length_unit"] == "mm"
    assert data["poses"] == ["P1", "P2", "P3", "P4", "P5"]
    assert data["limits"] == {"ap": pytest.approx(0.5), "rp": pytest.approx(0.05)}
    assert 0.0 <= data["within"]["ap_all_poses"] <= 1.0
    assert data["within"]["both_all_poses"] <= min(data["within"]["ap_all_poses"], data["within"]["rp_all_poses"])
    names = {path.relative_to(out_directory).as_posix() for path in out_directory.rglob("*") if path.is_file()}
    assert names == {
        ".robotol-output",
        "iso9283.json",
        "iso9283.md",
        "iso9283.html",
        "iso9283_poses.csv",
        "iso9283_position.csv",
        "iso9283_orientation.csv",
        "figures/iso9283_ap.png",
        "figures/iso9283_rp.png",
    }
    assert json.loads((out_directory / "iso9283.json").read_text(encoding="utf-8")) == data
    markdown = (out_directory / "iso9283.md").read_text(encoding="utf-8")
    assert "With these tolerances" in markdown and data["sentence"][1:] + "." in markdown
    assert "figures/iso9283_ap.png" in markdown and " of robots meet AP <= 0.5 mm" in markdown
    assert (out_directory / "figures" / "iso9283_rp.png").read_bytes().startswith(b"\x89PNG")


@pytest.mark.parametrize(
    ("old", "new", "key"),
    [
        ("ap = 0.5", "ap = -0.5", "iso9283.limits.ap"),
        ("edge = 0.15", "edge = 0.0", "iso9283.cube.edge"),
        ("cycles = 30", "cycles = 1", "iso9283.cycles"),
        ("joints = [4, 5, 6]", "joints = [4, 5, 9]", "iso9283.noise[2].joints"),
    ],
)
def test_bad_values_exit_2_with_one_line_and_no_output(capsys, tmp_path, old, new, key):
    out_directory = tmp_path / "report"
    code, out, err = _run(capsys, "iso9283", str(_variant(tmp_path, **{old: new})), "--out", str(out_directory))
    assert code == 2 and out == ""
    assert err.startswith("robotol: error:") and err.count("\n") == 1 and key in err
    assert not out_directory.exists()


def test_study_without_section_exits_2(capsys, tmp_path):
    text = EXAMPLE.read_text(encoding="utf-8")
    path = tmp_path / "study.toml"
    path.write_text(text[: text.index("[iso9283]")], encoding="utf-8")
    code, _, err = _run(capsys, "iso9283", str(path))
    assert code == 2 and "no [iso9283] section" in err


def test_existing_output_is_refused_before_running(capsys, tmp_path):
    out_directory = tmp_path / "report"
    out_directory.mkdir()
    (out_directory / "keep.txt").write_text("mine", encoding="utf-8")
    code, _, err = _run(capsys, "iso9283", str(_variant(tmp_path)), "--out", str(out_directory))
    assert code == 2 and "not empty" in err
    assert (out_directory / "keep.txt").read_text(encoding="utf-8") == "mine"


def test_run_writes_the_iso9283_report_beside_the_study_report(capsys, tmp_path):
    out_directory = tmp_path / "report"
    code, out, _ = _run(capsys, "run", str(_variant(tmp_path)), "--out", str(out_directory))
    assert code == 0
    assert "ISO 9283: with these tolerances" in out
    assert (out_directory / "report.html").is_file() and (out_directory / "iso9283" / "iso9283.html").is_file()
    code, out, _ = _run(capsys, "run", str(_variant(tmp_path)), "--out", str(tmp_path / "again"), "--format", "json")
    assert code == 0 and json.loads(out)["iso9283"]["robots"] == 100


def test_readme_shows_the_real_output(capsys):
    readme = (EXAMPLE.parents[1] / "README.md").read_text(encoding="utf-8")
    for name, whole in (("puma560_iso9283.toml", True), ("ur5_iso9283.toml", False)):
        command = f"$ robotol iso9283 examples/{name}"
        start = readme.index(command)
        block = readme[start : readme.index("```", start)].splitlines()[1:]
        code, out, _ = _run(capsys, "iso9283", str(EXAMPLE.parent / name))
        assert code == 0
        lines = out.splitlines()
        if whole:
            assert block[:-1] == lines and block[-1].startswith("report: iso-report/iso9283.html")
        else:
            assert block[0] == lines[0]


def test_run_writes_the_iso9283_report_in_the_same_atomic_output(capsys, tmp_path, monkeypatch):
    out_directory = tmp_path / "report"
    assert _run(capsys, "run", str(_variant(tmp_path)), "--out", str(out_directory))[0] == 0
    assert _run(capsys, "run", str(_variant(tmp_path)), "--out", str(out_directory), "--force")[0] == 0
    assert (out_directory / "iso9283" / "iso9283.html").is_file()
    # A failure while the ISO 9283 part is written leaves the previous report whole: one staging directory for both.
    import robotol.report.iso9283_report as iso9283_report

    before = sorted(path.relative_to(out_directory) for path in out_directory.rglob("*"))
    monkeypatch.setattr(iso9283_report, "iso9283_files", lambda result: {"iso9283.json": b"{}", "iso9283.json/x": b""})
    code, _, _ = _run(capsys, "run", str(_variant(tmp_path)), "--out", str(out_directory), "--force")
    assert code != 0
    assert sorted(path.relative_to(out_directory) for path in out_directory.rglob("*")) == before
