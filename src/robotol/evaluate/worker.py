"""Set-up of a dask worker for robotol: ``dask worker ADDRESS --preload robotol.evaluate.worker``.

The worker imports robotol's evaluation code (numpy, scipy) and loads the compiled DH chain (when numba is installed
and ``ROBOTOL_COMPILED`` is not ``0``) as it starts, so that a long-lived cluster pays for both once, not in the
first tasks of every study. The numbers do not depend on it.

Public names: ``dask_setup(worker)`` (called by dask for a preload module).
"""

from __future__ import annotations

from typing import Any

import robotol.evaluate  # noqa: F401  (imported for the worker's later tasks)
from robotol.kinematics.compiled import load_compiled_chain


def dask_setup(worker: Any) -> None:
    """Load the compiled chain in the starting worker (dask's preload hook; ``worker`` is not used)."""
    load_compiled_chain()
