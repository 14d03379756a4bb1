"""The Taguchi analysis of measured data: the level table of an array, S/N per run, response table, ANOVA, prediction.

What ``robotol analyze`` runs, as a library function: measured responses (a CSV file in the format of
:mod:`robotol.analysis.measured`, or an array) on the runs of an orthogonal array or a full factorial, analysed as a
simulated study's S/N is. Levels are 0-based in the result (the command shows them 1-based); S/N in dB.

Public names: ``MeasuredAnalysis``, ``analyze_measurements(data, *, array, factors, ...)``.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from robotol.analysis import AnovaResult, Prediction, ResponseTable, anova, parse_term, predict, response_table
from robotol.analysis.measured import Measurements, measured_sn, read_measurements
from robotol.design import full_factorial, get_array
from robotol.design.assignment import Alias
from robotol.design.resolution import describe_placement
from robotol.display import Displayed, frame_from_columns, readonly
from robotol.errors import DataFileError, DesignError
from robotol.options import MEASURED_DATA, MeasuredData, checked_choice

FULL_FACTORIAL_NAMES = ("full-factorial", "full")
"""The ``array`` names that ask for the full factorial of ``levels``."""

AnovaOn = MeasuredData


@dataclass(frozen=True, repr=False, eq=False)
class MeasuredAnalysis(Displayed):
    """The analysis of measured data on a design.

    Attributes
    ----------
    source : str
        The data file as given (``"<array>"`` for values passed as an array).
    array : str
        Full name of the array (a full factorial is named like ``"L8(2^3)"``).
    factors : tuple of str, (F,)
    columns : tuple of int or None
        1-based array column of each factor; ``None`` for a full factorial (one column per factor).
    levels : ndarray (runs, F) int
        0-based level of each factor in each run.
    measurements : Measurements
        The measured values (runs, replicates).
    sn_kind : str
        ``"smaller"``, ``"larger"``, ``"nominal"`` or ``"nominal-variance"``.
    sn : ndarray (runs,)
        S/N of each run, dB.
    response_table : ResponseTable
        Level means of the S/N and of the raw responses.
    anova_on : {"sn", "raw"}
        Whether the ANOVA is of the per-run S/N or of the raw responses (replicates as error).
    anova : AnovaResult
    alpha : float
        Significance level (F test, or Lenth's method in a saturated design).
    significant : tuple of str
        The ANOVA's significant terms at ``alpha``.
    prediction : Prediction or None
        The additive model of the significant terms at every factor's best level (ANOVA of the S/N only).
    aliases : tuple of Alias or None
        The effects sharing a column with an unrequested two-factor interaction; ``None`` for a full factorial.
    """

    source: str
    array: str
    factors: tuple[str, ...]
    columns: tuple[int, ...] | None
    levels: np.ndarray
    measurements: Measurements
    sn_kind: str
    sn: np.ndarray
    response_table: ResponseTable
    anova_on: str
    anova: AnovaResult
    alpha: float
    significant: tuple[str, ...]
    prediction: Prediction | None
    aliases: tuple[Alias, ...] | None

    @property
    def runs(self) -> int:
        """Number of runs."""
        return self.measurements.runs

    @property
    def replicates(self) -> int:
        """Number of measurements per run."""
        return self.measurements.replicates

    def _summary_lines(self) -> list[str]:
        best = ", ".join(f"{line.factor} {line.best_level + 1}" for line in self.response_table.factors)
        lines = [
            f"MeasuredAnalysis: {self.source}, {self.runs} runs x {self.replicates} measurements on {self.array}",
            f"S/N: {self.sn_kind}-the-better, {float(np.min(self.sn)):.4g} .. {float(np.max(self.sn)):.4g} dB",
            f"ANOVA on {'the per-run S/N' if self.anova_on == 'sn' else 'the raw responses'}: significant at "
            f"alpha = {self.alpha:g}: {', '.join(self.significant) if self.significant else 'none'}",
            f"best levels (1-based): {best}",
        ]
        if self.prediction is not None:
            lines.append(f"predicted S/N at the best levels: {float(self.prediction.predicted[0]):.4g} dB")
        return lines

    def to_frame(self) -> Any:
        """One row per run: ``run`` (1-based), each factor's ``level`` (1-based, column named by the factor) and
        ``sn`` (dB, in ``attrs["units"]``)."""
        columns: dict[str, Any] = {"run": np.arange(1, self.runs + 1)}
        for index, name in enumerate(self.factors):
            columns[name] = self.levels[:, index] + 1
        columns["sn"] = self.sn
        return frame_from_columns("MeasuredAnalysis.to_frame", columns, {"sn": "dB"})


def _design(
    array: str, factors: Sequence[str], columns: Sequence[int] | None, levels: Sequence[int] | None
) -> tuple[str, np.ndarray, tuple[int, ...] | None]:
    """The array's name, its level table (runs, F) on the factors' columns, and the 1-based columns used."""
    if array.lower() in FULL_FACTORIAL_NAMES:
        if columns is not None:
            raise DesignError("columns do not apply to a full factorial (one column per factor)")
        counts = [2] * len(factors) if levels is None else [int(value) for value in levels]
        if len(counts) != len(factors):
            raise DesignError(f"levels {counts} gives {len(counts)} counts for {len(factors)} factors")
        design = full_factorial(counts)
        return design.name, design.table, None
    if levels is not None:
        raise DesignError("levels apply only to a full factorial; an orthogonal array fixes its own levels")
    design = get_array(array)
    chosen = list(range(1, len(factors) + 1)) if columns is None else [int(value) for value in columns]
    if len(chosen) != len(factors):
        raise DesignError(f"columns {chosen} gives {len(chosen)} columns for {len(factors)} factors")
    bad = [column for column in chosen if not 1 <= column <= design.columns]
    if bad:
        raise DesignError(f"column {bad[0]} is not a column of {design.name} (1 .. {design.columns})")
    if len(set(chosen)) != len(chosen):
        raise DesignError(f"columns {chosen} assign one column to two factors")
    return design.name, design.table[:, [column - 1 for column in chosen]], tuple(chosen)


def _measurements(data: str | os.PathLike[str] | Measurements | np.ndarray, runs: int) -> Measurements:
    if isinstance(data, Measurements):
        values, source = np.asarray(data.values, dtype=float), data.source
    elif isinstance(data, str | os.PathLike):
        return read_measurements(data, runs=runs)
    else:
        values, source = np.asarray(data, dtype=float), "<array>"
        if values.ndim == 1:
            values = values[:, np.newaxis]
    if values.ndim != 2 or values.shape[1] == 0:
        raise DataFileError(f"{source}: measurements must be (runs, replicates); got shape {values.shape}")
    if not np.all(np.isfinite(values)):
        raise DataFileError(f"{source}: the measurements must be finite numbers")
    if values.shape[0] != runs:
        raise DataFileError(f"{source}: {values.shape[0]} data rows, expected {runs} (one per run of the array)")
    header = data.header if isinstance(data, Measurements) else None
    return Measurements(values=readonly(values), header=header, source=source)


def _aliases(array: str, factors: Sequence[str], columns: tuple[int, ...], interactions: Sequence) -> tuple[Alias, ...]:
    """The effects that share columns with unrequested two-factor interactions."""
    pairs = [term for term in (parse_term(item, list(factors)) for item in interactions) if len(term) == 2]
    placement = describe_placement(get_array(array), [column - 1 for column in columns], pairs, names=list(factors))
    return tuple(placement.aliases)


def analyze_measurements(
    data: str | os.PathLike[str] | Measurements | np.ndarray,
    *,
    array: str,
    factors: Sequence[str],
    columns: Sequence[int] | None = None,
    levels: Sequence[int] | None = None,
    interactions: Sequence[str | Sequence[str]] = (),
    sn: str = "smaller",
    pool: Sequence[str | Sequence[str]] = (),
    auto_pool: bool = False,
    anova_on: AnovaOn = "sn",
    alpha: float = 0.05,
) -> MeasuredAnalysis:
    """Analyse measured responses of the runs of an orthogonal array or a full factorial.

    Parameters
    ----------
    data : path, Measurements or array (runs,) or (runs, replicates)
        A measured-data CSV file (:mod:`robotol.analysis.measured`), or the values, one row per run in the
        array's run order.
    array : str
        An orthogonal array (``"L8"``, ``"L8(2^7)"``, ...), or ``"full-factorial"`` of ``levels``.
    factors : sequence of str
        Factor names, one per design column.
    columns : sequence of int, optional
        1-based array column of each factor (default 1, 2, 3, ...); arrays only.
    levels : sequence of int, optional
        Level count of each factor of a full factorial (default 2 each; first factor slowest).
    interactions : sequence of terms
        Interactions to fit (``"AxB"`` or pairs of names); an interaction aliased with another term is refused.
    sn : {"smaller", "larger", "nominal", "nominal-variance"}
    pool : sequence of terms
        Terms pooled into error.
    auto_pool : bool
        Taguchi's pool-up rule after the named terms.
    anova_on : {"sn", "raw"}
        ANOVA of the per-run S/N (Taguchi's analysis), or of the raw responses with the replicates as error.
    alpha : float
        Significance level.

    Raises
    ------
    DataFileError
        Unreadable or malformed data, or a row count other than the design's runs.
    DesignError, UnknownNameError
        An unknown array, bad columns or levels, unknown or aliased terms.
    """
    factors = tuple(factors)
    if not factors:
        raise DesignError("factors is empty; give the factor names")
    checked_choice("anova_on", anova_on, MEASURED_DATA)
    array_name, table, chosen = _design(array, factors, columns, levels)
    measurements = _measurements(data, table.shape[0])
    ratios = measured_sn(measurements, sn)
    values = ratios if anova_on == "sn" else measurements.values
    table_of_variance = anova(
        table, values, factors, list(interactions), pool=list(pool), auto_pool=auto_pool, alpha=alpha
    )
    responses = response_table(table, ratios, factors, measurements.values)
    significant = tuple(table_of_variance.significant(alpha))
    prediction = None
    if anova_on == "sn":
        best = np.array([line.best_level for line in responses.factors])
        prediction = predict(table, ratios, factors, significant, best)
    return MeasuredAnalysis(
        source=measurements.source,
        array=array_name,
        factors=factors,
        columns=chosen,
        levels=readonly(table, dtype=int),
        measurements=measurements,
        sn_kind=sn,
        sn=readonly(ratios),
        response_table=responses,
        anova_on=anova_on,
        anova=table_of_variance,
        alpha=float(alpha),
        significant=significant,
        prediction=prediction,
        aliases=None if chosen is None else _aliases(array, factors, chosen, interactions),
    )
