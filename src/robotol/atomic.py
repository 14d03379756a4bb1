"""Atomic output: files and directories appear whole or not at all, and nothing of the user's is lost.

The rules (``docs/output-safety.md``): every output directory robotol writes holds a marker file
(:data:`MARKER_NAME`); ``force`` replaces an existing non-empty directory only when it holds that marker, and
never a directory that holds an input of the run; a symbolic link is never written through or replaced; every
problem of an output path is found by :func:`check_output_directory` / :func:`check_output_file` before any work;
SIGINT, SIGTERM and SIGHUP during the write remove the staging directory before the process ends.
"""

from __future__ import annotations

import contextlib
import errno
import os
import shutil
import signal
import stat
import tempfile
import threading
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path
from types import FrameType
from typing import Any

from robotol._version import __version__
from robotol.errors import OutputError

MARKER_NAME = ".robotol-output"
"""The file robotol leaves in every output directory it writes; ``--force`` replaces only a directory holding it."""

_MARKER_TEXT = (
    "robotol {version} wrote this directory. `robotol run --force` and `robotol paper --force` replace only a\n"
    "directory holding this file; delete it to protect the directory from being replaced.\n"
)

InputFile = tuple[str, str | os.PathLike[str]]
"""An input of a run as ``(what it is, path)``, e.g. ``("the study file", "study.toml")``."""

_STAGING_NAME_BYTES = 64
"""The staging and backup names start with at most this much of the target's name, so any legal name works."""

_DEFAULT_NAME_MAX = 255


def _umask() -> int:
    # The only portable way to read the umask is to set it and put it back.
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def _reason(error: BaseException) -> str:
    # shutil.rmtree's error callback hands over the exception as a BaseException; it is an OSError in practice.
    strerror = error.strerror if isinstance(error, OSError) else None
    return strerror or str(error)


# --- checks of an output path, before any work ------------------------------------------------------------------


def _check_utf8(path: Path, what: str, example: str) -> None:
    try:
        str(path).encode("utf-8")
    except UnicodeEncodeError:
        # Bytes that are not UTF-8 arrive as surrogates; messages, reports and links could not print them.
        raise OutputError(
            f"--out {os.fsencode(path)!r}: the {what} name is not valid UTF-8; choose a UTF-8 name{example}"
        ) from None


def _name_limit(path: Path) -> int:
    """The longest file name, in bytes, that the file system holding ``path`` (or its nearest ancestor) allows."""
    for candidate in (path, *Path(os.path.abspath(path)).parents):
        with contextlib.suppress(OSError, ValueError):
            return int(os.pathconf(candidate, "PC_NAME_MAX"))
    return _DEFAULT_NAME_MAX


def _check_name_lengths(path: Path) -> None:
    limit = _name_limit(path.parent)
    for part in path.parts:
        size = len(os.fsencode(part))
        if part != path.anchor and size > limit:
            shown = part if len(part) <= 40 else f"{part[:20]}...{part[-10:]}"
            raise OutputError(
                f"{path}: the name {shown!r} is {size} bytes long; the file system allows at most {limit} bytes "
                "per name; choose a shorter --out"
            )


def _lstat(path: Path, what: str) -> os.stat_result | None:
    """``os.lstat(path)``, None when it does not exist; any other problem is a one-line :class:`OutputError`."""
    try:
        return os.lstat(path)
    except FileNotFoundError:
        return None
    except NotADirectoryError:
        # A component of the path is a file: name the first one, as the parent check would.
        for ancestor in reversed(path.parents):
            if os.path.lexists(ancestor) and not os.path.isdir(ancestor):
                raise OutputError(
                    f"{path}: the {what} {ancestor} does not exist (it is a file); create it or choose another --out"
                ) from None
        raise OutputError(f"{path}: a component of the path is not a directory; choose another --out") from None
    except OSError as error:
        hint = " (a symbolic link loop)" if error.errno == errno.ELOOP else ""
        raise OutputError(f"{path}: cannot use this path: {_reason(error)}{hint}; choose another --out") from None


def _refuse_symbolic_link(path: Path, what: str) -> None:
    link = os.readlink(path)
    try:
        os.stat(path)
    except OSError as error:
        problem = "loops" if error.errno == errno.ELOOP else f"points nowhere ({_reason(error)})"
        raise OutputError(
            f"{path}: is a symbolic link (to {link}) that {problem}; robotol never writes through or replaces a "
            f"symbolic link: give a real {what} path"
        ) from None
    raise OutputError(
        f"{path}: is a symbolic link (to {link}); robotol never writes through or replaces a symbolic link: give "
        f"the {what} it points to ({os.path.realpath(path)}) or a new name"
    )


def _refuse_working_directory(path: Path) -> None:
    locations = {Path(os.path.abspath(path)), Path(os.path.realpath(path))}
    working = Path(os.path.realpath(Path.cwd()))
    for location in locations:
        if location == working or location in working.parents:
            raise OutputError(f"{path}: is the current directory or one of its parents; choose a new output directory")


def _refuse_inputs(path: Path, inputs: Sequence[InputFile], *, directory: bool) -> None:
    """Refuse an output that is an input, or (for a directory) holds one: as given or through symbolic links."""
    targets = {Path(os.path.abspath(path)), Path(os.path.realpath(path))}
    for role, input_path in inputs:
        for location in {Path(os.path.abspath(input_path)), Path(os.path.realpath(input_path))}:
            if location in targets:
                raise OutputError(f"{path}: is {role}; --out must name a new file, not an input of the command")
            if directory and targets & set(location.parents):
                raise OutputError(
                    f"{path}: holds {role} {input_path}; --out must be a new directory, not {role}'s directory "
                    "or one of its parents"
                )


def _refuse_unremovable(path: Path) -> None:
    """Refuse a directory that cannot be removed whole (found before anything is moved, so nothing is left)."""

    def refuse(error: OSError) -> None:
        raise OutputError(f"{path}: --force cannot replace it: {error.filename}: {_reason(error)}")

    for directory, subdirectories, _ in os.walk(path, onerror=refuse):
        if not os.access(directory, os.W_OK | os.X_OK):
            raise OutputError(
                f"{path}: --force cannot replace it: {directory} is not writable, so the old directory could not "
                "be removed whole; make it writable or remove it yourself"
            )
        for name in subdirectories:
            if os.path.ismount(os.path.join(directory, name)):
                raise OutputError(
                    f"{path}: --force cannot replace it: {os.path.join(directory, name)} is a mount point"
                )


def _non_empty(directory: Path) -> bool:
    with os.scandir(directory) as entries:
        return any(True for _ in entries)


def holds_marker(path: str | os.PathLike[str]) -> bool:
    """True when ``path`` is a directory robotol wrote (it holds a regular :data:`MARKER_NAME` file)."""
    with contextlib.suppress(OSError):
        return stat.S_ISREG(os.lstat(Path(path) / MARKER_NAME).st_mode)
    return False


def _check_parent(path: Path, what: str, *, directory: bool) -> None:
    """Refuse ``path`` when its parent is missing, not a directory, or cannot be written (probed as the write)."""
    parent = path.parent
    if not os.path.isdir(parent):
        kind = " (it is a file)" if os.path.lexists(parent) else ""
        raise OutputError(f"{path}: the {what} {parent} does not exist{kind}; create it or choose another --out")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise OutputError(f"{path}: cannot write in {parent}: Permission denied (the directory must be writable)")
    prefix, suffix = _staging_affixes(path, ".tmp")
    try:
        # The same kind of name the atomic write stages into, in the same directory.
        if directory:
            os.rmdir(tempfile.mkdtemp(prefix=prefix, suffix=suffix, dir=parent))
        else:
            handle, probe = tempfile.mkstemp(prefix=prefix, suffix=suffix, dir=parent)
            os.close(handle)
            os.unlink(probe)
    except OSError as error:
        raise OutputError(f"{path}: cannot write in {parent}: {_reason(error)}") from None


def check_output_directory(
    path: str | os.PathLike[str], *, force: bool = False, inputs: Sequence[InputFile] = ()
) -> Path:
    """Refuse an output directory that cannot or must not be written, before any work; return it as a Path.

    Refused, with a one-line :class:`OutputError`: a name that is not UTF-8 or longer than the file system
    allows; a path that cannot be followed (a symbolic-link loop, a component that is a file or cannot be
    searched); a symbolic link (robotol neither writes through one nor replaces it); an existing file; the
    current directory or one of its parents; a directory that holds any of ``inputs`` (as given or through
    symbolic links); a non-empty directory without ``force``; with ``force``, a non-empty directory without
    robotol's marker file, or one that cannot be removed whole; a mount point; and a parent directory that is
    missing or cannot be written (a temporary directory is created in it and removed, as the write will do).
    """
    target = Path(path)
    _check_utf8(target, "directory", "")
    _check_name_lengths(target)
    status = _lstat(target, "parent directory")
    if status is not None and stat.S_ISLNK(status.st_mode):
        # What the link leads to is named first when it is the user's work: the current or an input's directory.
        _refuse_working_directory(target)
        _refuse_inputs(target, inputs, directory=True)
        _refuse_symbolic_link(target, "directory")
    if status is not None and not stat.S_ISDIR(status.st_mode):
        raise OutputError(f"{target}: exists and is not a directory")
    if status is not None:
        try:
            non_empty = _non_empty(target)
        except OSError as error:
            raise OutputError(f"{target}: cannot list it: {_reason(error)}") from None
        if non_empty and not force:
            raise OutputError(f"{target}: directory exists and is not empty (use --force to replace it)")
    _refuse_working_directory(target)
    _refuse_inputs(target, inputs, directory=True)
    if status is not None:
        if non_empty and not holds_marker(target):
            raise OutputError(
                f"{target}: --force replaces only a directory robotol wrote (one holding its {MARKER_NAME} file), "
                "and this one may hold your files; remove it yourself or choose a new --out"
            )
        if os.path.ismount(target):
            raise OutputError(f"{target}: is a mount point; robotol cannot replace it: choose a directory below it")
        if non_empty:
            _refuse_unremovable(target)
    _check_parent(target, "parent directory", directory=True)
    return target


def check_output_file(
    path: str | os.PathLike[str],
    *,
    force: bool = False,
    inputs: Sequence[InputFile] = (),
    marker: str | None = None,
) -> Path:
    """Refuse an output file that cannot or must not be written, before any work; return it as a Path.

    Refused: a name that is not UTF-8 or too long; a path that cannot be followed; a symbolic link; a directory;
    one of ``inputs``; an existing file without ``force``, or, with ``force`` and a ``marker``, an existing file
    whose text does not begin with ``marker`` (not written by robotol); a parent directory that is missing or
    cannot be written.
    """
    target = Path(path)
    _check_utf8(target, "file", " such as study.toml")
    _check_name_lengths(target)
    status = _lstat(target, "directory")
    if status is not None and stat.S_ISLNK(status.st_mode):
        _refuse_symbolic_link(target, "file")
    if status is not None and stat.S_ISDIR(status.st_mode):
        raise OutputError(f"{target}: is a directory, expected a file path")
    _refuse_inputs(target, inputs, directory=False)
    if status is not None:
        if not force:
            raise OutputError(f"{target}: already exists (use --force to overwrite it)")
        if not stat.S_ISREG(status.st_mode):
            raise OutputError(f"{target}: exists and is not a regular file; robotol does not replace it")
        if marker is not None and not _begins_with(target, marker):
            raise OutputError(
                f"{target}: --force overwrites only a file robotol wrote (one beginning {marker!r}), and this one "
                "may be yours; remove it yourself or choose a new --out"
            )
    _check_parent(target, "directory", directory=False)
    return target


def _begins_with(path: Path, marker: str) -> bool:
    expected = marker.encode("utf-8")
    try:
        with path.open("rb") as stream:
            return stream.read(len(expected)) == expected
    except OSError:
        return False


# --- signals: the write is undone, then the process ends as the signal asks ----------------------------------------


class _Terminated(BaseException):
    """Raised by the handler of SIGTERM or SIGHUP inside a write, so that the staging is removed on the way out."""

    def __init__(self, signal_number: int) -> None:
        super().__init__(signal.Signals(signal_number).name)
        self.signal_number = signal_number


class _SignalGuard:
    """Turns SIGINT, SIGTERM and SIGHUP into exceptions during a write, and defers them in its critical part."""

    def __init__(self) -> None:
        self.pending: int | None = None
        self.critical = False

    def handle(self, signal_number: int, frame: object) -> None:
        if self.pending is not None:
            return  # a second signal while the first one's clean-up runs: let the clean-up finish
        self.pending = signal_number
        if not self.critical:
            self.raise_pending()

    def raise_pending(self) -> None:
        if self.pending == signal.SIGINT:
            raise KeyboardInterrupt
        if self.pending is not None:
            raise _Terminated(self.pending)

    @contextlib.contextmanager
    def critical_section(self) -> Iterator[None]:
        """A part that must not be cut short (swapping directories): a signal in it is acted on after it."""
        self.critical = True
        try:
            yield
        finally:
            self.critical = False
        self.raise_pending()


def _signals_to_guard() -> list[signal.Signals]:
    numbers = [signal.SIGINT, signal.SIGTERM]
    if hasattr(signal, "SIGHUP"):
        numbers.append(signal.SIGHUP)
    return numbers


_Handler = Callable[[int, FrameType | None], Any] | int | signal.Handlers | None
"""What ``signal.getsignal`` returns and ``signal.signal`` takes back."""


@contextlib.contextmanager
def _guarded_write() -> Iterator[_SignalGuard]:
    """Install the signal handlers for the duration of a write only, then put the previous ones back.

    A signal whose previous disposition was to ignore it (``nohup``) stays ignored, and SIGINT is taken over only
    from Python's default handler. After the clean-up, SIGTERM and SIGHUP are delivered again under the previous
    handler, so the process ends with the signal's conventional status (128 + the signal number in a shell).
    """
    guard = _SignalGuard()
    previous: dict[int, _Handler] = {}
    if threading.current_thread() is threading.main_thread():
        for number in _signals_to_guard():
            current = signal.getsignal(number)
            ignored = current in (None, signal.SIG_IGN)
            if ignored or (number == signal.SIGINT and current is not signal.default_int_handler):
                continue
            previous[number] = current
            signal.signal(number, guard.handle)
    try:
        yield guard
    except _Terminated as terminated:
        _restore(previous)
        previous = {}
        os.kill(os.getpid(), terminated.signal_number)
        # Still here: the previous handler chose to carry on. The write did not happen.
        raise OutputError(f"the output was not written: interrupted by {terminated}") from None
    finally:
        _restore(previous)


def _restore(previous: dict[int, _Handler]) -> None:
    for number, handler in previous.items():
        signal.signal(number, handler)


# --- writing ---------------------------------------------------------------------------------------------------


def _staging_affixes(target: Path, suffix: str) -> tuple[str, str]:
    """Prefix and suffix of a hidden staging name next to ``target``, short enough for any legal target name."""
    name = os.fsencode(target.name or "out")[:_STAGING_NAME_BYTES].decode("utf-8", "ignore")
    return f".{name}.", suffix


def write_text_atomic(path: str | os.PathLike[str], text: str) -> Path:
    """Write ``text`` to ``path`` through a temporary file in the same directory, then rename it.

    The file gets the permissions an ordinary ``open`` would give it (0666 less the umask). A symbolic link at
    ``path`` is refused (it is neither written through nor replaced); a write that fails (a full disk) or is
    interrupted by a signal leaves no temporary file and the old file unchanged.
    """
    target = Path(path)
    status = _lstat(target, "directory")
    if status is not None and stat.S_ISLNK(status.st_mode):
        _refuse_symbolic_link(target, "file")
    if status is not None and stat.S_ISDIR(status.st_mode):
        raise OutputError(f"{target}: is a directory, expected a file path")
    directory = target.parent
    if not directory.is_dir():
        raise OutputError(f"{target}: the directory {directory} does not exist")
    prefix, suffix = _staging_affixes(target, ".tmp")
    with _guarded_write() as guard:
        try:
            handle, temporary = tempfile.mkstemp(prefix=prefix, suffix=suffix, dir=directory)
        except OSError as error:
            raise OutputError(f"{target}: cannot write here: {_reason(error)}") from None
        try:
            os.fchmod(handle, 0o666 & ~_umask())
            with os.fdopen(handle, "w", encoding="utf-8") as stream:
                stream.write(text)
            with guard.critical_section():
                os.replace(temporary, target)
        except OSError as error:
            with contextlib.suppress(FileNotFoundError):
                os.unlink(temporary)
            raise OutputError(f"{target}: cannot write it: {_reason(error)}; the file was not changed") from None
        except BaseException:
            with contextlib.suppress(FileNotFoundError):
                os.unlink(temporary)
            raise
    return target


@contextlib.contextmanager
def atomic_directory(
    path: str | os.PathLike[str], *, force: bool = False, inputs: Sequence[InputFile] = ()
) -> Iterator[Path]:
    """Yield a staging directory that replaces ``path`` only if the block succeeds.

    ``path`` is checked first (:func:`check_output_directory`: without ``force`` only a missing or empty
    directory is written; with it, also one robotol wrote, never one holding ``inputs``), and the marker check is
    repeated just before the old directory is moved. The staging directory gets the marker file and 0777 less
    the umask. A block that fails, a full disk, SIGINT, SIGTERM or SIGHUP leave the old content untouched and no
    staging directory; an ``OSError`` of the block becomes a one-line :class:`OutputError`.
    """
    target = check_output_directory(path, force=force, inputs=inputs)
    prefix, suffix = _staging_affixes(target, ".tmp")
    with _guarded_write() as guard:
        try:
            staging = Path(tempfile.mkdtemp(prefix=prefix, suffix=suffix, dir=target.parent))
        except OSError as error:
            raise OutputError(f"{target}: cannot write here: {_reason(error)}") from None
        try:
            os.chmod(staging, 0o777 & ~_umask())
            (staging / MARKER_NAME).write_text(_MARKER_TEXT.format(version=__version__), encoding="utf-8")
            yield staging
            # The directory may have changed during a long run: the same refusals, again, before anything moves.
            check_output_directory(target, force=force, inputs=inputs)
            with guard.critical_section():
                _replace_directory(staging, target)
        except OSError as error:
            shutil.rmtree(staging, ignore_errors=True)
            raise OutputError(
                f"{target}: cannot write the output: {_reason(error)}; nothing was written and nothing replaced"
            ) from None
        except BaseException:
            shutil.rmtree(staging, ignore_errors=True)
            raise


def _replace_directory(staging: Path, target: Path) -> None:
    """Put ``staging`` in the place of ``target`` (missing, empty, or checked to be robotol's and removable)."""
    if not os.path.lexists(target) or not _non_empty(target):
        try:
            os.replace(staging, target)  # a rename onto an empty directory replaces it
        except OSError as error:
            raise OutputError(f"{target}: cannot replace it: {_reason(error)}") from None
        return
    prefix, _ = _staging_affixes(target, "")
    backup = Path(tempfile.mkdtemp(prefix=prefix, suffix=".old", dir=staging.parent))
    os.rmdir(backup)
    try:
        os.replace(target, backup)
    except OSError as error:
        raise OutputError(f"{target}: cannot replace it: {_reason(error)}") from None
    try:
        os.replace(staging, target)
    except OSError as error:
        os.replace(backup, target)
        raise OutputError(f"{target}: cannot replace it: {_reason(error)}") from None
    problems: list[str] = []
    shutil.rmtree(backup, onerror=lambda function, name, info: problems.append(f"{name}: {_reason(info[1])}"))
    if problems:
        # Checked removable before the move, so this takes a change during the run; say so rather than hide it.
        raise OutputError(
            f"{target}: the new output is complete, but the old directory, moved to {backup}, could not be "
            f"removed entirely ({problems[0]}); remove {backup} yourself"
        )
