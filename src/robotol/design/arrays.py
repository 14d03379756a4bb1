"""The orthogonal array value type: a table of 0-based levels with its Taguchi name and provenance.

An orthogonal array of strength ``t`` is a table in which every choice of ``t`` columns shows each combination of
their levels equally often. Taguchi's notation ``La(b^c ...)`` names the run count ``a`` and, in column order, the
level count ``b`` of each group of ``c`` consecutive columns, e.g. ``L18(2^1 3^7)``.
"""

from __future__ import annotations

import itertools
import re
import typing
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from robotol.design.validation import column_indices, whole_number
from robotol.errors import DesignError

_NAME_PATTERN = re.compile(r"^L(\d+)\((\d+\^\d+(?: \d+\^\d+)*)\)$")


def format_name(runs: int, levels: Sequence[int]) -> str:
    """Taguchi notation for ``runs`` rows and the given per-column level counts, e.g. ``L18(2^1 3^7)``.

    Consecutive columns with the same level count form one group, in column order.
    """
    groups = [f"{level}^{len(list(run))}" for level, run in itertools.groupby(int(value) for value in levels)]
    return f"L{int(runs)}({' '.join(groups)})"


def parse_name(name: str) -> tuple[int, tuple[int, ...]]:
    """Run count and per-column level counts of a full Taguchi name such as ``L36(2^3 3^13)``.

    Raises
    ------
    DesignError
        If ``name`` is not in the notation ``La(b^c ...)``.
    """
    match = _NAME_PATTERN.match(name.strip())
    if match is None:
        raise DesignError(f"array name {name!r} is not in Taguchi notation La(b^c ...), e.g. 'L18(2^1 3^7)'")
    levels: list[int] = []
    for group in match.group(2).split():
        level, count = (int(part) for part in group.split("^"))
        levels.extend([level] * count)
    return int(match.group(1)), tuple(levels)


@dataclass(frozen=True, eq=False)
class OrthogonalArray:
    """A design table with its name, level counts and provenance.

    Attributes
    ----------
    name : str
        Full Taguchi notation, e.g. ``"L8(2^7)"``; it must agree with ``table`` and ``levels``.
    table : numpy.ndarray
        Shape (runs, columns), integer, 0-based levels (column ``k`` holds ``0 .. levels[k] - 1``); read-only.
    levels : tuple of int
        Level count of each column.
    provenance : str
        Where the table comes from (construction or published source).
    """

    name: str
    table: np.ndarray = field(repr=False)
    levels: tuple[int, ...]
    provenance: str = ""

    def __post_init__(self) -> None:
        table = np.array(self.table, dtype=np.int64, copy=True)
        if table.ndim != 2 or table.shape[0] < 1 or table.shape[1] < 1:
            raise DesignError(f"array {self.name!r}: table must be 2-D (runs, columns), got shape {table.shape}")
        counts = tuple(whole_number(level) for level in self.levels)
        if None in counts:
            raise DesignError(f"array {self.name!r}: level counts must be whole numbers, got {list(self.levels)}")
        levels = typing.cast(tuple[int, ...], counts)
        if len(levels) != table.shape[1]:
            raise DesignError(f"array {self.name!r}: {len(levels)} level counts for {table.shape[1]} columns")
        if any(level < 2 for level in levels):
            raise DesignError(f"array {self.name!r}: every column needs at least 2 levels, got {levels}")
        runs, expected_levels = parse_name(self.name)
        if runs != table.shape[0] or expected_levels != levels:
            raise DesignError(
                f"array name {self.name!r} does not match its table: {table.shape[0]} runs with levels "
                f"{format_name(table.shape[0], levels)}"
            )
        upper = np.asarray(levels)
        if np.any(table < 0) or np.any(table >= upper):
            raise DesignError(f"array {self.name!r}: a cell lies outside 0 .. levels - 1 of its column")
        for column, level in enumerate(levels):
            if np.unique(table[:, column]).size != level:
                raise DesignError(f"array {self.name!r}: column {column + 1} does not use all of its {level} levels")
        table.flags.writeable = False
        object.__setattr__(self, "table", table)
        object.__setattr__(self, "levels", levels)

    @property
    def runs(self) -> int:
        """Number of rows (runs)."""
        return int(self.table.shape[0])

    @property
    def columns(self) -> int:
        """Number of columns."""
        return int(self.table.shape[1])

    def one_based(self) -> np.ndarray:
        """The table with 1-based levels, as published tables print it; shape (runs, columns)."""
        return self.table + 1

    def is_balanced(self, columns: Sequence[int]) -> bool:
        """Whether the given 0-based columns show every combination of their levels equally often."""
        columns = column_indices(columns)
        radices = [self.levels[column] for column in columns]
        cells = int(np.prod(radices)) if radices else 1
        if self.runs % cells:
            return False
        code = np.zeros(self.runs, dtype=np.int64)
        for column, radix in zip(columns, radices, strict=True):
            code = code * radix + self.table[:, column]
        counts = np.bincount(code, minlength=cells)
        return bool(np.all(counts == self.runs // cells))

    def strength(self) -> int:
        """The largest ``t`` such that every ``t`` columns are balanced (0 if some column is unbalanced)."""
        strength = 0
        for size in range(1, self.columns + 1):
            if not all(self.is_balanced(subset) for subset in itertools.combinations(range(self.columns), size)):
                break
            strength = size
        return strength

    def select_columns(self, columns: Sequence[int]) -> OrthogonalArray:
        """A new array made of the given 0-based columns, in the order given (e.g. an outer noise array)."""
        columns = column_indices(columns)
        bad = [column for column in columns if not 0 <= column < self.columns]
        if bad or not columns:
            raise DesignError(f"columns {bad or list(columns)} not in 0 .. {self.columns - 1} of {self.name}")
        levels = tuple(self.levels[column] for column in columns)
        listed = ", ".join(str(column + 1) for column in columns)
        return OrthogonalArray(
            name=format_name(self.runs, levels),
            table=self.table[:, list(columns)],
            levels=levels,
            provenance=f"columns {listed} (1-based) of {self.name}; {self.provenance}",
        )

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, OrthogonalArray):
            return NotImplemented
        return self.name == other.name and self.levels == other.levels and np.array_equal(self.table, other.table)

    def __hash__(self) -> int:
        return hash((self.name, self.levels, self.table.tobytes()))
