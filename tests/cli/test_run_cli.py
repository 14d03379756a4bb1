"""``robotol run`` end to end: the files it writes, JSON on stdout, atomic output, refusing non-empty DIR."""

import csv
import json

import pytest

from robotol.atomic import MARKER_NAME
from robotol.cli import main

STUDY = """\
schema_version = 1
[study]
name = "cli-run"
[robot]
builtin = "planar2"
[[poses]]
name = "home"
joints_deg = [0.0, 0.0]
[[poses]]
name = "bent"
joints_deg = [30.0, 60.0]
[[factors]]
parameter = "a1"
name = "L1"
tolerances = [0.015, 0.03]
[[factors]]
parameter = "theta1"
tolerances_deg = [0.15, 0.3]
[[factors]]
parameter = "theta2"
tolerances_deg = [0.15, 0.3]
[estimators.taguchi]
[estimators.montecarlo]
samples = 300
seed = 2
[estimators.analytic]
"""


@pytest.fixture
def study(tmp_path):
    path = tmp_path / "study.toml"
    path.write_text(STUDY, encoding="utf-8")
    return path


def test_run_writes_every_file(study, tmp_path, capsys):
    out = tmp_path / "report"
    assert main(["run", str(study), "--out", str(out)]) == 0
    printed = capsys.readouterr()
    assert printed.err == ""  # not a terminal: no progress bar
    assert printed.out.startswith("cli-run: 8 cases x 2 poses; evaluations: taguchi 64, montecarlo 4800, analytic 2")
    names = {path.name for path in out.iterdir()}
    assert {"results.json", "report.md", "report.html", "cases.csv", "figures", "sn_per_pose.csv"} <= names
    assert {
        "response_table_position_taguchi.csv",
        "anova_position_taguchi.csv",
        "anova_position_montecarlo.csv",
    } <= names
    figures = {path.name for path in (out / "figures").iterdir()}
    assert figures == {
        "sn_per_case_position.png",
        "main_effects_position_taguchi.png",
        "anova_position_taguchi.png",
        "sn_per_pose_position_taguchi.png",
    }
    for figure in (out / "figures").iterdir():
        assert figure.read_bytes().startswith(b"\x89PNG\r\n\x1a\n")
    data = json.loads((out / "results.json").read_text(encoding="utf-8"))
    assert data["seed"] == 2 and data["robotol_version"] and len(data["study_sha256"]) == 64
    assert data["evaluations"] == {"taguchi": 64, "montecarlo": 4800, "analytic": 2}
    with (out / "cases.csv").open(encoding="utf-8") as stream:
        rows = list(csv.reader(stream))
    assert rows[0][:4] == ["case", "L1 tolerance (cm)", "theta1 tolerance (deg)", "theta2 tolerance (deg)"]
    assert rows[0][4:] == ["position S/N taguchi (dB)", "position S/N montecarlo (dB)", "position S/N analytic (dB)"]
    assert len(rows) == 9
    assert float(rows[1][4]) > float(rows[8][4])  # the tightest case beats the loosest
    markdown = (out / "report.md").read_text(encoding="utf-8")
    assert "](figures/anova_position_taguchi.png)" in markdown
    assert "| source | DF | SS (dB^2) | MS (dB^2) | F | p | contribution (%) | pooled |" in markdown


def test_format_json_prints_the_results(study, tmp_path, capsys):
    out = tmp_path / "report"
    assert main(["run", str(study), "--out", str(out), "--format", "json"]) == 0
    printed = json.loads(capsys.readouterr().out)
    written = json.loads((out / "results.json").read_text(encoding="utf-8"))
    assert printed == written


def test_non_empty_directory_refused_then_forced(study, tmp_path, capsys):
    out = tmp_path / "report"
    out.mkdir()
    (out / "keep.txt").write_text("mine", encoding="utf-8")
    assert main(["run", str(study), "--out", str(out)]) == 2
    assert "not empty (use --force" in capsys.readouterr().err
    assert (out / "keep.txt").read_text(encoding="utf-8") == "mine"
    # --force used to replace any directory; it replaces only one robotol wrote.
    assert main(["run", str(study), "--out", str(out), "--force"]) == 2
    assert "--force replaces only a directory robotol wrote" in capsys.readouterr().err
    assert (out / "keep.txt").read_text(encoding="utf-8") == "mine"
    (out / "keep.txt").unlink()
    assert main(["run", str(study), "--out", str(out)]) == 0
    (out / "stale.csv").write_text("from an older run", encoding="utf-8")
    assert main(["run", str(study), "--out", str(out), "--force"]) == 0
    assert not (out / "stale.csv").exists() and (out / "report.html").is_file()


def test_failed_run_leaves_no_directory_and_keeps_old_content(study, tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text(
        STUDY.replace("[estimators.analytic]", '[estimators.analytic]\n[responses]\nmeasure = "orientation"')
        .replace('parameter = "theta1"\ntolerances_deg', 'parameter = "a2"\ntolerances')
        .replace('parameter = "theta2"\ntolerances_deg', 'parameter = "d1"\ntolerances'),
        encoding="utf-8",
    )
    out = tmp_path / "report"
    assert main(["run", str(bad), "--out", str(out)]) == 2
    assert "not finite" in capsys.readouterr().err
    assert not out.exists()
    out.mkdir()
    (out / "old.txt").write_text("old", encoding="utf-8")
    (out / MARKER_NAME).write_text("robotol wrote this directory", encoding="utf-8")
    assert main(["run", str(bad), "--out", str(out), "--force"]) == 2
    assert "not finite" in capsys.readouterr().err
    assert sorted(path.name for path in out.iterdir()) == [MARKER_NAME, "old.txt"]
    assert sorted(path.name for path in tmp_path.iterdir()) == ["bad.toml", "report", "study.toml"]


def test_out_is_required(study, capsys):
    with pytest.raises(SystemExit) as stop:
        main(["run", str(study)])
    assert stop.value.code == 2


@pytest.mark.parametrize("out", ["project", "project/", ".", "..", "link"])
def test_out_holding_the_study_file_is_refused_even_with_force(tmp_path, monkeypatch, capsys, out):
    # --out project --force used to replace the study file's directory: the study and the user's notes were lost.
    project = tmp_path / "work" / "project"
    project.mkdir(parents=True)
    (project / "study.toml").write_text(STUDY, encoding="utf-8")
    (project / "notes.txt").write_text("the user's notes", encoding="utf-8")
    (tmp_path / "work" / "link").symlink_to("project")
    monkeypatch.chdir(project if out in (".", "..") else tmp_path / "work")
    study = "study.toml" if out in (".", "..") else "project/study.toml"
    before = sorted(path.relative_to(tmp_path) for path in tmp_path.rglob("*"))
    assert main(["run", study, "--out", out, "--force"]) == 2
    error = capsys.readouterr().err
    assert error.count("\n") == 1 and error.startswith("robotol: error: "), error
    assert "current directory" in error or "holds the study file" in error
    assert (project / "study.toml").read_text(encoding="utf-8") == STUDY
    assert (project / "notes.txt").read_text(encoding="utf-8") == "the user's notes"
    assert sorted(path.relative_to(tmp_path) for path in tmp_path.rglob("*")) == before


def test_out_that_is_a_parent_of_the_study_is_refused(tmp_path, capsys):
    nested = tmp_path / "a" / "b"
    nested.mkdir(parents=True)
    (nested / "study.toml").write_text(STUDY, encoding="utf-8")
    assert main(["run", str(nested / "study.toml"), "--out", str(tmp_path / "a"), "--force"]) == 2
    error = capsys.readouterr().err
    assert f"{tmp_path / 'a'}: holds the study file {nested / 'study.toml'}" in error
    assert (nested / "study.toml").is_file()


def test_empty_current_directory_is_refused(tmp_path, monkeypatch, study, capsys):
    empty = tmp_path / "empty"
    empty.mkdir()
    monkeypatch.chdir(empty)
    assert main(["run", str(study), "--out", "."]) == 2
    assert "is the current directory or one of its parents" in capsys.readouterr().err
    assert list(empty.iterdir()) == []


def test_out_next_to_the_study_file_is_fine(study, tmp_path, capsys):
    (tmp_path / "sub").mkdir()
    assert main(["run", str(study), "--out", str(tmp_path / "sub" / ".." / "report")]) == 0
    assert (tmp_path / "report" / "report.html").is_file() and study.is_file()


@pytest.mark.parametrize("out", [".", ".."])
def test_paper_refuses_the_current_directory_before_any_work(tmp_path, monkeypatch, capsys, out):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "mine.txt").write_text("mine", encoding="utf-8")
    assert main(["paper", "--out", out, "--force"]) == 2
    captured = capsys.readouterr()
    assert (
        captured.err
        == f"robotol: error: {out}: is the current directory or one of its parents; choose a new output directory\n"
    )
    assert captured.out == ""
    assert sorted(path.name for path in tmp_path.iterdir()) == ["mine.txt"]


@pytest.fixture
def no_run(monkeypatch):
    """Fail the test if the study or the paper reproduction runs: --out must be refused before any work."""

    def refuse(*arguments, **keywords):
        raise AssertionError("the run started before --out was checked")

    monkeypatch.setattr("robotol.cli.run.run_study", refuse)
    monkeypatch.setattr("robotol.cli.paper.reproduce_paper", refuse)


def _bad_out(tmp_path, case):
    (tmp_path / "file.txt").write_text("mine", encoding="utf-8")
    full = tmp_path / "full"
    full.mkdir()
    (full / "old.txt").write_text("old", encoding="utf-8")
    cases = {
        "missing parent": (
            tmp_path / "x" / "ex" / "puma",
            "the parent directory {parent} does not exist; create it or choose another --out",
        ),
        "parent is a file": (
            tmp_path / "file.txt" / "puma",
            "the parent directory {parent} does not exist (it is a file); create it or choose another --out",
        ),
        "out is a file": (tmp_path / "file.txt", "exists and is not a directory"),
        "non-empty": (full, "directory exists and is not empty (use --force to replace it)"),
        # A 250-byte name used to be refused (the staging name added to it was too long); 256 bytes is too long.
        "name too long": (
            tmp_path / ("a" * 256),
            f"the name '{'a' * 20}...{'a' * 10}' is 256 bytes long; the file system allows at most 255 bytes per "
            "name; choose a shorter --out",
        ),
    }
    out, message = cases[case]
    return out, message.format(parent=out.parent)


CASES = ["missing parent", "parent is a file", "out is a file", "non-empty", "name too long"]


@pytest.mark.parametrize("case", CASES)
def test_run_refuses_a_bad_out_before_the_run(study, tmp_path, capsys, no_run, case):
    out, message = _bad_out(tmp_path, case)
    assert main(["run", str(study), "--out", str(out)]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    assert captured.err == f"robotol: error: {out}: {message}\n"
    assert (tmp_path / "file.txt").read_text(encoding="utf-8") == "mine"
    assert (tmp_path / "full" / "old.txt").read_text(encoding="utf-8") == "old"
    assert not [path for path in tmp_path.iterdir() if path.name.startswith(".")]  # no staging left behind


@pytest.mark.parametrize("case", CASES)
def test_paper_refuses_a_bad_out_before_any_work(tmp_path, capsys, no_run, case):
    out, message = _bad_out(tmp_path, case)
    assert main(["paper", "--out", str(out)]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    assert captured.err == f"robotol: error: {out}: {message}\n"


def test_out_that_is_not_utf8_is_refused_before_the_run(study, tmp_path, capsys, no_run):
    out = str(tmp_path) + "/" + b"\xff".decode("utf-8", "surrogateescape")
    assert main(["run", str(study), "--out", out]) == 2
    assert "the directory name is not valid UTF-8" in capsys.readouterr().err


def test_seed_overrides_the_monte_carlo_seed_and_is_recorded(study, tmp_path, capsys):
    assert main(["run", str(study), "--out", str(tmp_path / "file_seed"), "--format", "json"]) == 0
    from_file = json.loads(capsys.readouterr().out)
    assert main(["run", str(study), "--out", str(tmp_path / "seed_7"), "--format", "json", "--seed", "7"]) == 0
    overridden = json.loads(capsys.readouterr().out)
    assert from_file["seed"] == 2 and overridden["seed"] == 7
    assert overridden["config"]["estimators"]["montecarlo"]["seed"] == 7

    def montecarlo_sn(document):
        return next(e for e in document["estimates"] if e["estimator"] == "montecarlo")["sn"]

    assert montecarlo_sn(overridden) != montecarlo_sn(from_file)


@pytest.mark.parametrize("value", ["-1", "1_0", "1.5", str(2**63)])
def test_seed_must_be_a_whole_number_in_range(study, tmp_path, capsys, value):
    with pytest.raises(SystemExit) as raised:
        main(["run", str(study), "--out", str(tmp_path / "report"), f"--seed={value}"])
    assert raised.value.code == 2
    assert "argument --seed: expected a whole number in 0 .. 2**63 - 1" in capsys.readouterr().err
    assert not (tmp_path / "report").exists()


def test_seed_without_monte_carlo_is_refused(tmp_path, capsys):
    path = tmp_path / "study.toml"
    path.write_text(STUDY.replace("[estimators.montecarlo]\nsamples = 300\nseed = 2\n", ""), encoding="utf-8")
    assert main(["run", str(path), "--out", str(tmp_path / "report"), "--seed", "3"]) == 2
    assert "the study runs no Monte Carlo estimator" in capsys.readouterr().err
    assert not (tmp_path / "report").exists()
