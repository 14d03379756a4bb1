"""An ANOVA whose error is exactly zero is not evidence: no F test then, Lenth's method instead.

A simulated S/N has no noise, so the ANOVA's error holds only what the model leaves out (unfitted interactions)
and the scatter of repeated runs. When the inner design repeats its runs and the model explains the rest, the
error sum of squares is zero (or rounding, ~1e-30), every F ratio is infinite (or 1e15) and every term, even one
with no physical effect, reads as significant. ``guard_zero_error`` detects an error SS that is round-off next to
the total SS (:func:`robotol.analysis.roundoff.at_round_off`), replaces the F and p of every term by NaN, sets
``AnovaResult.zero_error``, records why in the warnings and, when Lenth's method applies
(:func:`robotol.analysis.lenth.lenth_of_terms`, the same test as for a saturated design), judges significance by
it (``significance_method`` "lenth"; otherwise "none").

Public names: ``guard_zero_error``, ``ZERO_ERROR_WARNING``.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from robotol.analysis._design import run_values
from robotol.analysis.anova import AnovaResult, check_alpha
from robotol.analysis.lenth import lenth_of_terms
from robotol.analysis.roundoff import at_round_off
from robotol.display import readonly

ZERO_ERROR_WARNING = (
    "zero error: the error sum of squares is zero to rounding (a deterministic simulation, and repeated runs or a "
    "model that explains every case), so F ratios are infinite and meaningless; F and p are not given"
)


def guard_zero_error(result: AnovaResult, values: np.ndarray, alpha: float = 0.05) -> AnovaResult:
    """``result`` unchanged unless its error SS is zero to rounding; then without F/p, with Lenth's analysis.

    Parameters
    ----------
    result : AnovaResult
        The ANOVA of ``values``.
    values : array (runs,) or (runs, replicates)
        The analysed values (the S/N per case), as given to the ANOVA.
    alpha : float
        Significance level of Lenth's method.
    """
    check_alpha(alpha)
    error, total = result.error, result.total
    # Zero to round-off next to the total SS (the analysis' one rule): the rounding of a deterministic S/N.
    if error.df == 0 or not total.ss > 0 or not at_round_off(error.ss, total.ss):
        return result
    model = result.model
    means = run_values(values, model.runs).mean(axis=1)
    is_term = np.array([kind == "term" for kind in result.kind])
    warnings = [*result.warnings, ZERO_ERROR_WARNING]
    unpooled = [row.term for row in result.term_rows if not row.pooled and row.term is not None]
    lenth = lenth_of_terms(model.level_table, model.level_counts, unpooled, means, alpha)
    if lenth is not None:
        warnings.append("significance judged by Lenth's pseudo standard error of the effects instead")
        if lenth.note:
            warnings.append(lenth.note)
    else:
        warnings.append("no significance test: Lenth's method needs two or more single-DF terms of two-level factors")
    return dataclasses.replace(
        result,
        f=readonly(np.where(is_term, math.nan, result.f)),
        p=readonly(np.where(is_term, math.nan, result.p)),
        warnings=tuple(warnings),
        lenth=lenth,
        significance_method="none" if lenth is None else "lenth",
        zero_error=True,
    )
