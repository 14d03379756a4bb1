"""Atomic output never leaves partial files and never loses existing content."""

import pytest

from robotol.atomic import MARKER_NAME, atomic_directory, write_text_atomic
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
