"""Progress of long runs on stderr: a bar redrawn in place on a terminal, else a line per chunk of work.

The lines (for a log file or a batch job) come at most every ``LineProgress.interval`` seconds, the first only
once a run has taken that long, so a short run writes nothing. Neither ever writes to stdout, where ``--format
json`` prints its output. Written here rather than taken from a library: a few lines do the job, and the CLI
stays free of another dependency. Public names: ``TerminalProgress``, ``LineProgress``,
``progress_for(stream=None)``.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable
from typing import TextIO

from robotol.report.format import format_number

_WIDTH = 30


class TerminalProgress:
    """A callable ``progress(done, total)`` that redraws one line ``[####....]  42 %  done/total label``."""

    def __init__(self, stream: TextIO, label: str = "evaluations") -> None:
        self.stream = stream
        self.label = label
        self.last_percent = -1
        self.drawn = False

    def __call__(self, done: int, total: int) -> None:
        percent = 100 if total <= 0 else int(100 * done / total)
        if percent == self.last_percent:
            return
        self.last_percent = percent
        filled = _WIDTH * percent // 100
        bar = "#" * filled + "." * (_WIDTH - filled)
        self.stream.write(f"\r[{bar}] {percent:3d} %  {format_number(done, 3)}/{format_number(total, 3)} {self.label}")
        self.stream.flush()
        self.drawn = True

    def close(self) -> None:
        """End the bar's line (if one was drawn)."""
        if self.drawn:
            self.stream.write("\n")
            self.stream.flush()
            self.drawn = False


class LineProgress:
    """A callable ``progress(done, total)`` that writes a line ``robotol: 42 % (done/total label), 12 s elapsed,
    about 16 s left`` when at least ``interval`` seconds passed since the start or the last line."""

    def __init__(
        self,
        stream: TextIO,
        label: str = "evaluations",
        *,
        interval: float = 5.0,
        clock: Callable[[], float] = time.monotonic,
    ) -> None:
        self.stream = stream
        self.label = label
        self.interval = interval
        self.clock = clock
        self.start = clock()
        self.last = self.start

    def __call__(self, done: int, total: int) -> None:
        now = self.clock()
        if now - self.last < self.interval:
            return
        self.last = now
        elapsed = now - self.start
        percent = 100 if total <= 0 else int(100 * done / total)
        left = ""
        if 0 < done < total:
            left = f", about {format_number(elapsed * (total - done) / done, 2)} s left"
        self.stream.write(
            f"robotol: {percent:3d} % ({format_number(done, 3)}/{format_number(total, 3)} {self.label}), "
            f"{format_number(elapsed, 2)} s elapsed{left}\n"
        )
        self.stream.flush()

    def close(self) -> None:
        """Nothing to end (every line is complete)."""


def progress_for(stream: TextIO | None = None) -> TerminalProgress | LineProgress:
    """A progress bar on ``stream`` (default stderr) if it is a terminal, else progress lines on it."""
    target = sys.stderr if stream is None else stream
    isatty = getattr(target, "isatty", None)
    if isatty is None or not isatty():
        return LineProgress(target)
    return TerminalProgress(target)
