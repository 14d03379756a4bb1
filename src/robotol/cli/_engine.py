"""``--workers N`` and ``--scheduler ADDRESS``: where a command's kinematics tasks run.

``--workers`` starts a local process pool (default: the machine's cores, and no pool at all for a study too small
to gain from one); ``--scheduler`` connects to a dask.distributed scheduler and uses its client's standard
executor. Either way the results are bit-identical to a serial run (:mod:`robotol.evaluate.engine`). Only this
module imports dask, and only when ``--scheduler`` is given; the process pool is imported only when one starts
(``robotol --help`` and a missing study file load neither).
"""

from __future__ import annotations

import argparse
import contextlib
import os
from collections.abc import Iterator
from typing import TYPE_CHECKING

from robotol.cli._arguments import positive_integer
from robotol.errors import RobotolError

if TYPE_CHECKING:
    import concurrent.futures

PARALLEL_THRESHOLD = 1_000_000
"""Planned kinematics evaluations below which ``--workers`` by default runs in this process. Measured on the
2-core development machine (Monte Carlo, Puma 560, best of three, pool started for each run): at 3.9e5
evaluations a 2-process pool was even with one process (0.118 s against 0.115 s), at 9.6e5 it was 1.4x faster;
so a pool pays from about 10^6 evaluations."""

CONNECT_TIMEOUT = 10
"""Seconds to wait for a dask scheduler before the command fails with a one-line error."""


def machine_cores() -> int:
    """The cores this process may run on."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not every platform has CPU affinity
        return os.cpu_count() or 1


def add_engine_options(parser: argparse.ArgumentParser, *, scheduler: bool = True) -> None:
    """Add ``--workers`` and (unless ``scheduler`` is false) ``--scheduler`` to a command that runs a study."""
    group = parser.add_mutually_exclusive_group()
    group.add_argument(
        "--workers",
        type=positive_integer,
        metavar="N",
        help="local worker processes (default: the machine's cores, or 1 for a study under "
        f"{PARALLEL_THRESHOLD:.0e} evaluations); the results do not depend on it",
    )
    if not scheduler:
        return
    group.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        help="run on a dask.distributed cluster, e.g. tcp://127.0.0.1:8786 (pip install 'robotol[dask]'); "
        "the results are the same as on one machine",
    )


def chosen_workers(arguments: argparse.Namespace, planned_evaluations: int) -> int:
    """The local workers ``--workers`` asks for, or the default for a study of ``planned_evaluations``."""
    if getattr(arguments, "workers", None) is not None:
        return int(arguments.workers)
    return 1 if planned_evaluations < PARALLEL_THRESHOLD else machine_cores()


@contextlib.contextmanager
def study_executor(
    arguments: argparse.Namespace, planned_evaluations: int, *, compiled_chain: bool = False
) -> Iterator[concurrent.futures.Executor | None]:
    """The executor the options ask for (``None``: run here), shut down on leaving; Ctrl-C cancels its tasks.

    With ``compiled_chain`` each worker of a process pool loads the compiled DH chain as it starts (workers forked
    after this process loaded it have it already; spawned ones, as on macOS, load it then).
    """
    address = getattr(arguments, "scheduler", None)
    if address is not None:
        with _dask_executor(address) as executor:
            yield executor
        return
    workers = chosen_workers(arguments, planned_evaluations)
    if workers == 1:
        yield None
        return
    from concurrent.futures import ProcessPoolExecutor

    if compiled_chain:
        from robotol.kinematics.compiled import load_compiled_chain

        pool = ProcessPoolExecutor(max_workers=workers, initializer=load_compiled_chain)
    else:
        pool = ProcessPoolExecutor(max_workers=workers)
    try:
        yield pool
    except BaseException:
        pool.shutdown(wait=False, cancel_futures=True)
        raise
    pool.shutdown(wait=True)


@contextlib.contextmanager
def _dask_executor(address: str) -> Iterator[concurrent.futures.Executor]:
    try:
        from distributed import Client
    except ImportError:
        raise RobotolError(f"--scheduler {address} needs dask.distributed: pip install 'robotol[dask]'") from None
    try:
        client = Client(address, timeout=CONNECT_TIMEOUT, set_as_default=False)
    except (OSError, TimeoutError, ValueError) as error:
        reason = " ".join(str(error).split()) or type(error).__name__
        raise RobotolError(
            f"cannot reach the dask scheduler at {address} within {CONNECT_TIMEOUT} s ({reason})"
        ) from None
    executor = client.get_executor(pure=False)
    try:
        yield executor
    except BaseException:
        executor.shutdown(wait=False)
        raise
    finally:
        client.close()
