"""Analysis of variance of a balanced design: main effects and interactions by projection on cell means.

Each term's sum of squares is the squared norm of its projection: the cell means of the term's factors with the
contributions of all lower-order terms removed (inclusion-exclusion over the subsets of its factors). This is exact
for any design in which every level combination of each term's factors appears equally often (full factorials,
orthogonal arrays of enough strength, replicated designs), and it equals the sequential and type II/III sums of
squares of least squares there. Terms must also be orthogonal to each other (not aliased); both are checked.

What the model does not explain (interactions not requested, replicate scatter) is the residual and goes to error,
together with the pooled terms.

Pooling. ``pool`` names terms to pool into error. ``auto_pool=True`` applies Taguchi's pooling-up rule
(``AUTO_POOLING_RULE``): the unpooled terms are pooled in increasing order of mean square until the error DF are at
least half the total DF, always keeping one term. The rule applied is stated in ``AnovaResult.pooling_rule``.

Percent contribution uses pure sums of squares: ``SS' = SS - DF * MS_error`` for each unpooled term, the error's
share ``SS_error + (sum of unpooled DF) * MS_error``; they add up to 100 %. Pooled rows keep their SS, DF and MS
but have NaN F, p and contribution (their share is in the error row). A pure SS below zero (a term whose MS is below
the error MS) is reported as it is, not clipped, so the contributions still add up.

Saturated designs (no error DF after pooling): F, p are NaN, a warning is recorded, and when every unpooled term is
a single-DF term of two-level factors their significance is judged by Lenth's pseudo standard error
(``AnovaResult.lenth``); contributions are then ``SS / SS_total``.

Public names: ``AnovaRow``, ``AnovaResult``, ``anova``, ``AUTO_POOLING_RULE``.
"""

from __future__ import annotations

import itertools
import math
import numbers
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy import special

from robotol.analysis._design import checked_factor_names, level_counts, level_table_array, run_values
from robotol.analysis.lenth import LenthResult, lenth_analysis
from robotol.analysis.terms import Term, parse_term, term_name
from robotol.errors import DesignError, UnknownNameError

AUTO_POOLING_RULE = (
    "pool-up: terms pooled in increasing order of mean square until the error DF reach at least half of the total "
    "DF (Taguchi)"
)


@dataclass(frozen=True)
class AnovaRow:
    """One line of an ANOVA table.

    Attributes
    ----------
    source : term name ("A", "AxB"), or "error", or "total"
    df : degrees of freedom
    ss : sum of squares
    ms : mean square ``ss / df`` (NaN when ``df`` is 0)
    f : ``ms / MS_error`` (NaN for pooled terms, error, total, and when no error DF remain)
    p : upper tail probability of ``f`` in the F(df, df_error) distribution (NaN where ``f`` is)
    contribution_percent : percent contribution from pure SS (NaN for pooled terms)
    pooled : whether the term was pooled into error
    """

    source: str
    df: int
    ss: float
    ms: float
    f: float
    p: float
    contribution_percent: float
    pooled: bool


@dataclass(frozen=True)
class AnovaResult:
    """An ANOVA table.

    Attributes
    ----------
    rows : the model terms in order (main effects in factor order, then the interactions as given), then the
        "error" and "total" rows
    pooling_rule : the pooling applied, in words
    warnings : notes on the analysis (saturated design, Lenth not applicable, ...)
    lenth : Lenth's analysis of the unpooled single-DF effects when the design is saturated, else None
    observations : number of observations (runs x replicates)
    replicates : observations per run
    """

    rows: tuple[AnovaRow, ...]
    pooling_rule: str
    warnings: tuple[str, ...]
    lenth: LenthResult | None
    observations: int
    replicates: int

    @property
    def term_rows(self) -> tuple[AnovaRow, ...]:
        """The rows of the model terms (without error and total)."""
        return self.rows[:-2]

    @property
    def error(self) -> AnovaRow:
        """The error row (residual plus pooled terms)."""
        return self.rows[-2]

    @property
    def total(self) -> AnovaRow:
        """The total row (corrected total SS, observations - 1 DF)."""
        return self.rows[-1]

    def row(self, source: str) -> AnovaRow:
        """The row named ``source``; raises ``UnknownNameError`` listing the names otherwise."""
        for item in self.rows:
            if item.source == source:
                return item
        raise UnknownNameError(f"no ANOVA row {source!r}; rows: {', '.join(item.source for item in self.rows)}")

    def significant(self, alpha: float = 0.05) -> tuple[str, ...]:
        """Unpooled terms with ``p < alpha`` (or, in a saturated design, the ones Lenth's method finds)."""
        check_alpha(alpha)
        if self.lenth is not None:
            return tuple(name for name, flag in zip(self.lenth.sources, self.lenth.significant, strict=True) if flag)
        return tuple(row.source for row in self.term_rows if not row.pooled and row.p < alpha)


def _cell_ids(table: np.ndarray, counts: Sequence[int], term: Term) -> tuple[np.ndarray, int]:
    if not term:
        return np.zeros(table.shape[0], dtype=np.int64), 1
    shape = tuple(counts[index] for index in term)
    return np.ravel_multi_index(tuple(table[:, index] for index in term), shape), math.prod(shape)


def _cell_average(matrix: np.ndarray, cell_ids: np.ndarray, cell_count: int) -> np.ndarray:
    """Replace each row of ``matrix`` (runs, k) by the mean of the rows in its cell."""
    indicator = np.zeros((cell_count, cell_ids.size))
    indicator[cell_ids, np.arange(cell_ids.size)] = 1.0
    sums = indicator @ matrix
    return (sums / indicator.sum(axis=1)[:, np.newaxis])[cell_ids]


def _projection(matrix: np.ndarray, table: np.ndarray, counts: Sequence[int], term: Term) -> np.ndarray:
    """Project the columns of ``matrix`` (runs, k) on the space of ``term`` (inclusion-exclusion of cell means)."""
    result = np.zeros_like(matrix)
    for size in range(len(term) + 1):
        for subset in itertools.combinations(term, size):
            sign = -1.0 if (len(term) - size) % 2 else 1.0
            result += sign * _cell_average(matrix, *_cell_ids(table, counts, subset))
    return result


def _check_balanced(table: np.ndarray, counts: Sequence[int], term: Term, name: str) -> None:
    cell_ids, cell_count = _cell_ids(table, counts, term)
    occupancy = np.bincount(cell_ids, minlength=cell_count)
    if occupancy.min() != occupancy.max():
        raise DesignError(
            f"term {name}: the design is not balanced for it (level combinations appear {int(occupancy.min())} to "
            f"{int(occupancy.max())} times); every combination must appear equally often"
        )


def _check_not_aliased(bases: dict[str, np.ndarray]) -> None:
    names = list(bases)
    for first, second in itertools.combinations(names, 2):
        overlap = np.abs(bases[first].T @ bases[second]).max(initial=0.0)
        if overlap > 1e-9 * bases[first].shape[0]:
            raise DesignError(f"terms {first} and {second} are aliased (confounded) in this design; drop one of them")


def _term_basis(table: np.ndarray, counts: Sequence[int], term: Term) -> np.ndarray:
    cell_ids, cell_count = _cell_ids(table, counts, term)
    indicator = np.zeros((table.shape[0], cell_count))
    indicator[np.arange(table.shape[0]), cell_ids] = 1.0
    return _projection(indicator, table, counts, term)


def _lenth_effects(table: np.ndarray, counts: Sequence[int], terms: Sequence[Term], means: np.ndarray) -> np.ndarray:
    # Contrast of a two-level term: the product of the +-1 codes of its factors (level 1 = +1).
    codes = 2.0 * table - 1.0
    contrasts = np.stack([np.prod(codes[:, list(term)], axis=1) for term in terms], axis=1)
    return 2.0 * (means @ contrasts) / table.shape[0]


def _pool_up(
    names: list[str],
    degrees: dict[str, int],
    mean_squares: dict[str, float],
    pooled: set[str],
    error_df: int,
    total_df: int,
) -> set[str]:
    chosen = set(pooled)
    candidates = sorted((name for name in names if name not in chosen), key=lambda name: mean_squares[name])
    for name in candidates:
        if 2 * error_df >= total_df or len(chosen) >= len(names) - 1:
            break
        chosen.add(name)
        error_df += degrees[name]
    return chosen


def check_alpha(alpha: float) -> None:
    """Raise :class:`DesignError` unless ``alpha`` is a significance level strictly between 0 and 1."""
    if isinstance(alpha, bool) or not isinstance(alpha, numbers.Real) or not 0.0 < alpha < 1.0:
        raise DesignError(f"significance level alpha {alpha!r}: expected a number strictly between 0 and 1")


def anova(
    level_table: np.ndarray,
    values: np.ndarray,
    factor_names: Sequence[str],
    interactions: Sequence[str | Sequence[str]] = (),
    *,
    pool: Sequence[str | Sequence[str]] = (),
    auto_pool: bool = False,
    alpha: float = 0.05,
) -> AnovaResult:
    """ANOVA of a balanced design with main effects of every factor and the chosen interactions.

    Parameters
    ----------
    level_table : int array (runs, factors)
        0-based level of each factor in each run.
    values : array (runs,) or (runs, replicates)
        One value per run (for example the per-case S/N) or replicated raw responses.
    factor_names : sequence of str, (factors,)
        One unique name per column.
    interactions : sequence of terms
        Interactions to fit, as ``"AxB"`` / ``"AxBxC"`` text or sequences of factor names.
    pool : sequence of terms
        Terms (main effects or fitted interactions) to pool into error.
    auto_pool : bool
        Apply ``AUTO_POOLING_RULE`` after pooling the named terms.
    alpha : float
        Significance level used by Lenth's method in a saturated design.

    Raises
    ------
    DesignError
        Unbalanced or aliased terms, bad shapes, non-finite values.
    UnknownNameError
        An interaction or pooled term names an unknown factor or term.
    """
    check_alpha(alpha)
    table = level_table_array(level_table)
    names = checked_factor_names(factor_names, table.shape[1])
    counts = level_counts(table)
    data = run_values(values, table.shape[0])
    replicates = data.shape[1]
    observations = data.size

    terms: list[Term] = [(index,) for index in range(len(names))]
    for interaction in interactions:
        term = parse_term(interaction, names)
        if len(term) < 2:
            raise DesignError(f"interaction {interaction!r} names one factor; main effects are always in the model")
        if term in terms:
            raise DesignError(f"interaction {term_name(term, names)} is given twice")
        terms.append(term)
    term_names = [term_name(term, names) for term in terms]
    for term, name in zip(terms, term_names, strict=True):
        _check_balanced(table, counts, term, name)
    _check_not_aliased({name: _term_basis(table, counts, term) for term, name in zip(terms, term_names, strict=True)})

    means = data.mean(axis=1)
    grand = data.mean()
    total_ss = float(np.sum((data - grand) ** 2))
    total_df = observations - 1
    projections = np.concatenate([_projection(means[:, np.newaxis], table, counts, term) for term in terms], axis=1)
    sums = dict(zip(term_names, (replicates * np.sum(projections**2, axis=0)).tolist(), strict=True))
    degrees = {
        name: math.prod(counts[index] - 1 for index in term) for term, name in zip(terms, term_names, strict=True)
    }
    residual_df = total_df - sum(degrees.values())
    if residual_df < 0:
        raise DesignError(f"the model has {sum(degrees.values())} DF but the design only {total_df}; drop terms")
    # Rounding can leave a residual of -1e-15 in a saturated design; anything below that scale is zero.
    residual_ss = max(total_ss - sum(sums.values()), 0.0)
    mean_squares = {name: sums[name] / degrees[name] for name in term_names}

    pooled = {term_name(parse_term(item, names), names) for item in pool}
    unknown = sorted(pooled - set(term_names))
    if unknown:
        raise UnknownNameError(f"cannot pool {unknown[0]!r}: not a model term; terms: {', '.join(term_names)}")
    if len(pooled) == len(term_names):
        raise DesignError("every term would be pooled; keep at least one")
    rule_parts = [f"named terms pooled: {', '.join(name for name in term_names if name in pooled)}"] if pooled else []
    if auto_pool:
        before = set(pooled)
        error_df_now = residual_df + sum(degrees[name] for name in pooled)
        pooled = _pool_up(term_names, degrees, mean_squares, pooled, error_df_now, total_df)
        added = [name for name in term_names if name in pooled and name not in before]
        rule_parts.append(f"{AUTO_POOLING_RULE}; pooled: {', '.join(added) if added else 'none'}")
    pooling_rule = "; ".join(rule_parts) if rule_parts else "no pooling"

    error_df = residual_df + sum(degrees[name] for name in pooled)
    error_ss = residual_ss + sum(sums[name] for name in pooled)
    warnings: list[str] = []
    lenth = None
    unpooled = [name for name in term_names if name not in pooled]
    if error_df > 0:
        error_ms = error_ss / error_df
        unpooled_df = sum(degrees[name] for name in unpooled)
        pure = {name: sums[name] - degrees[name] * error_ms for name in unpooled}
        error_pure = error_ss + unpooled_df * error_ms
    else:
        error_ms = math.nan
        pure = {name: sums[name] for name in unpooled}
        error_pure = error_ss
        warnings.append(
            "saturated design: no degrees of freedom left for error, so F and p are undefined; pool terms or "
            "judge significance by Lenth's pseudo standard error"
        )
        lenth_terms = [term for term, name in zip(terms, term_names, strict=True) if name in unpooled]
        two_level = all(counts[index] == 2 for term in lenth_terms for index in term)
        if two_level and len(lenth_terms) >= 2:
            effects = _lenth_effects(table, counts, lenth_terms, means)
            lenth = lenth_analysis(effects, unpooled, alpha)
            if lenth.note:
                warnings.append(lenth.note)
        else:
            warnings.append("Lenth's method not applied: it needs at least two single-DF terms of two-level factors")

    def percent(value: float) -> float:
        return 100.0 * value / total_ss if total_ss > 0 else math.nan

    rows = []
    for name in term_names:
        is_pooled = name in pooled
        f_value = math.nan if is_pooled or error_df == 0 else _ratio(mean_squares[name], error_ms)
        p_value = math.nan if math.isnan(f_value) else float(special.fdtrc(degrees[name], error_df, f_value))
        rows.append(
            AnovaRow(
                source=name,
                df=degrees[name],
                ss=sums[name],
                ms=mean_squares[name],
                f=f_value,
                p=p_value,
                contribution_percent=math.nan if is_pooled else percent(pure[name]),
                pooled=is_pooled,
            )
        )
    rows.append(AnovaRow("error", error_df, error_ss, error_ms, math.nan, math.nan, percent(error_pure), False))
    rows.append(
        AnovaRow("total", total_df, total_ss, total_ss / total_df, math.nan, math.nan, percent(total_ss), False)
    )
    return AnovaResult(
        rows=tuple(rows),
        pooling_rule=pooling_rule,
        warnings=tuple(warnings),
        lenth=lenth,
        observations=observations,
        replicates=replicates,
    )


def _ratio(numerator: float, denominator: float) -> float:
    if denominator > 0:
        return numerator / denominator
    return math.inf if numerator > 0 else math.nan
