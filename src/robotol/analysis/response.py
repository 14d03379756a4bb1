"""Response tables: the mean S/N (and mean response) at each level of each factor, the delta and the rank.

Public names: ``FactorResponse``, ``ResponseTable``, ``response_table``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from robotol.analysis._design import checked_factor_names, level_counts, level_table_array, run_values
from robotol.analysis.roundoff import snap_ties
from robotol.display import Displayed, frame_from_columns, readonly
from robotol.errors import DesignError, UnknownNameError


@dataclass(frozen=True)
class FactorResponse:
    """One factor's line of a response table (a view of one entry of :class:`ResponseTable`'s columns).

    Attributes
    ----------
    factor : factor name
    sn_means : mean S/N at each level, (levels,) in level order (level 0 first)
    response_means : mean response at each level (levels,), or None when no response was given
    delta : ``max(sn_means) - min(sn_means)``
    response_delta : ``max - min`` of ``response_means`` (NaN without responses)
    rank : 1 for the largest S/N delta; deltas equal to round-off (:mod:`robotol.analysis.roundoff`) share the
        smallest rank
    best_level : 0-based level with the largest mean S/N
    """

    factor: str
    sn_means: np.ndarray
    response_means: np.ndarray | None
    delta: float
    response_delta: float
    rank: int
    best_level: int


@dataclass(frozen=True, repr=False, eq=False)
class ResponseTable(Displayed):
    """Response table of a design, column-oriented: one entry per factor (in factor order) in every column.

    Attributes
    ----------
    factor_names : the factors, (F,)
    level_counts : levels of each factor, (F,)
    sn_means : read-only (F, L) mean S/N (dB) at each level, level 0 first; NaN past a factor's own level count
        (``L`` is the largest level count)
    response_means : read-only (F, L) mean response at each level like ``sn_means``, or None without responses
    delta : read-only (F,) ``max - min`` of each factor's S/N means (dB)
    response_delta : read-only (F,) ``max - min`` of the response means (NaN without responses)
    rank : read-only int (F,): 1 for the largest S/N delta; deltas equal to round-off
        (:mod:`robotol.analysis.roundoff`) share the smallest rank
    best_level : read-only int (F,): 0-based level with the largest mean S/N
    grand_mean_sn : mean S/N over all runs
    grand_mean_response : mean response over all runs and replicates (NaN without responses)

    ``factors`` and ``factor(name)`` give a factor's line as a :class:`FactorResponse`. Column schema of
    ``to_frame()``: docs/analysis.md.
    """

    factor_names: tuple[str, ...]
    level_counts: tuple[int, ...]
    sn_means: np.ndarray
    response_means: np.ndarray | None
    delta: np.ndarray
    response_delta: np.ndarray
    rank: np.ndarray
    best_level: np.ndarray
    grand_mean_sn: float
    grand_mean_response: float

    def _line(self, index: int) -> FactorResponse:
        count = self.level_counts[index]
        return FactorResponse(
            factor=self.factor_names[index],
            sn_means=readonly(self.sn_means[index, :count]),
            response_means=None if self.response_means is None else readonly(self.response_means[index, :count]),
            delta=float(self.delta[index]),
            response_delta=float(self.response_delta[index]),
            rank=int(self.rank[index]),
            best_level=int(self.best_level[index]),
        )

    @property
    def factors(self) -> tuple[FactorResponse, ...]:
        """Every factor's line, in factor order."""
        return tuple(self._line(index) for index in range(len(self.factor_names)))

    def factor(self, name: str) -> FactorResponse:
        """The line of factor ``name``; raises ``UnknownNameError`` listing the factors otherwise."""
        if name not in self.factor_names:
            raise UnknownNameError(f"no factor {name!r}; factors: {', '.join(self.factor_names)}")
        return self._line(self.factor_names.index(name))

    def _summary_lines(self) -> list[str]:
        levels = max(self.level_counts)
        lines = [
            f"ResponseTable: {len(self.factor_names)} factors, grand mean S/N {self.grand_mean_sn:.4f} dB",
            f"  {'factor':<14}"
            + "".join(f" {f'level {level + 1}':>10}" for level in range(levels))
            + f" {'delta':>9} {'rank':>4} {'best':>4}",
        ]
        for index, name in enumerate(self.factor_names):
            means = "".join(
                f" {value:>10.4f}" if np.isfinite(value) else f" {'':>10}" for value in self.sn_means[index]
            )
            lines.append(
                f"  {name[:14]:<14}{means} {self.delta[index]:>9.4f} {int(self.rank[index]):>4} "
                f"{int(self.best_level[index]) + 1:>4}"
            )
        return lines

    def to_frame(self) -> Any:
        """One row per factor: ``factor``, ``levels``, ``sn_level_1`` .. ``sn_level_L`` (dB), ``delta`` (dB),
        ``rank``, ``best_level`` (0-based), and with responses ``response_level_1`` .. and ``response_delta``."""
        columns: dict[str, Any] = {"factor": list(self.factor_names), "levels": list(self.level_counts)}
        units = {}
        for level in range(self.sn_means.shape[1]):
            columns[f"sn_level_{level + 1}"] = self.sn_means[:, level]
            units[f"sn_level_{level + 1}"] = "dB"
        columns["delta"] = self.delta
        units["delta"] = "dB"
        columns["rank"] = self.rank
        columns["best_level"] = self.best_level
        if self.response_means is not None:
            for level in range(self.response_means.shape[1]):
                columns[f"response_level_{level + 1}"] = self.response_means[:, level]
            columns["response_delta"] = self.response_delta
        return frame_from_columns("ResponseTable.to_frame", columns, units)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready data: ``factors`` (one mapping per factor, :class:`FactorResponse`'s fields) and the means."""
        lines = []
        for line in self.factors:
            lines.append(
                {
                    "factor": line.factor,
                    "sn_means": line.sn_means.tolist(),
                    "response_means": None if line.response_means is None else line.response_means.tolist(),
                    "delta": line.delta,
                    "response_delta": line.response_delta,
                    "rank": line.rank,
                    "best_level": line.best_level,
                }
            )
        return {"factors": lines, "grand_mean_sn": self.grand_mean_sn, "grand_mean_response": self.grand_mean_response}

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> ResponseTable:
        """Read :meth:`to_dict` data back (also its strict-JSON form, ``null`` for NaN)."""
        lines = data["factors"]
        has_response = bool(lines) and lines[0]["response_means"] is not None
        return _table(
            [str(line["factor"]) for line in lines],
            [[_number(value) for value in line["sn_means"]] for line in lines],
            [[_number(value) for value in line["response_means"]] for line in lines] if has_response else None,
            [int(line["rank"]) for line in lines],
            [int(line["best_level"]) for line in lines],
            _number(data["grand_mean_sn"]),
            _number(data["grand_mean_response"]),
        )


def _number(value: Any) -> float:
    return math.nan if value is None else float(value)


def _padded(rows: Sequence[Sequence[float] | np.ndarray], width: int) -> np.ndarray:
    array = np.full((len(rows), width), np.nan)
    for index, row in enumerate(rows):
        array[index, : len(row)] = row
    return readonly(array)


def _table(
    names: Sequence[str],
    sn_means: Sequence[Sequence[float] | np.ndarray],
    response_means: Sequence[Sequence[float] | np.ndarray] | None,
    ranks: Sequence[int],
    best_levels: Sequence[int],
    grand_mean_sn: float,
    grand_mean_response: float,
) -> ResponseTable:
    counts = tuple(len(row) for row in sn_means)
    width = max(counts)
    return ResponseTable(
        factor_names=tuple(names),
        level_counts=counts,
        sn_means=_padded(sn_means, width),
        response_means=None if response_means is None else _padded(response_means, width),
        delta=readonly([np.ptp(row) for row in sn_means]),
        response_delta=readonly(
            [math.nan] * len(names) if response_means is None else [np.ptp(row) for row in response_means]
        ),
        rank=readonly(ranks, dtype=np.int64),
        best_level=readonly(best_levels, dtype=np.int64),
        grand_mean_sn=float(grand_mean_sn),
        grand_mean_response=float(grand_mean_response),
    )


def _level_means(table: np.ndarray, counts: Sequence[int], column: int, values: np.ndarray) -> np.ndarray:
    sums = np.bincount(table[:, column], weights=values, minlength=counts[column])
    occurrences = np.bincount(table[:, column], minlength=counts[column])
    means = sums / occurrences
    means.setflags(write=False)
    return means


def descending_ranks(values: np.ndarray) -> np.ndarray:
    """Rank 1 for the largest of ``values`` (F,), ties sharing the best rank (``scipy.stats.rankdata``'s "min")."""
    values = np.asarray(values, dtype=float)
    return 1 + np.sum(values[np.newaxis, :] > values[:, np.newaxis], axis=1)


def response_table(
    level_table: np.ndarray,
    sn: np.ndarray,
    factor_names: Sequence[str],
    response: np.ndarray | None = None,
) -> ResponseTable:
    """Level means, deltas and ranks of the S/N (and of the mean response) for every factor.

    Parameters
    ----------
    level_table : int array (runs, factors), 0-based levels
    sn : array (runs,), the S/N of each run
    factor_names : one name per factor
    response : array (runs,) or (runs, replicates), optional; the raw responses (their run means are averaged)
    """
    table = level_table_array(level_table)
    names = checked_factor_names(factor_names, table.shape[1])
    counts = level_counts(table)
    sn_values = run_values(sn, table.shape[0], "S/N")
    if sn_values.shape[1] != 1:
        raise DesignError(f"S/N of shape {np.shape(sn)}: expected one value per run ({table.shape[0]},)")
    sn_values = sn_values[:, 0]
    run_means = None if response is None else run_values(response, table.shape[0], "response").mean(axis=1)
    sn_means = [_level_means(table, counts, column, sn_values) for column in range(len(names))]
    deltas = np.array([np.ptp(means) for means in sn_means])
    # Deltas equal to round-off (symmetric factors differ by 1e-14 dB) tie rather than rank in an arbitrary order.
    ranks = descending_ranks(snap_ties(deltas))
    response_means = (
        None if run_means is None else [_level_means(table, counts, column, run_means) for column in range(len(names))]
    )
    return _table(
        names,
        sn_means,
        response_means,
        ranks.tolist(),
        [int(np.argmax(means)) for means in sn_means],
        float(sn_values.mean()),
        float("nan") if run_means is None else float(run_means.mean()),
    )
