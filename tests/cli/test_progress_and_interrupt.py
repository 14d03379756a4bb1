"""Progress of long runs (a bar on a terminal, lines otherwise, never on stdout) and a clean stop on Ctrl-C."""

import io
import json
import sys

import pytest

import robotol.report as report_package
import robotol.study as study_package
from robotol.cli import main
from robotol.report import study_report
from robotol.report.progress import LineProgress, TerminalProgress, progress_for
from study_samples import TWO_FACTOR_STUDY

# Monte Carlo alone, under a memory budget small enough to cut its 9000 samples into several chunks.
assert "[estimators.taguchi]\n" in TWO_FACTOR_STUDY
STUDY = TWO_FACTOR_STUDY.replace(
    "[estimators.taguchi]\n", "[estimators.montecarlo]\nsamples = 9000\n[run]\nmemory_mib = 1\n"
)


@pytest.fixture
def small_study(tmp_path):
    path = tmp_path / "small.toml"
    path.write_text(STUDY, encoding="utf-8")
    return path


class _Clock:
    def __init__(self):
        self.now = 0.0

    def __call__(self):
        return self.now


def test_lines_at_most_every_interval():
    stream, clock = io.StringIO(), _Clock()
    progress = LineProgress(stream, interval=5.0, clock=clock)
    clock.now = 1.0
    progress(10, 100)  # a short run writes nothing
    clock.now = 6.0
    progress(25, 100)
    clock.now = 8.0
    progress(50, 100)  # within 5 s of the last line
    clock.now = 12.0
    progress(100, 100)
    lines = stream.getvalue().splitlines()
    assert lines == [
        "robotol:  25 % (25/100 evaluations), 6 s elapsed, about 18 s left",
        "robotol: 100 % (100/100 evaluations), 12 s elapsed",
    ]


def test_bar_on_a_terminal_lines_otherwise():
    class Terminal(io.StringIO):
        def isatty(self):
            return True

    assert isinstance(progress_for(Terminal()), TerminalProgress)
    assert isinstance(progress_for(io.StringIO()), LineProgress)


def test_progress_lines_go_to_stderr_not_into_json(small_study, tmp_path, capsys, monkeypatch):
    # An interval of zero makes this short run a long one: every chunk of work writes a line.
    monkeypatch.setattr(report_package, "progress_for", lambda: LineProgress(sys.stderr, interval=0.0))
    assert main(["run", str(small_study), "--out", str(tmp_path / "out"), "--format", "json"]) == 0
    captured = capsys.readouterr()
    json.loads(captured.out)
    lines = captured.err.strip().splitlines()
    # Under a 1 MiB budget a chunk is one block of 4096 samples: 9000 samples are three chunks, a line each.
    assert len(lines) >= 3 and all(line.startswith("robotol: ") and "evaluations" in line for line in lines)


def test_ctrl_c_during_the_run_leaves_no_output(small_study, tmp_path, capsys, monkeypatch):
    def interrupted(study, *, progress=None, executor=None):
        progress(1, 10)
        raise KeyboardInterrupt

    monkeypatch.setattr(study_package, "run_study", interrupted)
    out = tmp_path / "out"
    assert main(["run", str(small_study), "--out", str(out)]) == 130
    assert "robotol: interrupted" in capsys.readouterr().err
    assert not out.exists() and sorted(path.name for path in tmp_path.iterdir()) == ["small.toml"]


@pytest.mark.parametrize("force", [False, True])
def test_ctrl_c_while_writing_the_report_keeps_nothing_partial(small_study, tmp_path, capsys, monkeypatch, force):
    out = tmp_path / "out"
    if force:
        # An earlier report of robotol's (its marker file), which --force may replace.
        out.mkdir()
        (out / "keep.txt").write_text("old report", encoding="utf-8")
        (out / ".robotol-output").write_text("", encoding="utf-8")

    def interrupted(document):
        raise KeyboardInterrupt

    monkeypatch.setattr(study_report, "render_html", interrupted)
    arguments = ["run", str(small_study), "--out", str(out)] + (["--force"] if force else [])
    assert main(arguments) == 130
    capsys.readouterr()
    names = sorted(path.name for path in tmp_path.iterdir())
    if force:
        assert names == ["out", "small.toml"] and sorted(path.name for path in out.iterdir()) == [
            ".robotol-output",
            "keep.txt",
        ]
    else:
        assert names == ["small.toml"]
