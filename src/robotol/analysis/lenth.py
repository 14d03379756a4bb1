"""Lenth's pseudo standard error: significance of single-DF effects of an unreplicated (saturated) design.

Lenth (1989), "Quick and easy analysis of unreplicated factorials", Technometrics 31(4) 469-473:
``s0 = 1.5 median|c|``, ``PSE = 1.5 median{|c| : |c| < 2.5 s0}``, margin of error ``ME = t(1 - alpha/2, m/3) PSE``
and simultaneous margin ``SME = t(gamma, m/3) PSE`` with ``gamma = (1 + (1 - alpha)^(1/m)) / 2``, for ``m``
effects ``c``. An effect is judged significant when ``|c| > ME``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy import special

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
    """

    sources: tuple[str, ...]
    effects: np.ndarray
    pseudo_standard_error: float
    t_ratios: np.ndarray
    margin_of_error: float
    simultaneous_margin_of_error: float
    significant: tuple[bool, ...]
    alpha: float


def lenth_analysis(effects: np.ndarray, sources: Sequence[str], alpha: float = 0.05) -> LenthResult:
    """Lenth's PSE, margins of error and significance for the effect estimates ``effects`` (m,), m >= 2."""
    values = np.array(effects, dtype=float).reshape(-1)
    if values.size < 2 or len(sources) != values.size:
        raise DesignError(f"Lenth's method needs at least 2 effects with one name each, got {values.size}")
    if not 0.0 < alpha < 1.0:
        raise DesignError(f"alpha {alpha}: expected a level between 0 and 1")
    magnitudes = np.abs(values)
    initial = 1.5 * np.median(magnitudes)
    trimmed = magnitudes[magnitudes < 2.5 * initial]
    pseudo_standard_error = float(1.5 * np.median(trimmed)) if trimmed.size else 0.0
    degrees = values.size / 3.0
    gamma = (1.0 + (1.0 - alpha) ** (1.0 / values.size)) / 2.0
    margin = float(special.stdtrit(degrees, 1.0 - alpha / 2.0) * pseudo_standard_error)
    simultaneous = float(special.stdtrit(degrees, gamma) * pseudo_standard_error)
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
        significant=tuple(bool(item) for item in magnitudes > margin),
        alpha=float(alpha),
    )
