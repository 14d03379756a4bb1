"""An ANOVA whose error is exactly zero is not evidence: no F test then, Lenth's method instead.

A simulated S/N has no noise, so the ANOVA's error holds only what the model leaves out (unfitted interactions)
and the scatter of repeated runs. When the inner design repeats its runs and the model explains the rest, the
error sum of squares is zero (or rounding, ~1e-30), every F ratio is infinite (or 1e15) and every term, even one
with no physical effect, reads as significant. ``guard_zero_error`` detects an error SS that is round-off next to
the total SS (:func:`robotol.analysis.roundoff.at_round_off`), replaces the F and p of every term by NaN, records
why in the warnings and, when every unpooled term is a single-DF term of two-level factors, judges significance by
Lenth's pseudo standard error (``AnovaResult.lenth``, which ``AnovaResult.significant()`` then uses).

Public names: ``guard_zero_error``, ``ZERO_ERROR_WARNING``.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence

import numpy as np

from robotol.analysis import AnovaResult, lenth_analysis, parse_term
from robotol.analysis.roundoff import at_round_off

ZERO_ERROR_WARNING = (
    "zero error: the error sum of squares is zero to rounding (a deterministic simulation, and repeated runs or a "
    "model that explains every case), so F ratios are infinite and meaningless; F and p are not given"
)


def guard_zero_error(
    result: AnovaResult, levels: np.ndarray, sn: np.ndarray, names: Sequence[str], alpha: float = 0.05
) -> AnovaResult:
    """``result`` unchanged unless its error SS is zero to rounding; then without F/p, with Lenth's analysis.

    Parameters
    ----------
    result : AnovaResult
        The ANOVA of ``sn`` on ``levels``.
    levels : int array (cases, F)
        0-based levels of the inner design.
    sn : array (cases,)
        The analysed S/N per case.
    names : sequence of str
        Factor names (the ANOVA's).
    alpha : float
        Significance level of Lenth's method.
    """
    error, total = result.error, result.total
    # Zero to round-off next to the total SS (the analysis' one rule): the rounding of a deterministic S/N.
    if error.df == 0 or not total.ss > 0 or not at_round_off(error.ss, total.ss):
        return result
    rows = tuple(
        dataclasses.replace(row, f=math.nan, p=math.nan) if row.source not in ("error", "total") else row
        for row in result.rows
    )
    warnings = [*result.warnings, ZERO_ERROR_WARNING]
    unpooled = [row for row in result.term_rows if not row.pooled]
    table = np.asarray(levels)
    terms = [parse_term(row.source, list(names)) for row in unpooled]
    two_level = all(int(table[:, index].max()) == 1 for term in terms for index in term)
    lenth = None
    if two_level and len(terms) >= 2:
        # Effect of a two-level term: mean S/N where the product of its +-1 codes is +1, minus where it is -1.
        codes = 2.0 * table - 1.0
        contrasts = np.stack([np.prod(codes[:, list(term)], axis=1) for term in terms], axis=1)
        effects = 2.0 * (np.asarray(sn, dtype=float) @ contrasts) / table.shape[0]
        lenth = lenth_analysis(effects, [row.source for row in unpooled], alpha)
        warnings.append("significance judged by Lenth's pseudo standard error of the effects instead")
        if lenth.note:
            warnings.append(lenth.note)
    else:
        warnings.append("no significance test: Lenth's method needs two or more single-DF terms of two-level factors")
    return dataclasses.replace(result, rows=rows, warnings=tuple(warnings), lenth=lenth)
