"""Noise plans: the outer orthogonal array that deviates each toleranced parameter from nominal.

Each noise factor (one per toleranced parameter) gets one column of the outer array. Two-level noise (the
paper) sets the parameter to nominal - t (level 1 in the printed arrays, 0-based level 0) or nominal + t;
three-level noise uses -t, 0, +t. The plan stores the unit-free *multipliers* (runs, F) in {-1, +1} or
{-1, 0, +1}; a run's deviation of factor f is ``multiplier * tolerance_f``.

Choosing the array automatically takes the smallest catalogue array with only two-level (or three-level)
columns, strength >= 2 and enough columns; the columns are then picked greedily (first column first) so that
the chosen sub-array has the highest strength reachable (capped at 4 for two-level, 3 for three-level arrays).
For the paper's two cases this gives exactly the printed choices: L8 columns 1, 2, 4, 7 (4 factors) and L16
columns 1, 2, 4, 8, 15 (5 factors, a resolution-V half fraction); both are also available explicitly as
:data:`PAPER_PLANAR_NOISE` and :data:`PAPER_RHINO_NOISE`.

Public names
------------
``NoisePlan`` (frozen): ``array`` (OrthogonalArray), ``columns`` (0-based), ``levels`` (2 or 3),
``multipliers`` (runs, F); properties ``runs``, ``factors``, ``one_based_columns``.
``noise_plan(factors, *, array=None, columns=None, levels=2) -> NoisePlan`` (``factors`` is a count);
``NOISE_LEVELS = (2, 3)``.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from robotol.design.arrays import OrthogonalArray, parse_name
from robotol.design.catalogue import catalogue_names, get_array
from robotol.design.validation import column_indices
from robotol.display import Displayed, frame_from_columns
from robotol.errors import DesignError, UnknownNameError

NOISE_LEVELS: tuple[int, ...] = (2, 3)
_STRENGTH_CAP = {2: 4, 3: 3}
_MULTIPLIERS = {2: np.array([-1.0, 1.0]), 3: np.array([-1.0, 0.0, 1.0])}


@dataclass(frozen=True, repr=False)
class NoisePlan(Displayed):
    """The outer (noise) array of a crossed experiment.

    Attributes
    ----------
    array : OrthogonalArray
        The catalogue array the runs come from.
    columns : tuple of int
        0-based column of ``array`` for each noise factor, in factor order.
    levels : int
        2 (nominal -+ t) or 3 (-t, 0, +t).
    multipliers : ndarray (runs, factors)
        -1, 0 or +1: the deviation of factor f in run r is ``multipliers[r, f] * tolerance_f``. Read-only.
    """

    array: OrthogonalArray
    columns: tuple[int, ...]
    levels: int
    multipliers: np.ndarray

    @property
    def runs(self) -> int:
        """Number of outer runs."""
        return int(self.multipliers.shape[0])

    def _summary_lines(self) -> list[str]:
        columns = ", ".join(str(column + 1) for column in self.columns)
        return [
            f"NoisePlan: {self.array.name}, {self.runs} runs of {self.factors} noise factors, {self.levels} levels",
            f"  columns {columns} (1-based); .multipliers (runs x factors) of -1, 0, +1",
        ]

    def to_frame(self) -> Any:
        """One row per run: ``run`` (1-based), ``factor1`` ... ``factorF`` (the multiplier -1, 0 or +1 of each
        factor's tolerance)."""
        columns: dict[str, Any] = {"run": np.arange(1, self.runs + 1)}
        for factor in range(self.factors):
            columns[f"factor{factor + 1}"] = self.multipliers[:, factor]
        return frame_from_columns("NoisePlan.to_frame", columns, {})

    @property
    def factors(self) -> int:
        """Number of noise factors (columns used)."""
        return int(self.multipliers.shape[1])

    @property
    def one_based_columns(self) -> tuple[int, ...]:
        """The columns as printed (1-based)."""
        return tuple(column + 1 for column in self.columns)


def _balanced(table: np.ndarray, levels: int, columns: Sequence[int]) -> bool:
    """True if every level combination of ``columns`` occurs equally often (a full factorial, replicated)."""
    sub = table[:, list(columns)]
    codes = np.zeros(sub.shape[0], dtype=np.int64)
    for index in range(sub.shape[1]):
        codes = codes * levels + sub[:, index]
    cells = levels ** sub.shape[1]
    if sub.shape[0] % cells:
        return False
    counts = np.bincount(codes, minlength=cells)
    return bool(np.all(counts == sub.shape[0] // cells))


def _keeps_strength(table: np.ndarray, levels: int, chosen: list[int], candidate: int, strength: int) -> bool:
    size = min(strength - 1, len(chosen))
    return all(_balanced(table, levels, (*subset, candidate)) for subset in itertools.combinations(chosen, size))


def _greedy_columns(table: np.ndarray, levels: int, allowed: list[int], count: int) -> tuple[int, ...]:
    # Strength only falls as columns are added, so the target is lowered once and for all when no column keeps it.
    chosen: list[int] = []
    target = _STRENGTH_CAP[levels]
    while len(chosen) < count:
        remaining = [column for column in allowed if column not in chosen]
        pick = None
        while pick is None:
            for column in remaining:
                if target <= 1 or _keeps_strength(table, levels, chosen, column, target):
                    pick = column
                    break
            else:
                target -= 1
        chosen.append(pick)
    return tuple(chosen)


def _columns_with_levels(array: OrthogonalArray, levels: int) -> list[int]:
    return [index for index, value in enumerate(array.levels) if value == levels]


def _automatic_array(factors: int, levels: int) -> OrthogonalArray:
    fitting = []
    for name in catalogue_names():
        runs, column_levels = parse_name(name)
        if len(column_levels) >= factors and all(value == levels for value in column_levels):
            fitting.append((runs, len(column_levels), name))
    # Built in order of size, so only the arrays up to the chosen one are ever constructed.
    for _, _, name in sorted(fitting):
        array = get_array(name)
        if array.strength() >= 2:
            return array
    raise DesignError(
        f"no {levels}-level catalogue array has {factors} columns of strength >= 2; "
        f"give the outer array explicitly (catalogue: {', '.join(catalogue_names())})"
    )


def _plan(array: OrthogonalArray, columns: tuple[int, ...], levels: int) -> NoisePlan:
    multipliers = _MULTIPLIERS[levels][np.asarray(array.table)[:, list(columns)]]
    multipliers.flags.writeable = False
    return NoisePlan(array=array, columns=columns, levels=levels, multipliers=multipliers)


def noise_plan(
    factors: int,
    *,
    array: str | OrthogonalArray | None = None,
    columns: Sequence[int] | None = None,
    levels: int = 2,
) -> NoisePlan:
    """Build the noise plan for ``factors`` noise factors.

    Parameters
    ----------
    factors : int
        Number of noise factors (toleranced parameters), >= 1.
    array : str or OrthogonalArray, optional
        The outer array (a catalogue name such as ``"L8"`` or an array). Default: the smallest catalogue array
        with only ``levels``-level columns, strength >= 2 and at least ``factors`` columns.
    columns : sequence of int, optional
        0-based columns of ``array``, one per factor. Default: chosen greedily for the highest strength.
    levels : {2, 3}
        Two-level (-t, +t) or three-level (-t, 0, +t) noise.

    Raises
    ------
    DesignError
        Bad factor count, wrong number of columns, a column out of range, repeated, or with the wrong number of
        levels; no catalogue array fits.
    UnknownNameError
        Unknown array name or levels value.
    """
    if levels not in NOISE_LEVELS:
        raise UnknownNameError(f"unknown noise levels {levels!r}; valid: 2, 3")
    if not isinstance(factors, int | np.integer) or factors < 1:
        raise DesignError(f"the number of noise factors must be a positive integer; got {factors!r}")
    factors = int(factors)
    if array is None:
        if columns is not None:
            raise DesignError("noise columns were given without an outer array; give the array too")
        chosen_array = _automatic_array(factors, levels)
    else:
        chosen_array = get_array(array) if isinstance(array, str) else array
    allowed = _columns_with_levels(chosen_array, levels)
    table = np.asarray(chosen_array.table)
    if columns is None:
        if len(allowed) < factors:
            raise DesignError(
                f"outer array {chosen_array.name} has {len(allowed)} {levels}-level columns; {factors} noise factors"
                " need more"
            )
        chosen_columns = _greedy_columns(table, levels, allowed, factors)
    else:
        chosen_columns = column_indices(columns, what="noise columns")
        if len(chosen_columns) != factors:
            raise DesignError(
                f"{len(chosen_columns)} noise columns {list(chosen_columns)} given for {factors} noise factors"
            )
        if len(set(chosen_columns)) != factors:
            raise DesignError(f"noise columns must be distinct; got {list(chosen_columns)}")
        for column in chosen_columns:
            if column not in allowed:
                raise DesignError(
                    f"column {column} (0-based) of {chosen_array.name} is not a {levels}-level column; valid: {allowed}"
                )
    return _plan(chosen_array, chosen_columns, levels)
