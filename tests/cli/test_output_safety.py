"""Output safety (docs/output-safety.md): what ``--out`` and ``--force`` may write or replace, end to end.

Every path argument of ``run``, ``paper``, ``init`` and ``optimize`` is tried with the same hostile paths: one
``robotol: error:`` line, exit 2, nothing computed, nothing in the working directory created or changed (hidden
files and symbolic links included). Then ``--force`` (only a directory robotol wrote, never one holding an input),
a full disk while writing, and SIGINT, SIGTERM and SIGHUP during the write.
"""

from __future__ import annotations

import errno
import os
import signal
import stat
import subprocess
import sys
from pathlib import Path

import pytest

from robotol.atomic import MARKER_NAME
from robotol.cli import main
from robotol.cli.init import STARTER_MARKER
from robotol.kinematics import builtin_robot_names
from robotol.report.starter import starter_study
from study_samples import TWO_FACTOR_STUDY

ROBOT = """\
name = "two-link"
convention = "standard"
length_unit = "cm"
[[links]]
joint = "revolute"
d = 0.0
a = 10.0
alpha_deg = 0.0
[[links]]
joint = "revolute"
d = 0.0
a = 8.0
alpha_deg = 0.0
"""


def _study_with_robot_file(reference: str) -> str:
    assert 'builtin = "planar2"' in TWO_FACTOR_STUDY
    return TWO_FACTOR_STUDY.replace('builtin = "planar2"', f'file = "{reference}"')


OUT_COMMANDS = ("run", "paper", "init")
IS_ROOT = os.geteuid() == 0


def _snapshot(root: Path) -> dict[str, tuple]:
    """Every entry below ``root`` (hidden ones and symbolic links included, links not followed)."""
    entries: dict[str, tuple] = {}
    for directory, subdirectories, files in os.walk(root):
        for name in subdirectories + files:
            path = os.path.join(directory, name)
            status = os.lstat(path)
            relative = os.path.relpath(path, root)
            if stat.S_ISLNK(status.st_mode):
                entries[relative] = ("link", os.readlink(path))
            elif stat.S_ISDIR(status.st_mode):
                entries[relative] = ("directory", stat.S_IMODE(status.st_mode))
            else:
                entries[relative] = ("file", Path(path).read_bytes(), stat.S_IMODE(status.st_mode))
    return entries


def _hidden_entries(root: Path) -> list[str]:
    return sorted(
        os.path.relpath(os.path.join(directory, name), root)
        for directory, subdirectories, files in os.walk(root)
        for name in subdirectories + files
        if name.startswith(".") and name != MARKER_NAME
    )


def _one_line_error(capsys, argv, fragment: str) -> str:
    code = main([str(item) for item in argv])
    captured = capsys.readouterr()
    assert code == 2, captured
    assert captured.out == ""
    assert captured.err.count("\n") == 1 and captured.err.startswith("robotol: error: "), captured.err
    assert "Traceback" not in captured.err
    assert fragment in captured.err, (fragment, captured.err)
    return captured.err


@pytest.fixture
def no_work(monkeypatch):
    """Fail the test if anything is computed: every refusal must come before the run."""

    def refuse(*arguments, **keywords):
        raise AssertionError("the work started before the output path was checked")

    # The paper's module first: imported while run_study is replaced, it would keep the replacement for good (it
    # binds run_study at import), and a later test of this file running the paper would see it.
    monkeypatch.setattr("robotol.paper.reproduce.reproduce_paper", refuse)
    monkeypatch.setattr("robotol.study.run_study", refuse)
    monkeypatch.setattr("robotol.report.starter.starter_study", refuse)


def _as_unprivileged_user(monkeypatch) -> None:
    """Make ``os.access`` answer from the owner's permission bits, as for an ordinary user (tests run as root).

    Root may search and write any directory, so a directory with mode 0 stops nobody in these tests; the
    refusal of such a directory is checked as an ordinary user would meet it.
    """
    if not IS_ROOT:
        return
    real_access = os.access

    def access(path, mode, *arguments, **keywords):
        try:
            permissions = stat.S_IMODE(os.stat(path).st_mode) >> 6
        except OSError:
            return real_access(path, mode, *arguments, **keywords)
        wanted = (4 if mode & os.R_OK else 0) | (2 if mode & os.W_OK else 0) | (1 if mode & os.X_OK else 0)
        return permissions & wanted == wanted

    monkeypatch.setattr(os, "access", access)


@pytest.fixture
def work(tmp_path, monkeypatch):
    """The current directory: a study, a user's file, symbolic links (a loop, a dangling one, one to a directory),
    a directory nobody may search, and an empty directory."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "study.toml").write_text(TWO_FACTOR_STUDY, encoding="utf-8")
    (tmp_path / "precious.txt").write_text("the user's data", encoding="utf-8")
    (tmp_path / "empty").mkdir()
    (tmp_path / "link").symlink_to("empty")
    (tmp_path / "loop").symlink_to("loop")
    (tmp_path / "dangling").symlink_to("missing")
    locked = tmp_path / "locked"
    locked.mkdir()
    (locked / "inside.txt").write_text("x", encoding="utf-8")
    locked.chmod(0)
    _as_unprivileged_user(monkeypatch)
    yield tmp_path
    locked.chmod(0o755)


LONG = "a" * 300
NOT_UTF8 = "caf" + b"\xe9".decode("utf-8", "surrogateescape")

# case: (path, fragment for run/paper/init, fragment for optimize's study file, None where that is no error)
PATH_CASES = {
    "name over 255 bytes": (LONG, "is 300 bytes long; the file system allows at most 255 bytes", "File name too long"),
    "component over 255 bytes": (f"{LONG}/out", "is 300 bytes long", "File name too long"),
    "symbolic-link loop": ("loop", "is a symbolic link (to loop) that loops", "Too many levels of symbolic links"),
    "below a symbolic-link loop": ("loop/out", "Too many levels of symbolic links", "Too many levels"),
    "dangling symbolic link": ("dangling", "is a symbolic link (to missing) that points nowhere", "No such file"),
    "symbolic link to a directory": ("link", "is a symbolic link (to empty); robotol never writes through", None),
    "below a regular file": ("precious.txt/out", "precious.txt does not exist (it is a file)", "Not a directory"),
    "below an unsearchable directory": ("locked/out", "Permission denied", "Permission denied"),
    "missing parent": ("no/such/out", "no/such does not exist; create it or choose another --out", "No such file"),
    # An input's name is only opened (Python's stderr escapes what is not UTF-8); an output's name goes into files.
    "not UTF-8": (NOT_UTF8, "is not valid UTF-8", None),
}


def _argv(command: str, path: str) -> list[str]:
    return {
        "run": ["run", "study.toml", "--out", path],
        "paper": ["paper", "--out", path],
        "init": ["init", "--out", path],
        "optimize": ["optimize", path],
    }[command]


def _path_params():
    for case, (path, out_fragment, input_fragment) in PATH_CASES.items():
        for command in (*OUT_COMMANDS, "optimize"):
            fragment = input_fragment if command == "optimize" else out_fragment
            if fragment is None:
                continue  # e.g. a study file may be read through a symbolic link
            marks = []
            if command == "optimize" and case == "below an unsearchable directory" and IS_ROOT:
                marks.append(pytest.mark.skip(reason="root reads a file below a mode-0 directory: no error to see"))
            yield pytest.param(command, path, fragment, id=f"{command}: {case}", marks=marks)


@pytest.mark.parametrize(("command", "path", "fragment"), list(_path_params()))
@pytest.mark.parametrize("force", [False, True], ids=["", "--force"])
def test_every_path_argument_is_refused_in_one_line_before_any_work(
    work, capsys, no_work, command, path, fragment, force
):
    before = _snapshot(work)
    argv = _argv(command, path) + (["--force"] if force and command != "optimize" else [])
    _one_line_error(capsys, argv, fragment)
    assert _snapshot(work) == before


def test_a_name_of_255_bytes_is_written(work, capsys):
    # The staging name was the output name with a prefix and suffix added: a legal 250-byte name was refused.
    out = "b" * 255
    assert main(["run", "study.toml", "--out", out]) == 0
    assert (work / out / "report.html").is_file()
    assert _hidden_entries(work) == []
    assert main(["init", "--out", "c" * 250 + ".toml"]) == 0
    capsys.readouterr()


# --- --force --------------------------------------------------------------------------------------------------


def _robotol_directory(path: Path) -> None:
    """A directory as robotol leaves it: a report file and the marker."""
    path.mkdir(parents=True)
    (path / "report.md").write_text("an older report", encoding="utf-8")
    (path / MARKER_NAME).write_text("robotol wrote this directory", encoding="utf-8")


@pytest.mark.parametrize("command", OUT_COMMANDS)
def test_force_refuses_what_robotol_did_not_write(work, capsys, no_work, command):
    # --out ~/Documents --force used to replace the whole directory with the report.
    documents = work / "Documents"
    documents.mkdir()
    (documents / "thesis.txt").write_text("years of work", encoding="utf-8")
    (work / "notes.toml").write_text("# my notes\n", encoding="utf-8")
    target = "notes.toml" if command == "init" else "Documents"
    before = _snapshot(work)
    fragment = "--force overwrites only a file robotol wrote" if command == "init" else "replaces only a directory"
    _one_line_error(capsys, [*_argv(command, target), "--force"], fragment)
    assert _snapshot(work) == before


@pytest.mark.parametrize("layout", ["robot file in --out", "robot file below --out", "through a symbolic link"])
@pytest.mark.parametrize("marked", [False, True], ids=["user's directory", "robotol's directory"])
def test_run_force_refuses_a_directory_holding_the_robot_file(tmp_path, monkeypatch, capsys, no_work, layout, marked):
    # [robot] file = "arms/my_arm.toml" with --out arms --force used to delete the robot file.
    monkeypatch.chdir(tmp_path)
    out = tmp_path / "arms"
    if marked:
        _robotol_directory(out)
    robot = out / ("deep/my_arm.toml" if layout == "robot file below --out" else "my_arm.toml")
    robot.parent.mkdir(parents=True, exist_ok=True)
    robot.write_text(ROBOT, encoding="utf-8")
    reference = "arms/" + str(robot.relative_to(out))
    if layout == "through a symbolic link":
        (tmp_path / "linked").symlink_to("arms")
        reference = "linked/my_arm.toml"
    (tmp_path / "study.toml").write_text(_study_with_robot_file(reference), encoding="utf-8")
    before = _snapshot(tmp_path)
    _one_line_error(capsys, ["run", "study.toml", "--out", "arms", "--force"], "holds the robot file")
    assert _snapshot(tmp_path) == before


def test_paper_force_refuses_a_directory_holding_its_study_files(tmp_path, monkeypatch, capsys, no_work):
    shipped = tmp_path / "studies"
    _robotol_directory(shipped)
    for name in ("two_link.toml", "rhino.toml"):
        (shipped / name).write_text("# a paper study\n", encoding="utf-8")
    monkeypatch.setattr("robotol.paper.reproduce.study_path", lambda study: shipped / f"{study}.toml")
    monkeypatch.chdir(tmp_path)
    before = _snapshot(tmp_path)
    _one_line_error(capsys, ["paper", "--out", "studies", "--force"], "holds the paper's study file")
    assert _snapshot(tmp_path) == before


def test_init_refuses_to_overwrite_the_robot_file_it_reads(tmp_path, monkeypatch, capsys, no_work):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "arm.toml").write_text(STARTER_MARKER + "\n" + ROBOT, encoding="utf-8")
    before = _snapshot(tmp_path)
    _one_line_error(capsys, ["init", "--robot", "arm.toml", "--out", "arm.toml", "--force"], "is the robot file")
    assert _snapshot(tmp_path) == before


@pytest.mark.parametrize("command", ["run", "paper"])
def test_force_refuses_an_old_directory_that_cannot_be_removed_whole(tmp_path, monkeypatch, capsys, no_work, command):
    # A read-only subdirectory used to leave a hidden .NAME.XXXX.old directory behind, without a word.
    monkeypatch.chdir(tmp_path)
    (tmp_path / "study.toml").write_text(TWO_FACTOR_STUDY, encoding="utf-8")
    _robotol_directory(tmp_path / "out")
    frozen = tmp_path / "out" / "figures"
    frozen.mkdir()
    (frozen / "kept.png").write_bytes(b"png")
    frozen.chmod(0o555)
    _as_unprivileged_user(monkeypatch)
    before = _snapshot(tmp_path)
    try:
        _one_line_error(capsys, [*_argv(command, "out"), "--force"], "figures is not writable")
        assert _snapshot(tmp_path) == before
    finally:
        frozen.chmod(0o755)


def test_force_replaces_robotol_output_and_leaves_nothing_hidden(work, capsys):
    assert main(["run", "study.toml", "--out", "report"]) == 0
    assert (work / "report" / MARKER_NAME).is_file()
    (work / "report" / "stale.csv").write_text("from an older run", encoding="utf-8")
    (work / "report" / "figures" / "sub").mkdir()
    assert main(["run", "study.toml", "--out", "report", "--force"]) == 0
    assert not (work / "report" / "stale.csv").exists() and (work / "report" / "report.html").is_file()
    assert (work / "report" / MARKER_NAME).is_file()
    assert main(["init", "--out", "mine.toml"]) == 0
    assert main(["init", "--robot", "rhino", "--out", "mine.toml", "--force"]) == 0
    assert 'builtin = "rhino"' in (work / "mine.toml").read_text(encoding="utf-8")
    assert _hidden_entries(work) == []
    capsys.readouterr()


def test_force_refuses_a_symbolic_link_to_robotol_output(work, capsys, no_work):
    # The link used to be replaced by a real directory (the report did not go where it pointed) or left behind.
    _robotol_directory(work / "real")
    (work / "alias").symlink_to("real")
    before = _snapshot(work)
    _one_line_error(capsys, ["run", "study.toml", "--out", "alias", "--force"], "give the directory it points to")
    assert _snapshot(work) == before


@pytest.mark.parametrize("robot", builtin_robot_names())
def test_every_starter_begins_with_the_marker_init_checks(robot):
    assert starter_study(robot).startswith(STARTER_MARKER)


# --- a full disk --------------------------------------------------------------------------------------------------


def _disk_full_at(monkeypatch, name: str) -> None:
    """Let ``Path.write_text`` raise ENOSPC, as a full disk does, when it writes a file called ``name``."""
    real_write_text = Path.write_text

    def write_text(self, *arguments, **keywords):
        if self.name == name:
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC), str(self))
        return real_write_text(self, *arguments, **keywords)

    monkeypatch.setattr(Path, "write_text", write_text)


@pytest.mark.parametrize("command", ["run", "paper"])
@pytest.mark.parametrize("existing", [False, True], ids=["new", "--force over an old report"])
def test_a_full_disk_while_the_report_is_written(work, monkeypatch, capsys, command, existing):
    if existing:
        _robotol_directory(work / "out")
    before = _snapshot(work)
    _disk_full_at(monkeypatch, "report.html")
    argv = _argv(command, "out") + (["--force"] if existing else [])
    _one_line_error(capsys, argv, "No space left on device")
    assert _snapshot(work) == before


def test_a_full_disk_while_init_writes(work, monkeypatch, capsys):
    (work / "study.toml").write_text(starter_study(), encoding="utf-8")
    before = _snapshot(work)
    real_fdopen = os.fdopen

    class FullDisk:
        def __init__(self, stream):
            self.stream = stream

        def __enter__(self):
            return self

        def __exit__(self, *exception):
            self.stream.close()

        def write(self, text):
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(os, "fdopen", lambda *arguments, **keywords: FullDisk(real_fdopen(*arguments, **keywords)))
    for argv in (["init", "--out", "new.toml"], ["init", "--out", "study.toml", "--force"]):
        _one_line_error(capsys, argv, "No space left on device")
        assert _snapshot(work) == before


# --- signals ----------------------------------------------------------------------------------------------------

SIGNAL_SCRIPT = """\
import os, signal, sys
from pathlib import Path
from robotol.cli import main

number = getattr(signal, sys.argv[1])
real_write_text = Path.write_text


def write_text(self, *arguments, **keywords):
    # The signal arrives while the report is being written, as `timeout` or `kill` would send it.
    if self.name in ("report.md", "results.json") and self.parent.name.startswith("."):
        os.kill(os.getpid(), number)
    return real_write_text(self, *arguments, **keywords)


Path.write_text = write_text
real_fchmod = os.fchmod


def fchmod(handle, mode):
    real_fchmod(handle, mode)
    os.kill(os.getpid(), number)  # init: while its temporary file exists


os.fchmod = fchmod
sys.exit(main(sys.argv[2:]))
"""


@pytest.mark.parametrize("name", ["SIGTERM", "SIGHUP", "SIGINT"])
@pytest.mark.parametrize("command", OUT_COMMANDS)
def test_a_signal_during_the_write_leaves_nothing(tmp_path, name, command):
    (tmp_path / "study.toml").write_text(TWO_FACTOR_STUDY, encoding="utf-8")
    (tmp_path / "send_signal.py").write_text(SIGNAL_SCRIPT, encoding="utf-8")
    out = "new.toml" if command == "init" else "out"
    before = _snapshot(tmp_path)
    completed = subprocess.run(
        [sys.executable, "send_signal.py", name, *_argv(command, out)],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        timeout=120,
        check=False,
    )
    number = getattr(signal, name)
    # SIGTERM and SIGHUP end the process by the signal itself (status 128 + n in a shell); SIGINT exits 130.
    assert completed.returncode == (130 if number == signal.SIGINT else -number), completed.stderr[-2000:]
    assert "Traceback" not in completed.stderr
    assert _snapshot(tmp_path) == before


def test_a_signal_keeps_the_old_report_of_force(tmp_path):
    (tmp_path / "study.toml").write_text(TWO_FACTOR_STUDY, encoding="utf-8")
    (tmp_path / "send_signal.py").write_text(SIGNAL_SCRIPT, encoding="utf-8")
    _robotol_directory(tmp_path / "out")
    before = _snapshot(tmp_path)
    completed = subprocess.run(
        [sys.executable, "send_signal.py", "SIGTERM", "run", "study.toml", "--out", "out", "--force"],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        timeout=120,
        check=False,
    )
    assert completed.returncode == -signal.SIGTERM, completed.stderr[-2000:]
    assert _snapshot(tmp_path) == before


def test_signal_handlers_are_installed_for_the_write_only(work, monkeypatch, capsys):
    seen = {}
    import robotol.study as run_module

    real_run_study = run_module.run_study

    def run_study(*arguments, **keywords):
        seen["computing"] = signal.getsignal(signal.SIGTERM)
        return real_run_study(*arguments, **keywords)

    real_write_text = Path.write_text

    def write_text(self, *arguments, **keywords):
        seen.setdefault("writing", signal.getsignal(signal.SIGTERM))
        return real_write_text(self, *arguments, **keywords)

    monkeypatch.setattr(run_module, "run_study", run_study)
    monkeypatch.setattr(Path, "write_text", write_text)
    before = signal.getsignal(signal.SIGTERM)
    assert main(["run", "study.toml", "--out", "report"]) == 0
    capsys.readouterr()
    assert seen["computing"] == before
    assert seen["writing"] != before
    assert signal.getsignal(signal.SIGTERM) == before


def test_the_signal_rules_are_documented():
    text = (Path(__file__).resolve().parents[2] / "docs" / "output-safety.md").read_text(encoding="utf-8")
    for fragment in ("SIGTERM", "SIGHUP", "SIGINT", MARKER_NAME, "symbolic link", "--force"):
        assert fragment in text
