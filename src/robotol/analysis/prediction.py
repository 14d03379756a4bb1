"""Prediction of the S/N at chosen levels by the additive model of chosen effects, with the observed value beside it.

The prediction is ``grand mean + sum of the effects of the chosen terms at those levels``; a term's effect at a
level combination is its cell-mean deviation with the lower-order terms removed (inclusion-exclusion), so for main
effects only it is ``grand + sum_f (mean at level_f - grand)``. Where the design contains runs at exactly those
levels, their mean value is the observed (confirmation) value; otherwise it is NaN.

Public names: ``Prediction``, ``predict``.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from robotol.analysis._design import checked_factor_names, level_counts, level_table_array, run_values
from robotol.analysis.terms import Term, parse_term, term_name
from robotol.display import Displayed, frame_from_columns, freeze_arrays
from robotol.errors import DesignError


@dataclass(frozen=True, repr=False)
class Prediction(Displayed):
    """Predicted and observed values at ``m`` level settings.

    Attributes
    ----------
    settings : 0-based levels of every factor at each setting, (m, factors)
    terms : names of the terms of the additive model
    predicted : additive-model prediction (m,)
    observed : mean value of the runs at exactly that setting, NaN where the design has none (m,)
    observed_runs : number of such runs (m,)
    """

    settings: np.ndarray
    terms: tuple[str, ...]
    predicted: np.ndarray
    observed: np.ndarray
    observed_runs: np.ndarray

    def __post_init__(self) -> None:
        freeze_arrays(self)

    def _summary_lines(self) -> list[str]:
        lines = [f"Prediction from {', '.join(self.terms) or 'the grand mean'} at {self.predicted.shape[0]} settings"]
        for index in range(min(self.predicted.shape[0], 5)):
            levels = ", ".join(str(int(level) + 1) for level in self.settings[index])
            observed = "none observed" if np.isnan(self.observed[index]) else f"observed {self.observed[index]:.4f}"
            lines.append(f"  levels {levels}: predicted {self.predicted[index]:.4f}, {observed}")
        return lines

    def to_frame(self) -> Any:
        """One row per setting: ``level1`` ... ``levelF`` (1-based levels), ``predicted``, ``observed`` (NaN where
        the design has no run there; the analysed quantity's unit, dB for an S/N), ``observed_runs``."""
        columns: dict[str, Any] = {}
        for factor in range(self.settings.shape[1]):
            columns[f"level{factor + 1}"] = self.settings[:, factor] + 1
        columns.update({"predicted": self.predicted, "observed": self.observed, "observed_runs": self.observed_runs})
        return frame_from_columns("Prediction.to_frame", columns, {})


def predict(
    level_table: np.ndarray,
    values: np.ndarray,
    factor_names: Sequence[str],
    terms: Sequence[Term | str | Sequence[str]],
    settings: np.ndarray,
) -> Prediction:
    """Predict ``values`` (runs,) at ``settings`` (factors,) or (m, factors) from the effects of ``terms``.

    Parameters
    ----------
    level_table : int array (runs, factors), 0-based levels
    values : array (runs,), for example the S/N per run
    factor_names : one name per factor
    terms : the (significant) terms of the model, e.g. ``AnovaResult.significant_terms()`` (or terms as a user
        writes them: ``"AxB"``, ``["A", "B"]``)
    settings : int array (factors,) or (m, factors), the 0-based levels to predict at
    """
    table = level_table_array(level_table)
    names = checked_factor_names(factor_names, table.shape[1])
    counts = np.asarray(level_counts(table))
    data = run_values(values, table.shape[0])
    if data.shape[1] != 1:
        raise DesignError(f"values of shape {np.shape(values)}: expected one value per run ({table.shape[0]},)")
    data = data[:, 0]
    points = np.atleast_2d(np.array(settings))
    if points.ndim != 2 or points.shape[1] != len(names) or not np.issubdtype(points.dtype, np.integer):
        raise DesignError(f"settings of shape {np.shape(settings)}: expected integer levels (m, {len(names)})")
    if np.any(points < 0) or np.any(points >= counts):
        raise DesignError(f"settings {points.tolist()}: levels must lie in 0 .. {(counts - 1).tolist()}")
    parsed = [parse_term(term, names) for term in terms]
    grand = float(data.mean())
    predicted = np.full(points.shape[0], grand)
    for term in parsed:
        for size in range(len(term) + 1):
            sign = -1.0 if (len(term) - size) % 2 else 1.0
            for subset in itertools.combinations(term, size):
                predicted += sign * _cell_mean_at(table, data, list(subset), points, grand)
    matches = np.all(table[np.newaxis, :, :] == points[:, np.newaxis, :], axis=2)
    observed_runs = matches.sum(axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        observed = (matches @ data) / observed_runs
    observed = np.where(observed_runs > 0, observed, np.nan)
    for array in (points, predicted, observed, observed_runs):
        array.setflags(write=False)
    return Prediction(
        settings=points,
        terms=tuple(term_name(term, names) for term in parsed),
        predicted=predicted,
        observed=observed,
        observed_runs=observed_runs,
    )


def _cell_mean_at(table: np.ndarray, data: np.ndarray, columns: list[int], points: np.ndarray, grand: float):
    if not columns:
        return np.full(points.shape[0], grand)
    matches = np.all(table[np.newaxis, :, columns] == points[:, np.newaxis, columns], axis=2)
    count = matches.sum(axis=1)
    if np.any(count == 0):
        raise DesignError(f"a level combination of columns {columns} at a setting does not occur in the design")
    return (matches @ data) / count
