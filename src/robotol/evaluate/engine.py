"""One execution interface: tasks submitted to a ``concurrent.futures.Executor``, merged once each, in order.

An estimator cuts its work into tasks (:mod:`robotol.evaluate.budget`) and hands them to :func:`run_tasks` with
a *merge* callback. The results are merged strictly in task order, whatever order the executor completes them
in, and the serial path (no executor) merges the same results in the same order: floating-point sums are
therefore folded in one fixed order and the results are bit-identical on one worker, many, or a cluster.

Any standard executor works: ``concurrent.futures.ProcessPoolExecutor``, a dask.distributed client's
``get_executor()``, or a test's fake. robotol never imports an engine here.

Faults. A task whose worker died (the pool reports a broken executor, or dask gives up on a killed worker) is
submitted again, at most :data:`RETRIES` times, then run in this process; results are deterministic, so a
retried task gives the same result, and each task's result is merged exactly once. Any other exception of a
task cancels the outstanding tasks and is raised. A ``KeyboardInterrupt`` cancels the outstanding tasks too.

Public names: ``run_tasks(function, tasks, merge, *, executor=None, weights=None, progress=None, window=None)``,
``executor_workers(executor)``, ``RETRIES``.
"""

from __future__ import annotations

import concurrent.futures
import contextlib
from collections.abc import Callable, Sequence
from typing import Any

RETRIES = 3
"""Resubmissions of a task whose worker died before it is run in this process."""

_WORKER_LOST = frozenset({"BrokenProcessPool", "BrokenExecutor", "BrokenThreadPool", "KilledWorker"})


def executor_workers(executor: concurrent.futures.Executor | None) -> int:
    """Workers of an executor, as far as it says (1 without an executor, 4 when it does not say)."""
    if executor is None:
        return 1
    workers = getattr(executor, "_max_workers", None)  # concurrent.futures pools
    client = getattr(executor, "_client", None)  # a dask.distributed ClientExecutor: its client's threads
    if workers is None and client is not None and hasattr(client, "nthreads"):
        try:
            workers = sum(client.nthreads().values())
        except Exception:  # a client that cannot answer still runs tasks: fall back to the default
            workers = None
    return int(workers) if isinstance(workers, int) and workers > 0 else 4


def _worker_lost(error: BaseException) -> bool:
    """True when ``error`` says the worker running the task went away (not that the task itself failed)."""
    return any(cls.__name__ in _WORKER_LOST for cls in type(error).__mro__)


def run_tasks(
    function: Callable[..., Any],
    tasks: Sequence[tuple],
    merge: Callable[[int, Any], None],
    *,
    executor: concurrent.futures.Executor | None = None,
    weights: Sequence[int] | None = None,
    progress: Callable[[int], None] | None = None,
    window: int | None = None,
) -> None:
    """Run ``function(*task)`` for every task and call ``merge(index, result)`` once per task, in task order.

    Parameters
    ----------
    function : callable
        A module-level function (it is pickled to the workers) of each task's arguments.
    tasks : sequence of tuple
        The arguments of each task.
    merge : callable
        Called as ``merge(index, result)`` in increasing ``index``, exactly once per task.
    executor : concurrent.futures.Executor, optional
        Where the tasks run; ``None`` runs them here, one after the other (the same merge order).
    weights : sequence of int, optional
        The work of each task (for example its evaluations), reported to ``progress``; default 1 each.
    progress : callable, optional
        Called as ``progress(weight)`` as each task is merged.
    window : int, optional
        Tasks submitted ahead of the next one to merge (bounds the results held at once); default four per
        worker.
    """
    weights = [1] * len(tasks) if weights is None else list(weights)

    def merged(index: int, result: Any) -> None:
        merge(index, result)
        if progress is not None:
            progress(weights[index])

    if executor is None or len(tasks) == 1:  # one task gains nothing from shipping it elsewhere
        for index, arguments in enumerate(tasks):
            merged(index, function(*arguments))
        return
    window = max(2, 4 * executor_workers(executor)) if window is None else max(1, int(window))
    futures: dict[int, concurrent.futures.Future] = {}
    attempts = [0] * len(tasks)
    submitted = 0
    local = False  # set when the executor cannot take work any more: the rest runs here
    try:
        for index in range(len(tasks)):
            while not local and submitted < len(tasks) and submitted < index + window:
                try:
                    futures[submitted] = executor.submit(function, *tasks[submitted])
                except RuntimeError:  # a broken or shut-down pool refuses new work
                    local = True
                    break
                submitted += 1
            result = _result(function, tasks, index, futures, attempts, executor)
            futures.pop(index, None)
            merged(index, result)
    except BaseException:
        for future in futures.values():
            future.cancel()
        raise


def _result(function, tasks, index, futures, attempts, executor) -> Any:
    """The result of task ``index``: from its future, resubmitted while its worker dies, else computed here."""
    while index in futures:
        try:
            return futures[index].result()
        except BaseException as error:
            if not _worker_lost(error):
                raise
            attempts[index] += 1
            del futures[index]
            if attempts[index] <= RETRIES:
                with contextlib.suppress(RuntimeError):  # a broken pool: the task runs here
                    futures[index] = executor.submit(function, *tasks[index])
    return function(*tasks[index])
