"""``robotol init`` and ``robotol validate`` end to end, and the malformed study corpus: exit 2, one line, no
traceback, no output directory."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

from robotol.cli import main
from robotol.kinematics import builtin_robot_names

MALFORMED = Path(__file__).resolve().parents[1] / "data" / "malformed"


def _expected():
    rows = []
    for line in (MALFORMED / "EXPECTED.txt").read_text(encoding="utf-8").splitlines():
        if line.strip() and not line.startswith("#"):
            name, expected = (part.strip() for part in line.split("|", 1))
            rows.append((name, expected))
    return rows


def test_corpus_has_at_least_thirty_files_all_listed():
    listed = {name for name, _ in _expected()}
    files = {path.name for path in MALFORMED.glob("*.toml")}
    assert len(files) >= 30
    assert listed == files


@pytest.mark.parametrize(("name", "expected"), _expected(), ids=[name for name, _ in _expected()])
def test_malformed_study_fails_cleanly(name, expected, tmp_path, capsys):
    out = tmp_path / "out"
    code = main(["run", str(MALFORMED / name), "--out", str(out)])
    captured = capsys.readouterr()
    assert code == 2
    assert captured.out == ""
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1, captured.err
    assert lines[0].startswith("robotol: error: ")
    assert str(MALFORMED / name) in lines[0] or name == "missing_file.toml"
    assert expected in lines[0], lines[0]
    assert not out.exists()
    assert list(tmp_path.iterdir()) == []


def test_missing_file_fails_cleanly(tmp_path, capsys):
    missing = tmp_path / "no_such_study.toml"
    assert main(["validate", str(missing)]) == 2
    error = capsys.readouterr().err
    assert error.strip() == f"robotol: error: {missing}: cannot read the study file: No such file or directory"


def test_directory_instead_of_file(tmp_path, capsys):
    assert main(["validate", str(tmp_path)]) == 2
    assert "is a directory" in capsys.readouterr().err


def test_real_process_prints_no_traceback():
    completed = subprocess.run(
        [sys.executable, "-m", "robotol", "validate", str(MALFORMED / "binary.toml")],
        capture_output=True,
        text=True,
        check=False,
    )
    assert completed.returncode == 2
    assert "Traceback" not in completed.stderr
    assert completed.stderr.count("\n") == 1


def test_init_writes_a_study_that_validates_and_runs(tmp_path, capsys):
    study = tmp_path / "study.toml"
    assert main(["init", "--out", str(study)]) == 0
    text = study.read_text(encoding="utf-8")
    assert text.startswith("# A robotol study file")
    assert "schema_version = 1" in text
    assert capsys.readouterr().out.startswith(f"wrote {study} (robot planar2)")
    assert main(["validate", str(study)]) == 0
    assert capsys.readouterr().out.startswith(f"OK {study}: study 'planar2-tolerances'")
    assert main(["run", str(study), "--out", str(tmp_path / "report")]) == 0
    assert (tmp_path / "report" / "report.html").is_file()


def test_init_header_and_next_step_name_the_same_report_directory(tmp_path, capsys):
    study = tmp_path / "my.toml"
    assert main(["init", "--robot", "ur5", "--out", str(study)]) == 0
    printed = capsys.readouterr().out.splitlines()
    assert printed[1] == f"  robotol run {study} --out my-report"
    header = study.read_text(encoding="utf-8").splitlines()[0]
    assert header.endswith("Run it with:  robotol run my.toml --out my-report")


def test_starter_says_what_each_interactions_key_does(tmp_path, capsys):
    study = tmp_path / "study.toml"
    assert main(["init", "--robot", "ur5", "--out", str(study)]) == 0
    text = study.read_text(encoding="utf-8")
    inner = text[text.index("[design.inner]") : text.index("[design.outer]")]
    analysis = text[text.index("[analysis]") :]
    assert "changes the DESIGN" in inner and "off the main effects" in inner
    assert "changes only the ANOVA" in analysis and "validate refuses one the design aliases" in analysis


def test_init_refuses_to_overwrite_without_force(tmp_path, capsys):
    study = tmp_path / "study.toml"
    study.write_text("keep me", encoding="utf-8")
    assert main(["init", "--out", str(study)]) == 2
    assert "already exists (use --force" in capsys.readouterr().err
    assert study.read_text(encoding="utf-8") == "keep me"
    # --force overwrites only a file init wrote: the user's own file is kept.
    assert main(["init", "--robot", "rhino", "--out", str(study), "--force"]) == 2
    assert "--force overwrites only a file robotol wrote" in capsys.readouterr().err
    assert study.read_text(encoding="utf-8") == "keep me"
    study.unlink()
    assert main(["init", "--out", str(study)]) == 0
    assert main(["init", "--robot", "rhino", "--out", str(study), "--force"]) == 0
    assert 'builtin = "rhino"' in study.read_text(encoding="utf-8")


@pytest.mark.parametrize("robot", builtin_robot_names())
def test_init_for_every_builtin_robot_validates(robot, tmp_path, capsys):
    study = tmp_path / f"{robot}.toml"
    assert main(["init", "--robot", robot, "--out", str(study)]) == 0
    capsys.readouterr()
    assert main(["validate", str(study), "--format", "json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["valid"] is True and summary["robot"] == robot
    assert summary["cases"] == 16


def test_init_unknown_robot(tmp_path, capsys):
    assert main(["init", "--robot", "hal9000", "--out", str(tmp_path / "s.toml")]) == 2
    assert "unknown robot 'hal9000'" in capsys.readouterr().err
    assert not (tmp_path / "s.toml").exists()


def test_validate_json_summary(tmp_path, capsys):
    study = tmp_path / "study.toml"
    main(["init", "--out", str(study)])
    capsys.readouterr()
    assert main(["validate", str(study), "--format", "json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    # 16 cases x 8 outer runs x 2 poses + 16 cases x 2000 samples x 2 poses + 2 Jacobians
    assert summary["planned_evaluations"] == 16 * 8 * 2 + 16 * 2000 * 2 + 2
    assert summary["estimators"] == ["taguchi", "montecarlo", "analytic"]


def _one_line_error(capsys) -> str:
    captured = capsys.readouterr()
    assert captured.out == ""
    assert captured.err.count("\n") == 1 and captured.err.startswith("robotol: error: "), captured.err
    return captured.err


@pytest.mark.parametrize("force", [[], ["--force"]])
def test_init_out_naming_a_directory_is_an_error(tmp_path, monkeypatch, capsys, force):
    # --out newdir/ used to write a file named newdir; an existing directory is refused with or without --force.
    monkeypatch.chdir(tmp_path)
    (tmp_path / "existing").mkdir()
    assert main(["init", "--out", "newdir/", *force]) == 2
    assert "newdir/: ends in '/', a directory; --out names the study file to write (e.g. newdir/study.toml)" in (
        _one_line_error(capsys)
    )
    assert main(["init", "--out", "existing", *force]) == 2
    assert "existing: is a directory, expected a file path" in _one_line_error(capsys)
    assert sorted(path.name for path in tmp_path.iterdir()) == ["existing"]
    assert list((tmp_path / "existing").iterdir()) == []


def test_init_refuses_a_file_name_that_is_not_utf8(tmp_path, capsys):
    target = tmp_path / "\udcff.toml"  # the bytes b"\xff.toml" from a shell, as Python decodes them
    assert main(["init", "--out", str(target)]) == 2
    assert "the file name is not valid UTF-8" in _one_line_error(capsys)
    assert list(tmp_path.iterdir()) == []


def test_validate_reads_at_most_16_mib(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    with open(tmp_path / "big.toml", "wb") as stream:
        stream.truncate(16 * 2**20 + 1)  # sparse: no 16 MiB written
    assert main(["validate", "big.toml"]) == 2
    assert "big.toml: larger than 16 MiB, not a study file" in _one_line_error(capsys)
