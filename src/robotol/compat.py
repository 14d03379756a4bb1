"""Differences between the supported scipy versions, answered in one place.

scipy >= 1.15 takes a random generator by the keyword ``rng``; the oldest supported scipy (1.11) takes it by
``random_state`` (``scipy.stats.sobol_indices``) or ``seed`` (the ``scipy.stats.qmc`` engines). Both use a
``numpy.random.Generator`` as given, so the numbers are the same whichever keyword the installed scipy has.
"""

from __future__ import annotations

import inspect
from collections.abc import Callable
from typing import Any

LEGACY_GENERATOR_KEYWORDS = ("random_state", "seed")


def generator_keyword(function: Callable[..., Any]) -> str:
    """The keyword ``function`` (a scipy function or class) takes its random generator by."""
    parameters = inspect.signature(function).parameters
    if "rng" in parameters:
        return "rng"
    for name in LEGACY_GENERATOR_KEYWORDS:
        if name in parameters:
            return name
    raise TypeError(f"{getattr(function, '__qualname__', function)!r} takes no random generator keyword")
