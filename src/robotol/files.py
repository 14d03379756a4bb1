"""Reading user input: files without trusting their size or kind, and numbers typed by users.

Public names: ``read_bounded``, ``decode_text``, ``parse_number``, ``parse_integer``, ``NUMBER_FORM``.
"""

from __future__ import annotations

import errno
import math
import os
import re
import stat
from pathlib import Path

NUMBER_FORM = "a decimal number such as 12, -0.5 or 1.5e-3"
"""How the messages of :func:`parse_number`'s callers describe an accepted number."""

# Plain decimal notation only. Python's float() also takes "1_0" (digit separators), "nan", "infinity" and
# surrounding whitespace: a typo such as 1_0 would silently become 10.
_INTEGER = re.compile(r"[+-]?[0-9]+")
_NUMBER = re.compile(r"[+-]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][+-]?[0-9]+)?")

_KINDS = (
    (stat.S_ISFIFO, "a FIFO (named pipe)"),
    (stat.S_ISCHR, "a character device"),
    (stat.S_ISBLK, "a block device"),
    (stat.S_ISSOCK, "a socket"),
)


def parse_number(text: str) -> float:
    """The finite float written in ``text``, in plain decimal notation (an optional sign, digits, a decimal point,
    an exponent); surrounding spaces are ignored.

    Raises ``ValueError`` whose message says why: not a number (``1_0``, ``0x10``, ``1,5``, text) or not finite
    (``nan``, ``inf``, or beyond the float range such as ``1e999``). Every number a user gives outside a TOML file
    (CSV cells, command-line values) goes through this one function.
    """
    stripped = text.strip()
    if stripped.lower().lstrip("+-") in ("nan", "inf", "infinity"):
        raise ValueError(f"{text!r} is not a finite number")
    if not _NUMBER.fullmatch(stripped):
        raise ValueError(f"{text!r} is not a number (expected {NUMBER_FORM})")
    value = float(stripped)
    if not math.isfinite(value):
        raise ValueError(f"{text!r} is not a finite number (beyond the float range)")
    return value


def parse_integer(text: str) -> int:
    """The whole number written in ``text`` (an optional sign and digits; surrounding spaces are ignored).

    Raises ``ValueError`` for anything else: ``1_0``, ``0x10``, ``1.0``, ``1e3``, text.
    """
    stripped = text.strip()
    if not _INTEGER.fullmatch(stripped):
        raise ValueError(f"{text!r} is not a whole number")
    return int(stripped)


def decode_text(content: bytes, kind: str) -> str:
    """The UTF-8 text of a user file's ``content``, without a leading byte-order mark.

    ``kind`` names what the file should be (``"a TOML study file"``); it words the ``ValueError`` raised for a
    binary file (a NUL byte) or bytes that are not UTF-8 (with the byte position), the same rule for every input.
    """
    if b"\x00" in content:
        raise ValueError(f"is a binary file, not {kind}")
    try:
        text = content.decode("utf-8")
    except UnicodeDecodeError as error:
        bad = content[error.start : error.start + 1]
        raise ValueError(f"is not UTF-8 text (byte {error.start}: {bad!r}); {kind} is UTF-8 text") from None
    # Some editors and spreadsheet programs write a byte-order mark; it is not part of the content.
    return text.removeprefix("\ufeff")


def read_bounded(path: str | os.PathLike[str], limit: int) -> bytes | None:
    """Return the file's bytes, or None when it holds more than ``limit`` bytes.

    At most ``limit + 1`` bytes are read, so a huge file given by mistake cannot exhaust the memory. Only a
    regular file is read: a FIFO would block forever and a device (``/dev/zero``) never ends, so either raises
    ``OSError`` (EINVAL) whose ``strerror`` says what the path is. Any OSError propagates to the caller, which
    words it.
    """
    # O_NONBLOCK: opening a FIFO that has no writer returns at once instead of waiting for one.
    descriptor = os.open(Path(path), os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_CLOEXEC", 0))
    try:
        mode = os.fstat(descriptor).st_mode
        if stat.S_ISDIR(mode):
            raise IsADirectoryError(errno.EISDIR, os.strerror(errno.EISDIR), str(path))
        if not stat.S_ISREG(mode):
            kind = next((name for test, name in _KINDS if test(mode)), "not a regular file")
            raise OSError(errno.EINVAL, f"is {kind}, not a regular file; give a file")
        os.set_blocking(descriptor, True)
        with os.fdopen(descriptor, "rb") as stream:
            descriptor = -1
            content = stream.read(limit + 1)
    finally:
        if descriptor >= 0:
            os.close(descriptor)
    return None if len(content) > limit else content
