"""Inner designs: which combinations of candidate tolerances (the cases) the experiment studies.

The inner array holds the control factors (the tolerance levels). Either the full factorial of all factor levels
in the paper's order (first factor slowest, tight level first: the paper's case numbering), or an orthogonal
array from the catalogue with a column assignment (one column per factor, the column's level count matching
the factor's number of candidate tolerances).

Public names
------------
``InnerDesign`` (frozen): ``factors``, ``array``, ``columns`` (0-based), ``levels`` (cases, F) 0-based level
indices, ``tolerances`` (cases, F) internal units; properties ``cases``, ``parameters``, ``factor_names``,
``one_based_columns``. An ``InnerDesign`` is accepted wherever :class:`robotol.design.factors.ToleranceCases` is.
``inner_design(factors, *, array=None, columns=None) -> InnerDesign`` (``array=None``: full factorial);
``full_factorial_design(factors)``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from robotol.design.arrays import OrthogonalArray
from robotol.design.catalogue import get_array
from robotol.design.factorial import full_factorial
from robotol.design.factors import ToleranceFactor
from robotol.design.validation import column_indices
from robotol.display import Displayed, frame_from_columns
from robotol.errors import DesignError


@dataclass(frozen=True, repr=False)
class InnerDesign(Displayed):
    """The inner (control) design: one row per tolerance case.

    Attributes
    ----------
    factors : tuple of ToleranceFactor
        The F control factors, distinct parameters.
    array : OrthogonalArray
        The array the cases come from (a full factorial or a catalogue array).
    columns : tuple of int
        0-based column of ``array`` for each factor.
    levels : ndarray (cases, F) int
        0-based level of each factor in each case (level 0 = the factor's first tolerance). Read-only.
    tolerances : ndarray (cases, F) float
        The tolerance of each factor in each case, internal units (radians / length unit). Read-only.
    """

    factors: tuple[ToleranceFactor, ...]
    array: OrthogonalArray
    columns: tuple[int, ...]
    levels: np.ndarray
    tolerances: np.ndarray

    @property
    def cases(self) -> int:
        """Number of inner cases (rows)."""
        return int(self.levels.shape[0])

    @property
    def parameters(self) -> tuple[str, ...]:
        """The toleranced parameter names, in factor order."""
        return tuple(factor.parameter for factor in self.factors)

    @property
    def factor_names(self) -> tuple[str, ...]:
        """The factors' display names."""
        return tuple(factor.name for factor in self.factors)

    @property
    def one_based_columns(self) -> tuple[int, ...]:
        """The column assignment as printed (1-based)."""
        return tuple(column + 1 for column in self.columns)

    def _summary_lines(self) -> list[str]:
        lines = [f"InnerDesign: {self.array.name}, {self.cases} cases of {len(self.factors)} factors"]
        for factor, column in zip(self.factors, self.one_based_columns, strict=True):
            values = ", ".join(f"{value:.4g}" for value in factor.tolerances)
            unit = "rad" if factor.is_angle else "length unit"
            lines.append(f"  {factor.name} ({factor.parameter}) column {column}: {values} {unit}")
        return lines

    def to_frame(self) -> Any:
        """One row per case: ``case`` (1-based), then one column per factor, named by its display name (by its
        parameter when that name is ``case`` or another factor's too): the case's tolerance (radians for angles,
        the length unit)."""
        columns: dict[str, Any] = {"case": np.arange(1, self.cases + 1)}
        units: dict[str, str] = {}
        names = [factor.name for factor in self.factors]
        for index, factor in enumerate(self.factors):
            # Parameters are distinct (checked when the design is built); display names need not be.
            column = factor.name if factor.name != "case" and names.count(factor.name) == 1 else factor.parameter
            columns[column] = self.tolerances[:, index]
            if factor.is_angle:
                units[column] = "rad"
        return frame_from_columns("InnerDesign.to_frame", columns, units)


def _check_factors(factors: Sequence[ToleranceFactor]) -> tuple[ToleranceFactor, ...]:
    factors = tuple(factors)
    if not factors:
        raise DesignError("an inner design needs at least one tolerance factor")
    for factor in factors:
        if not isinstance(factor, ToleranceFactor):
            raise DesignError(f"inner design factors must be ToleranceFactor objects; got {factor!r}")
    parameters = [factor.parameter for factor in factors]
    if len(set(parameters)) != len(parameters):
        raise DesignError(f"each parameter can be a factor only once; got {parameters}")
    return factors


def _build(factors: tuple[ToleranceFactor, ...], array: OrthogonalArray, columns: tuple[int, ...]) -> InnerDesign:
    levels = np.array(np.asarray(array.table)[:, list(columns)], dtype=np.intp)
    tolerances = np.column_stack(
        [np.asarray(factor.tolerances)[levels[:, index]] for index, factor in enumerate(factors)]
    )
    levels.flags.writeable = False
    tolerances.flags.writeable = False
    return InnerDesign(factors=factors, array=array, columns=columns, levels=levels, tolerances=tolerances)


def full_factorial_design(factors: Sequence[ToleranceFactor]) -> InnerDesign:
    """All combinations of the factors' tolerances, first factor slowest, level 0 first (the paper's order)."""
    factors = _check_factors(factors)
    array = full_factorial([factor.levels for factor in factors])
    return _build(factors, array, tuple(range(len(factors))))


def inner_design(
    factors: Sequence[ToleranceFactor],
    *,
    array: str | OrthogonalArray | None = None,
    columns: Sequence[int] | None = None,
) -> InnerDesign:
    """Build the inner design.

    Parameters
    ----------
    factors : sequence of ToleranceFactor, length F
    array : str or OrthogonalArray, optional
        ``None`` (default) for the full factorial in the paper's order; otherwise a catalogue name (``"L8"``)
        or an array.
    columns : sequence of int, optional
        0-based column for each factor (default: the first columns whose level counts fit, in order).

    Raises
    ------
    DesignError
        Wrong number of columns, repeated or out-of-range columns, or a column whose level count differs from the
        factor's number of tolerances.
    """
    factors = _check_factors(factors)
    if array is None:
        if columns is not None:
            raise DesignError("inner columns were given without an array; give the array too")
        return full_factorial_design(factors)
    chosen = get_array(array) if isinstance(array, str) else array
    if columns is None:
        free = list(range(chosen.columns))
        matched: list[int] = []
        for factor in factors:
            match = next((column for column in free if chosen.levels[column] == factor.levels), None)
            if match is None:
                raise DesignError(
                    f"array {chosen.name} has no free {factor.levels}-level column for factor {factor.name!r}"
                )
            matched.append(match)
            free.remove(match)
        return _build(factors, chosen, tuple(matched))
    picked = column_indices(columns, what="inner columns")
    if len(picked) != len(factors):
        raise DesignError(f"{len(picked)} inner columns {list(picked)} given for {len(factors)} factors")
    if len(set(picked)) != len(picked):
        raise DesignError(f"inner columns must be distinct; got {list(picked)}")
    for factor, column in zip(factors, picked, strict=True):
        if not 0 <= column < chosen.columns:
            raise DesignError(f"column {column} (0-based) is outside {chosen.name}: valid 0..{chosen.columns - 1}")
        if chosen.levels[column] != factor.levels:
            raise DesignError(
                f"column {column} (0-based) of {chosen.name} has {chosen.levels[column]} levels but factor "
                f"{factor.name!r} has {factor.levels} tolerances"
            )
    return _build(factors, chosen, picked)
