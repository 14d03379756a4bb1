"""Response tables: the mean S/N (and mean response) at each level of each factor, the delta and the rank.

Public names: ``FactorResponse``, ``ResponseTable``, ``response_table``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from robotol.analysis._design import checked_factor_names, level_counts, level_table_array, run_values
from robotol.analysis.roundoff import snap_ties
from robotol.errors import DesignError, UnknownNameError


@dataclass(frozen=True)
class FactorResponse:
    """One factor's line of a response table.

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


@dataclass(frozen=True)
class ResponseTable:
    """Response table of a design: one ``FactorResponse`` per factor, in factor order.

    Attributes
    ----------
    factors : the factor lines
    grand_mean_sn : mean S/N over all runs
    grand_mean_response : mean response over all runs and replicates (NaN without responses)
    """

    factors: tuple[FactorResponse, ...]
    grand_mean_sn: float
    grand_mean_response: float

    def factor(self, name: str) -> FactorResponse:
        """The line of factor ``name``; raises ``UnknownNameError`` listing the factors otherwise."""
        for item in self.factors:
            if item.factor == name:
                return item
        raise UnknownNameError(f"no factor {name!r}; factors: {', '.join(item.factor for item in self.factors)}")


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
    lines = []
    for column, name in enumerate(names):
        response_means = None if run_means is None else _level_means(table, counts, column, run_means)
        lines.append(
            FactorResponse(
                factor=name,
                sn_means=sn_means[column],
                response_means=response_means,
                delta=float(deltas[column]),
                response_delta=float("nan") if response_means is None else float(np.ptp(response_means)),
                rank=int(ranks[column]),
                best_level=int(np.argmax(sn_means[column])),
            )
        )
    return ResponseTable(
        factors=tuple(lines),
        grand_mean_sn=float(sn_values.mean()),
        grand_mean_response=float("nan") if run_means is None else float(run_means.mean()),
    )
