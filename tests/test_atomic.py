"""Atomic output never leaves partial files and never loses existing content."""

import errno
import os
import shutil
import signal
from pathlib import Path

import pytest

from robotol.atomic import MARKER_NAME, atomic_directory, holds_marker, write_text_atomic
from robotol.errors import OutputError


def test_failed_block_leaves_no_directory(tmp_path):
    target = tmp_path / "out"
    with pytest.raises(RuntimeError), atomic_directory(target) as staging:
        (staging / "half.txt").write_text("x")
        raise RuntimeError("boom")
    assert not target.exists()
    assert [p.name for p in tmp_path.iterdir()] == []


def test_non_empty_directory_refused_without_force(tmp_path):
    target = tmp_path / "out"
    target.mkdir()
    (target / "keep.txt").write_text("precious")
    with pytest.raises(OutputError, match="not empty"), atomic_directory(target):
        pass
    assert (target / "keep.txt").read_text() == "precious"


def _robotol_directory(target, name="old.txt", text="old"):
    # A directory robotol wrote (it holds the marker), the only kind --force replaces.
    with atomic_directory(target) as staging:
        (staging / name).write_text(text)


def test_force_replaces_only_after_success(tmp_path):
    target = tmp_path / "out"
    _robotol_directory(target)
    with pytest.raises(RuntimeError), atomic_directory(target, force=True) as staging:
        (staging / "new.txt").write_text("new")
        raise RuntimeError("boom")
    assert (target / "old.txt").read_text() == "old"
    with atomic_directory(target, force=True) as staging:
        (staging / "new.txt").write_text("new")
    assert sorted(p.name for p in target.iterdir()) == [MARKER_NAME, "new.txt"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]


def test_write_text_atomic_replaces_whole_file(tmp_path):
    path = tmp_path / "a.txt"
    write_text_atomic(path, "one")
    write_text_atomic(path, "two")
    assert path.read_text() == "two"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.txt"]


def test_current_directory_and_its_parents_are_refused(tmp_path, monkeypatch):
    work = tmp_path / "work"
    work.mkdir()
    (work / "keep.txt").write_text("precious")
    monkeypatch.chdir(work)
    for target in (".", "..", str(work)):
        with pytest.raises(OutputError, match="current directory"), atomic_directory(target, force=True):
            pass
    assert (work / "keep.txt").read_text() == "precious"
    assert sorted(p.name for p in work.iterdir()) == ["keep.txt"]


def test_output_follows_the_umask(tmp_path):
    import os

    previous = os.umask(0o027)
    try:
        write_text_atomic(tmp_path / "a.txt", "x")
        with atomic_directory(tmp_path / "out") as staging:
            (staging / "b.txt").write_text("y")
    finally:
        os.umask(previous)
    assert (tmp_path / "a.txt").stat().st_mode & 0o777 == 0o640
    assert (tmp_path / "out").stat().st_mode & 0o777 == 0o750


def test_a_failed_replace_keeps_the_old_directory(tmp_path, monkeypatch):
    import os

    target = tmp_path / "out"
    _robotol_directory(target)
    real_replace = os.replace

    def failing_replace(source, destination):
        if str(source).endswith(".tmp"):
            raise PermissionError(13, "Permission denied")
        return real_replace(source, destination)

    monkeypatch.setattr(os, "replace", failing_replace)
    with pytest.raises(OutputError, match="cannot replace"), atomic_directory(target, force=True) as staging:
        (staging / "new.txt").write_text("new")
    assert (target / "old.txt").read_text() == "old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]


def test_every_output_directory_holds_the_marker(tmp_path):
    target = tmp_path / "out"
    with atomic_directory(target) as staging:
        (staging / "a.txt").write_text("a")
    assert holds_marker(target)
    assert "robotol" in (target / MARKER_NAME).read_text(encoding="utf-8")


def test_force_refuses_a_directory_robotol_did_not_write(tmp_path):
    target = tmp_path / "Documents"
    target.mkdir()
    (target / "thesis.txt").write_text("years of work")
    expected = pytest.raises(OutputError, match="replaces only a directory robotol wrote")
    with expected, atomic_directory(target, force=True):
        raise AssertionError("the block must not run")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["Documents"]
    assert (target / "thesis.txt").read_text() == "years of work"


def test_force_refuses_a_directory_holding_an_input(tmp_path):
    target = tmp_path / "out"
    _robotol_directory(target)
    (target / "arms").mkdir()
    (target / "arms" / "arm.toml").write_text("robot")
    expected = pytest.raises(OutputError, match="holds the robot file")
    with expected, atomic_directory(target, force=True, inputs=[("the robot file", target / "arms" / "arm.toml")]):
        raise AssertionError("the block must not run")
    assert (target / "arms" / "arm.toml").read_text() == "robot"


def test_the_marker_is_checked_again_before_anything_moves(tmp_path):
    # The directory may change during a long run: it is checked again just before the old one is moved.
    target = tmp_path / "out"
    _robotol_directory(target)
    expected = pytest.raises(OutputError, match="replaces only a directory robotol wrote")
    with expected, atomic_directory(target, force=True) as staging:
        (staging / "new.txt").write_text("new")
        (target / MARKER_NAME).unlink()
        (target / "mine.txt").write_text("mine")
    assert sorted(p.name for p in target.iterdir()) == ["mine.txt", "old.txt"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]


def test_a_symbolic_link_is_neither_written_through_nor_replaced(tmp_path):
    real = tmp_path / "real"
    _robotol_directory(real)
    (tmp_path / "alias").symlink_to("real")
    (tmp_path / "file.txt").write_text("mine")
    (tmp_path / "file-link").symlink_to("file.txt")
    with pytest.raises(OutputError, match="is a symbolic link"), atomic_directory(tmp_path / "alias", force=True):
        raise AssertionError("the block must not run")
    with pytest.raises(OutputError, match="is a symbolic link"):
        write_text_atomic(tmp_path / "file-link", "new")
    assert (tmp_path / "alias").is_symlink() and (tmp_path / "file-link").is_symlink()
    assert (tmp_path / "file.txt").read_text() == "mine"
    assert sorted(p.name for p in real.iterdir()) == [MARKER_NAME, "old.txt"]


def test_a_write_error_is_one_line_and_leaves_nothing(tmp_path, monkeypatch):
    target = tmp_path / "out"
    expected = pytest.raises(OutputError, match="No space left on device; nothing was written")
    with expected, atomic_directory(target) as staging:
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC), str(staging / "report.html"))
    assert list(tmp_path.iterdir()) == []
    (tmp_path / "a.txt").write_text("old")
    real_fdopen = os.fdopen

    def full_disk(*arguments, **keywords):
        stream = real_fdopen(*arguments, **keywords)
        stream.close()
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(os, "fdopen", full_disk)
    with pytest.raises(OutputError, match="No space left on device; the file was not changed"):
        write_text_atomic(tmp_path / "a.txt", "new")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.txt"]
    assert (tmp_path / "a.txt").read_text() == "old"


def test_an_old_directory_left_behind_is_reported(tmp_path, monkeypatch):
    # Removal is checked before the move; should it still fail, the leftover is named, never left silently.
    target = tmp_path / "out"
    _robotol_directory(target)
    real_rmtree = shutil.rmtree

    def failing_rmtree(path, ignore_errors=False, onerror=None):
        if str(path).endswith(".old") and onerror is not None:
            onerror(os.rmdir, str(path), (PermissionError, PermissionError(13, "Permission denied"), None))
            return
        real_rmtree(path, ignore_errors=ignore_errors, onerror=onerror)

    monkeypatch.setattr(shutil, "rmtree", failing_rmtree)
    expected = pytest.raises(OutputError, match=r"the new output is complete, but the old directory, moved to .*\.old")
    with expected, atomic_directory(target, force=True) as staging:
        (staging / "new.txt").write_text("new")
    assert (target / "new.txt").read_text() == "new"


def _previous_handler(received):
    def handler(number, frame):
        received.append(number)

    return handler


@pytest.mark.parametrize("name", ["SIGTERM", "SIGHUP"])
def test_a_signal_during_the_write_removes_the_staging_then_reaches_the_previous_handler(tmp_path, name):
    number = getattr(signal, name)
    received: list[int] = []
    staging_seen: list[Path] = []
    previous = signal.signal(number, _previous_handler(received))
    try:
        with pytest.raises(OutputError, match=f"interrupted by {name}"), atomic_directory(tmp_path / "out") as staging:
            staging_seen.append(staging)
            os.kill(os.getpid(), number)
            raise AssertionError("the signal must stop the write")
        assert received == [number]
        assert signal.getsignal(number).__name__ == "handler"  # the previous handler is back
    finally:
        signal.signal(number, previous)
    assert not staging_seen[0].exists()
    assert list(tmp_path.iterdir()) == []


def test_an_ignored_signal_stays_ignored(tmp_path):
    previous = signal.signal(signal.SIGHUP, signal.SIG_IGN)
    try:
        with atomic_directory(tmp_path / "out") as staging:
            assert signal.getsignal(signal.SIGHUP) is signal.SIG_IGN
            os.kill(os.getpid(), signal.SIGHUP)  # as under nohup: ignored, the write completes
            (staging / "a.txt").write_text("a")
        assert signal.getsignal(signal.SIGHUP) is signal.SIG_IGN
    finally:
        signal.signal(signal.SIGHUP, previous)
    assert (tmp_path / "out" / "a.txt").read_text() == "a"
