"""How ``robotol paper`` imports and draws: its imports frozen out of the garbage collector's way, and its figures
drawn on two cores by forked processes while the studies run.

Public names (for :mod:`robotol.cli.paper`): ``import_frozen(*modules)``, ``drawing_process(arguments)``,
``drawn_figures(drawing, comparison)``.
"""

from __future__ import annotations

import argparse
import contextlib
import gc
import importlib
from collections.abc import Iterator
from typing import TYPE_CHECKING, Any

from robotol.cli._engine import machine_cores

if TYPE_CHECKING:
    import concurrent.futures


def import_frozen(*modules: str) -> None:
    """Import ``modules`` with the cyclic garbage collector paused, then freeze what is imported.

    The command's imports (numpy, scipy.special, the pydantic models, matplotlib) leave about 10^5 long-lived
    objects and no garbage. In the collector's generations every full collection of the run would walk them
    again, about a tenth of a second over one run; frozen, they are skipped, and the run's own garbage is
    collected as usual.
    """
    enabled = gc.isenabled()
    gc.disable()
    try:
        for module in modules:
            importlib.import_module(module)
    finally:
        gc.freeze()
        if enabled:
            gc.enable()


# The report's six figures take longer to draw than the studies take to run, and matplotlib takes as long to import.
# With a second core, a process forked before the studies ("the drawing process") imports matplotlib, draws a
# small figure (the font and the PNG encoder load on the first) and forks a helper while this one runs the
# studies; then it is sent the comparison (about 100 kB) and draws half of the figures while the helper draws the
# other half. Only the comparison goes out and only PNG bytes come back; the bytes are the same wherever drawn.
# Both ignore Ctrl-C (this process handles it and shuts them down); the helper is a daemon of the drawing process
# (ended when that one ends) and ends by itself when its pipe closes (the drawing process died); the drawing
# process ends by itself when this one died without shutting it down (SIGTERM, SIGKILL).
_HELPER_FIGURES = (0, 1, 5)
_HELPER: dict[str, Any] = {}
_DRAWING_MODULES = ("matplotlib.figure", "matplotlib.backends.backend_agg", "robotol.paper.figures")


def _draw(comparison: Any, indices: tuple[int, ...]) -> tuple[Any, ...]:
    from robotol.paper.figures import paper_figures

    return paper_figures(comparison, indices)


def _helper_main(connection: Any, other_end: Any) -> None:
    """The helper: draw the one job that comes down the pipe and send the figures back."""
    other_end.close()  # so that the pipe closes when the drawing process ends
    try:
        comparison, indices = connection.recv()
        connection.send(_draw(comparison, indices))
    except (EOFError, OSError):  # the drawing process ended first: nobody waits for these figures
        return


def _prepare_drawing() -> None:
    """Run in the drawing process while the studies run: import, warm up, fork the helper."""
    import multiprocessing
    import signal

    from robotol.report import warm_up_drawing

    signal.signal(signal.SIGINT, signal.SIG_IGN)
    import_frozen(*_DRAWING_MODULES)
    warm_up_drawing()
    context = multiprocessing.get_context("fork")
    mine, theirs = context.Pipe()
    helper = context.Process(target=_helper_main, args=(theirs, mine), daemon=True)
    helper.start()
    theirs.close()
    _HELPER["connection"] = mine


def _end_with_parent(parent: int) -> None:
    """End this process soon after ``parent``, the process that started it, ends (killed by SIGTERM or SIGKILL,
    it cannot shut its pool down): a thread watches for the parent to change, from the moment the drawing process
    starts. The helper then ends as its pipe closes."""
    import os
    import threading
    import time

    def watch() -> None:
        while os.getppid() == parent:
            time.sleep(0.2)
        os._exit(1)

    threading.Thread(target=watch, name="robotol-end-with-parent", daemon=True).start()


def _draw_with_helper(comparison: Any) -> tuple[Any, ...]:
    """Every figure of the report in report order, some drawn by the helper; runs in the drawing process."""
    from robotol.paper.figures import FIGURE_COUNT

    connection = _HELPER.pop("connection", None)
    helper_figures = () if connection is None else _HELPER_FIGURES
    mine = tuple(index for index in range(FIGURE_COUNT) if index not in helper_figures)
    if connection is not None:
        try:
            connection.send((comparison, helper_figures))
        except OSError:  # the helper died before its job
            connection, helper_figures, mine = None, (), tuple(range(FIGURE_COUNT))
    drawn = dict(zip(mine, _draw(comparison, mine), strict=True))
    if connection is not None:
        try:
            theirs = connection.recv()
        except (EOFError, OSError):  # the helper died: draw its figures here
            theirs = _draw(comparison, helper_figures)
        connection.close()
        drawn.update(zip(helper_figures, theirs, strict=True))
    return tuple(drawn[index] for index in range(FIGURE_COUNT))


@contextlib.contextmanager
def drawing_process(arguments: argparse.Namespace) -> Iterator[concurrent.futures.Executor | None]:
    """A forked process importing matplotlib from now on, when there is a second core and the options allow it;
    None: the figures are drawn here."""
    # Imported here: every `robotol ... --help` imports this module to register the command.
    import concurrent.futures
    import multiprocessing
    import os

    local = getattr(arguments, "scheduler", None) is None and getattr(arguments, "workers", None) != 1
    if not local or machine_cores() < 2 or "fork" not in multiprocessing.get_all_start_methods():
        yield None
        return
    pool = concurrent.futures.ProcessPoolExecutor(
        1, mp_context=multiprocessing.get_context("fork"), initializer=_end_with_parent, initargs=(os.getpid(),)
    )
    try:
        pool.submit(_prepare_drawing)
        yield pool
    finally:
        pool.shutdown(wait=True, cancel_futures=True)


def drawn_figures(drawing: concurrent.futures.Executor | None, comparison: Any) -> tuple[Any, ...]:
    """The report's figures, from the drawing process when there is one (and it has not died), else drawn here."""
    if drawing is not None:
        import concurrent.futures

        try:
            return drawing.submit(_draw_with_helper, comparison).result()
        except concurrent.futures.process.BrokenProcessPool:
            pass
    import_frozen(*_DRAWING_MODULES)
    from robotol.paper.figures import paper_figures

    return paper_figures(comparison)
