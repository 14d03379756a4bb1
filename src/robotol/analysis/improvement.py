"""Percent improvement of a case over a reference case, in the paper's form and as a reduction of RMS error.

The paper's improvement is a ratio of decibel values, ``(SN - SN_ref) / SN_ref x 100`` (docs/paper.md): it depends
on the length unit (the dB scale's zero) and changes sign when ``SN_ref`` does, so it is shown for comparison
only. The physically meaningful figure is the reduction of the RMS error ``rms = 10^(-SN/20)`` of a
smaller-the-better S/N: ``(1 - rms / rms_ref) x 100 = (1 - 10^(-(SN - SN_ref)/20)) x 100``, independent of the unit.

Public names: ``Improvement``, ``percent_improvement``, ``loosest_case``, ``rms_from_sn``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from robotol.analysis._design import level_counts, level_table_array
from robotol.display import Displayed, frame_from_columns, freeze_arrays
from robotol.errors import DesignError


@dataclass(frozen=True, repr=False)
class Improvement(Displayed):
    """Improvement of every case over one reference case.

    Attributes
    ----------
    reference : 0-based index of the reference case
    sn : S/N of each case (cases,)
    paper_percent : ``(sn - sn[reference]) / sn[reference] x 100`` (cases,)
    rms_reduction_percent : ``(1 - rms / rms_ref) x 100`` with ``rms = 10^(-sn/20)`` (cases,)
    """

    reference: int
    sn: np.ndarray
    paper_percent: np.ndarray
    rms_reduction_percent: np.ndarray

    def __post_init__(self) -> None:
        freeze_arrays(self)

    def _summary_lines(self) -> list[str]:
        best = int(np.argmax(self.rms_reduction_percent))
        return [
            f"Improvement over case {self.reference + 1} ({self.sn[self.reference]:.4f} dB) of "
            f"{self.sn.shape[0]} cases",
            f"  best case {best + 1}: S/N {self.sn[best]:.4f} dB, RMS error {self.rms_reduction_percent[best]:.1f} % "
            "lower; to_frame() for every case",
        ]

    def to_frame(self) -> Any:
        """One row per case: ``case`` (1-based), ``sn`` (dB), ``rms_reduction`` (%), ``db_ratio`` (%, the paper's
        ratio of dB values)."""
        return frame_from_columns(
            "Improvement.to_frame",
            {
                "case": np.arange(1, self.sn.shape[0] + 1),
                "sn": self.sn,
                "rms_reduction": self.rms_reduction_percent,
                "db_ratio": self.paper_percent,
            },
            {"sn": "dB", "rms_reduction": "%", "db_ratio": "%"},
        )


def rms_from_sn(sn: np.ndarray | float) -> np.ndarray:
    """RMS of the response whose smaller-the-better S/N is ``sn`` (dB): ``10^(-sn/20)``, same shape."""
    return 10.0 ** (-np.asarray(sn, dtype=float) / 20.0)


def loosest_case(level_table: np.ndarray, loose_levels: Sequence[int] | None = None) -> int:
    """The 0-based index of the first run with every factor at its loose level.

    Parameters
    ----------
    level_table : int array (runs, factors), 0-based levels
    loose_levels : the loose level of each factor (factors,); default the highest level of each factor (the
        paper's order, tight first)
    """
    table = level_table_array(level_table)
    loose = np.asarray(level_counts(table)) - 1 if loose_levels is None else np.asarray(loose_levels)
    if loose.shape != (table.shape[1],):
        raise DesignError(f"loose levels {list(loose_levels or [])}: expected one level per factor ({table.shape[1]})")
    matches = np.flatnonzero(np.all(table == loose, axis=1))
    if matches.size == 0:
        raise DesignError(f"no run has every factor at its loose level {loose.tolist()}")
    return int(matches[0])


def percent_improvement(sn: np.ndarray, reference: int) -> Improvement:
    """Improvement of each case (S/N ``sn``, shape (cases,)) over case ``reference`` (0-based), both forms."""
    values = np.array(sn, dtype=float).reshape(-1)
    if not -values.size <= reference < values.size:
        raise DesignError(f"reference case {reference} out of range: {values.size} cases (0-based)")
    reference = int(reference) % values.size
    reference_sn = values[reference]
    with np.errstate(divide="ignore", invalid="ignore"):
        paper = (values - reference_sn) / reference_sn * 100.0
    rms_reduction = (1.0 - 10.0 ** (-(values - reference_sn) / 20.0)) * 100.0
    for array in (values, paper, rms_reduction):
        array.setflags(write=False)
    return Improvement(reference=reference, sn=values, paper_percent=paper, rms_reduction_percent=rms_reduction)
