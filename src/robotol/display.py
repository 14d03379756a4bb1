"""How result objects show themselves in a notebook: a short text summary, an HTML view and a pandas frame.

A result class inherits :class:`Displayed`, is declared ``@dataclass(frozen=True, repr=False)`` (so the dataclass
does not write its own ``__repr__``) and implements two methods:

- ``_summary_lines()``: a title line and a few lines of the numbers that matter (``repr`` shows at most
  :data:`MAX_REPR_LINES` of them);
- ``to_frame()``: a pandas DataFrame with plain column names; the unit of each column that has one is in
  ``frame.attrs["units"]`` (built with :func:`frame_from_columns`).

A result that takes arrays from its caller calls :func:`freeze_arrays` in ``__post_init__`` so that every array it
holds is read-only (``result.sn[0, 0] = 1`` raises ``ValueError``).

pandas is optional: :func:`require_pandas` gives a one-line error naming the install command when it is missing.
"""

from __future__ import annotations

import dataclasses
import html
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from robotol.errors import RobotolError

MAX_REPR_LINES = 20
"""The most lines ``repr()`` of a result shows."""


def require_pandas(what: str) -> Any:
    """The pandas module; raises :class:`RobotolError` naming ``what`` needs it when pandas is not installed."""
    try:
        import pandas
    except ImportError:
        raise RobotolError(
            f"{what} needs pandas, which is not installed: python -m pip install pandas "
            "(or, from a robotol clone, python -m pip install '.[pandas]')"
        ) from None
    return pandas


def frame_from_columns(what: str, columns: Mapping[str, Sequence[Any] | np.ndarray], units: Mapping[str, str]) -> Any:
    """A DataFrame of ``columns`` (name -> values, all one length) with ``attrs["units"]`` = ``units``.

    Parameters
    ----------
    what : str
        The method building the frame, named in the error when pandas is missing.
    columns : mapping of str to sequence
        Column name to values, in column order.
    units : mapping of str to str
        Column name to unit, for the columns that have one (every key must be a column).
    """
    unknown = set(units) - set(columns)
    if unknown:
        raise ValueError(f"units given for columns that do not exist: {sorted(unknown)}")
    pandas = require_pandas(what)
    frame = pandas.DataFrame({name: list(values) for name, values in columns.items()})
    frame.attrs["units"] = dict(units)
    return frame


def readonly(array: Any, dtype: Any = float) -> np.ndarray:
    """A read-only copy of ``array`` as ``dtype``, for the arrays a frozen result holds."""
    result = np.array(array, dtype=dtype)
    result.setflags(write=False)
    return result


def freeze_arrays(instance: Any) -> None:
    """Make every ndarray field of the frozen dataclass ``instance`` read-only (writable ones are copied first).

    An array that is read-only already is kept as it is (no copy), so results built from read-only arrays share them.
    """
    for field in dataclasses.fields(instance):
        value = getattr(instance, field.name)
        if isinstance(value, np.ndarray) and value.flags.writeable:
            object.__setattr__(instance, field.name, readonly(value, dtype=value.dtype))


class Displayed:
    """Mixin: ``repr`` from ``_summary_lines()``, ``_repr_html_`` from the summary and, with pandas, ``to_frame()``."""

    def _summary_lines(self) -> list[str]:
        raise NotImplementedError

    def to_frame(self) -> Any:
        """The result as a pandas DataFrame (see the class's documentation for the columns)."""
        raise NotImplementedError

    def __repr__(self) -> str:
        lines = self._summary_lines()
        if len(lines) > MAX_REPR_LINES:
            lines = [*lines[: MAX_REPR_LINES - 1], f"... ({len(lines) - MAX_REPR_LINES + 1} more lines)"]
        return "\n".join(lines)

    def _repr_html_(self) -> str:
        lines = self._summary_lines()
        title, rest = (lines[0], lines[1:]) if lines else (type(self).__name__, [])
        parts = [f"<p><strong>{html.escape(title)}</strong></p>"]
        if rest:
            parts.append("<pre>" + html.escape("\n".join(rest)) + "</pre>")
        try:
            frame = self.to_frame()
        except (RobotolError, NotImplementedError):
            frame = None
        if frame is not None and hasattr(frame, "to_html"):
            parts.append(frame.to_html(max_rows=30, max_cols=20))
        return "\n".join(parts)
