"""Strict JSON for every file and every ``--format json`` output robotol writes: one encoder, one number policy.

Strict JSON (RFC 8259) has no NaN and no infinity, and robotol's numbers have both (a pooled ANOVA row has no F,
an F ratio over an error of exactly zero is infinite, a tolerance with no first-order effect may widen without
limit). The policy, the same in results.json, iso9283.json, the paper's results.json and ``--format json``:

- NaN (a value that does not exist) is written ``null``;
- +infinity and -infinity are written as the strings ``"inf"`` and ``"-inf"``, so they stay exact and are never
  confused with a missing value;
- every other float is written at full precision (``repr``), numpy scalars and arrays as Python numbers and lists,
  tuples as lists, mapping keys as strings, enumerations by their value.

:func:`json_float` reads a number written under this policy back (``null`` -> NaN, ``"inf"`` -> inf).

A base module: it imports nothing heavy (numpy values are recognised only when numpy is already loaded), so a
command's ``--help`` and its one-line errors stay fast.

Public names: ``json_value``, ``json_key``, ``json_text``, ``json_float``, ``json_floats``.
"""

from __future__ import annotations

import enum
import json
import math
import sys
from collections.abc import Mapping
from typing import Any

_INFINITIES = {"inf": math.inf, "-inf": -math.inf}


def _number(value: float) -> float | str | None:
    value = float(value)
    if math.isnan(value):
        return None
    return value if math.isfinite(value) else ("inf" if value > 0 else "-inf")


def json_key(key: Any) -> str:
    """A mapping key as a string, the way ``json.dumps`` writes a non-string key (``true``, ``null``, ``1``)."""
    if isinstance(key, str):
        return key
    if isinstance(key, bool) or key is None:
        return json.dumps(key)
    return str(key)


def json_value(value: Any) -> Any:
    """``value`` as strict-JSON data under the module's policy (NaN -> ``null``, +-inf -> ``"inf"``/``"-inf"``).

    Takes None, bools, ints, floats, strings, numpy scalars and arrays, enumerations, and lists, tuples and
    mappings of these; anything else raises ``TypeError`` (a result type encodes itself to such data first).
    """
    if value is None or isinstance(value, bool | str):
        return value
    if isinstance(value, float):
        return _number(value)
    if isinstance(value, int):
        return value
    numpy = sys.modules.get("numpy")
    if numpy is not None and isinstance(value, numpy.ndarray | numpy.generic):
        return json_value(value.tolist())
    if isinstance(value, enum.Enum):
        return json_value(value.value)
    if isinstance(value, list | tuple):
        return [json_value(item) for item in value]
    if isinstance(value, Mapping):
        return {json_key(key): json_value(item) for key, item in value.items()}
    raise TypeError(f"{type(value).__name__} is not JSON data")


def json_text(value: Any) -> str:
    """The document robotol writes: :func:`json_value` of ``value``, indented by 2, ending with a newline."""
    return json.dumps(json_value(value), indent=2, allow_nan=False) + "\n"


def json_float(value: Any) -> float:
    """A float read back from :func:`json_value` output: ``null`` -> NaN, ``"inf"``/``"-inf"`` -> +-inf."""
    if value is None:
        return math.nan
    if isinstance(value, str) and value in _INFINITIES:
        return _INFINITIES[value]
    return float(value)


def json_floats(value: Any) -> Any:
    """Nested lists of numbers read back with :func:`json_float` at every leaf (for building float arrays)."""
    if isinstance(value, list | tuple):
        return [json_floats(item) for item in value]
    return json_float(value)
