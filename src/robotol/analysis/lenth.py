"""Lenth's pseudo standard error: significance of single-DF effects of an unreplicated (saturated) design.

Lenth (1989), "Quick and easy analysis of unreplicated factorials", Technometrics 31(4) 469-473:
``s0 = 1.5 median|c|``, ``PSE = 1.5 median{|c| : |c| < 2.5 s0}``, margin of error ``ME = t(1 - alpha/2, m/3) PSE``
and simultaneous margin ``SME = t(gamma, m/3) PSE`` with ``gamma = (1 + (1 - alpha)^(1/m)) / 2``, for ``m``
effects ``c``. An effect is judged significant when ``|c| > ME``.

Effects equal to zero to round-off (:mod:`robotol.analysis.roundoff`) are structural in a simulation (a parameter
that cannot move the response), not noise: when more than half of the effects are such zeros the median is zero,
the PSE is zero and every other effect would be "significant". They are therefore left out of the PSE (``m`` is
then the number of the other effects), and the result says so in ``note``; with fewer than two other effects there
is nothing to estimate the noise from, and no effect is judged significant.

``lenth_of_terms`` is the one place that decides whether the method applies to the terms of an ANOVA (two or more
single-DF terms, every factor of which has two levels) and computes their effects; the saturated ANOVA and the
zero-error guard both call it.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy import special

from robotol.analysis.roundoff import at_round_off
from robotol.analysis.terms import Term
from robotol.errors import DesignError


@dataclass(frozen=True)
class LenthResult:
    """Lenth's analysis of ``m`` single-DF effects.

    Attributes
    ----------
    sources : names of the effects, (m,)
    effects : effect estimates (mean at the high minus mean at the low contrast level), (m,)
    pseudo_standard_error : Lenth's PSE
    t_ratios : ``effects / pseudo_standard_error``, (m,)
    margin_of_error : ME at ``alpha`` (individual)
    simultaneous_margin_of_error : SME at ``alpha`` (for all ``m`` effects together)
    significant : ``|effect| > margin_of_error`` per effect, (m,)
    alpha : the significance level used
    zero_effects : effects that are zero to round-off (left out of the PSE when more than half are)
    note : how the zero effects were handled, in words (``""`` when nothing special was done)
    """

    sources: tuple[str, ...]
    effects: np.ndarray
    pseudo_standard_error: float
    t_ratios: np.ndarray
    margin_of_error: float
    simultaneous_margin_of_error: float
    significant: tuple[bool, ...]
    alpha: float
    zero_effects: int = 0
    note: str = ""


def lenth_analysis(effects: np.ndarray, sources: Sequence[str], alpha: float = 0.05) -> LenthResult:
    """Lenth's PSE, margins of error and significance for the effect estimates ``effects`` (m,), m >= 2."""
    values = np.array(effects, dtype=float).reshape(-1)
    if values.size < 2 or len(sources) != values.size:
        raise DesignError(f"Lenth's method needs at least 2 effects with one name each, got {values.size}")
    if not 0.0 < alpha < 1.0:
        raise DesignError(f"alpha {alpha}: expected a level between 0 and 1")
    magnitudes = np.abs(values)
    zero = at_round_off(magnitudes, float(np.max(magnitudes)))
    values[zero] = 0.0
    magnitudes[zero] = 0.0
    zeros = int(np.count_nonzero(zero))
    basis, note = magnitudes, ""
    if 2 * zeros > values.size:
        basis = magnitudes[~zero]
        kept = ", ".join(name for name, flag in zip(sources, zero, strict=True) if not flag)
        if basis.size >= 2:
            note = (
                f"{zeros} of {values.size} effects are zero to round-off (no effect at all): Lenth's pseudo standard "
                f"error is estimated from the other {basis.size} ({kept}), not from those zeros"
            )
        else:
            others = f"only {kept} is not" if kept else "none is not"
            note = (
                f"{zeros} of {values.size} effects are zero to round-off (no effect at all) and {others}: there is "
                "no noise to judge significance against, so no effect is declared significant"
            )
    if basis.size >= 2:
        initial = 1.5 * np.median(basis)
        trimmed = basis[basis < 2.5 * initial]
        pseudo_standard_error = float(1.5 * np.median(trimmed)) if trimmed.size else 0.0
        degrees = basis.size / 3.0
        gamma = (1.0 + (1.0 - alpha) ** (1.0 / basis.size)) / 2.0
        margin = float(special.stdtrit(degrees, 1.0 - alpha / 2.0) * pseudo_standard_error)
        simultaneous = float(special.stdtrit(degrees, gamma) * pseudo_standard_error)
        significant = magnitudes > margin
    else:
        pseudo_standard_error = margin = simultaneous = float("nan")
        significant = np.zeros(values.size, dtype=bool)
    with np.errstate(divide="ignore", invalid="ignore"):
        t_ratios = values / pseudo_standard_error
    values.setflags(write=False)
    t_ratios.setflags(write=False)
    return LenthResult(
        sources=tuple(sources),
        effects=values,
        pseudo_standard_error=pseudo_standard_error,
        t_ratios=t_ratios,
        margin_of_error=margin,
        simultaneous_margin_of_error=simultaneous,
        significant=tuple(bool(item) for item in significant),
        alpha=float(alpha),
        zero_effects=zeros,
        note=note,
    )


def lenth_applies(level_counts: Sequence[int], terms: Sequence[Term]) -> bool:
    """Whether Lenth's method applies to ``terms``: two or more of them, every factor of each with two levels."""
    return len(terms) >= 2 and all(level_counts[index] == 2 for term in terms for index in term.factors)


def lenth_of_terms(
    level_table: np.ndarray, level_counts: Sequence[int], terms: Sequence[Term], run_means: np.ndarray, alpha: float
) -> LenthResult | None:
    """Lenth's analysis of the single-DF ``terms`` of a two-level design, or None when it does not apply.

    Parameters
    ----------
    level_table : int array (runs, factors), 0-based levels
    level_counts : levels of each factor, (factors,)
    terms : the terms to judge (the unpooled terms of the ANOVA)
    run_means : mean value of each run, (runs,)
    alpha : significance level
    """
    if not lenth_applies(level_counts, terms):
        return None
    # Effect of a two-level term: mean where the product of its +-1 codes (level 1 = +1) is +1, minus where -1.
    codes = 2.0 * np.asarray(level_table) - 1.0
    contrasts = np.stack([np.prod(codes[:, list(term.factors)], axis=1) for term in terms], axis=1)
    effects = 2.0 * (np.asarray(run_means, dtype=float) @ contrasts) / codes.shape[0]
    return lenth_analysis(effects, [term.name for term in terms], alpha)
