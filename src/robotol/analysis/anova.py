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
(``AnovaResult.lenth``); contributions are then ``SS / SS_total``. How significance was judged is the typed field
``AnovaResult.significance_method`` ("f_test", "lenth" or "none").

The structure comes first: :func:`anova_model` builds an :class:`AnovaModel` from the design alone (the terms, their
degrees of freedom, the error DF, the named pooling, the unfitted two-factor interactions confounded with each
term), and checks it; :meth:`AnovaModel.fit` adds the numbers. Validation of a study uses the model, with no data.

The table is column-oriented (one read-only array or tuple per column, rows in order: the model terms, then error,
then total); ``rows`` and ``row()`` give row views. Column schema: docs/analysis.md.

Public names: ``AnovaModel``, ``anova_model``, ``AnovaRow``, ``AnovaResult``, ``RowKind``, ``anova``,
``AUTO_POOLING_RULE``, ``check_alpha``.
"""

from __future__ import annotations

import functools
import itertools
import math
import numbers
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
from scipy import special

from robotol.analysis._design import checked_factor_names, level_counts, level_table_array, run_values
from robotol.analysis.lenth import LenthResult, lenth_of_terms
from robotol.analysis.terms import Term, TermIndices, model_term, parse_term
from robotol.display import Displayed, frame_from_columns, readonly
from robotol.errors import DataFileError, DesignError, UnknownNameError
from robotol.options import SignificanceMethod

AUTO_POOLING_RULE = (
    "pool-up: terms pooled in increasing order of mean square until the error DF reach at least half of the total "
    "DF (Taguchi)"
)

RowKind = Literal["term", "error", "total"]
"""What a row of an ANOVA table is: a model term, the error (residual plus pooled terms) or the corrected total."""

SATURATED_WARNING = (
    "saturated design: no degrees of freedom left for error, so F and p are undefined; pool terms or "
    "judge significance by Lenth's pseudo standard error"
)
_LENTH_NOT_APPLIED = "Lenth's method not applied: it needs at least two single-DF terms of two-level factors"


@dataclass(frozen=True)
class AnovaRow:
    """One line of an ANOVA table (a view of one position of the table's columns).

    Attributes
    ----------
    source : display name: the term's name ("A", "AxB"), or "error", or "total"; for display only
    df : degrees of freedom
    ss : sum of squares
    ms : mean square ``ss / df`` (NaN when ``df`` is 0)
    f : ``ms / MS_error`` (NaN for pooled terms, error, total, and when no error DF remain)
    p : upper tail probability of ``f`` in the F(df, df_error) distribution (NaN where ``f`` is)
    contribution_percent : percent contribution from pure SS (NaN for pooled terms)
    pooled : whether the term was pooled into error
    term : the model term, or None for the error and total rows
    kind : "term", "error" or "total"
    """

    source: str
    df: int
    ss: float
    ms: float
    f: float
    p: float
    contribution_percent: float
    pooled: bool
    term: Term | None
    kind: RowKind


def _cell_ids(table: np.ndarray, counts: Sequence[int], term: TermIndices) -> tuple[np.ndarray, int]:
    if not term:
        return np.zeros(table.shape[0], dtype=np.int64), 1
    shape = tuple(counts[index] for index in term)
    return np.ravel_multi_index(tuple(table[:, index] for index in term), shape), math.prod(shape)


def _cell_average(matrix: np.ndarray, cell_ids: np.ndarray, cell_count: int) -> np.ndarray:
    """Replace each row of ``matrix`` (runs, k) by the mean of the rows in its cell."""
    indicator = np.zeros((cell_count, cell_ids.size))
    indicator[cell_ids, np.arange(cell_ids.size)] = 1.0
    sums = indicator @ matrix
    # Empty cells (possible for an unfitted interaction) are never indexed back; their 0/0 is harmless.
    with np.errstate(invalid="ignore", divide="ignore"):
        return (sums / indicator.sum(axis=1)[:, np.newaxis])[cell_ids]


def _projection(matrix: np.ndarray, table: np.ndarray, counts: Sequence[int], term: TermIndices) -> np.ndarray:
    """Project the columns of ``matrix`` (runs, k) on the space of ``term`` (inclusion-exclusion of cell means)."""
    result = np.zeros_like(matrix)
    for size in range(len(term) + 1):
        for subset in itertools.combinations(term, size):
            sign = -1.0 if (len(term) - size) % 2 else 1.0
            result += sign * _cell_average(matrix, *_cell_ids(table, counts, subset))
    return result


def _check_balanced(table: np.ndarray, counts: Sequence[int], term: Term) -> None:
    cell_ids, cell_count = _cell_ids(table, counts, term.factors)
    occupancy = np.bincount(cell_ids, minlength=cell_count)
    if occupancy.min() != occupancy.max():
        raise DesignError(
            f"term {term.name}: the design is not balanced for it (level combinations appear {int(occupancy.min())} "
            f"to {int(occupancy.max())} times); every combination must appear equally often"
        )


def _overlap(first: np.ndarray, second: np.ndarray) -> bool:
    return bool(np.abs(first.T @ second).max(initial=0.0) > 1e-9 * first.shape[0])


def _term_basis(table: np.ndarray, counts: Sequence[int], term: TermIndices) -> np.ndarray:
    cell_ids, cell_count = _cell_ids(table, counts, term)
    indicator = np.zeros((table.shape[0], cell_count))
    indicator[np.arange(table.shape[0]), cell_ids] = 1.0
    return _projection(indicator, table, counts, term)


def check_alpha(alpha: float) -> None:
    """Raise :class:`DesignError` unless ``alpha`` is a significance level strictly between 0 and 1."""
    if isinstance(alpha, bool) or not isinstance(alpha, numbers.Real) or not 0.0 < alpha < 1.0:
        raise DesignError(f"significance level alpha {alpha!r}: expected a number strictly between 0 and 1")


@dataclass(frozen=True, repr=False, eq=False)
class AnovaModel(Displayed):
    """The structure of an ANOVA, from the design alone: which terms are estimated, their DF, the error DF, aliases.

    Attributes
    ----------
    factor_names : one display name per factor, (factors,)
    level_counts : levels of each factor, (factors,)
    level_table : read-only int array (runs, factors), the 0-based levels of the design
    terms : the model terms: main effects in factor order, then the interactions as given
    df : degrees of freedom of each term, (terms,)
    pooled : the terms named to be pooled into error (before any automatic pooling), in model order
    replicates : observations per run

    ``aliases`` (computed on first use: it costs a basis per unfitted pair) gives, per term, the unfitted
    two-factor interactions confounded (fully or partly) with it.
    """

    factor_names: tuple[str, ...]
    level_counts: tuple[int, ...]
    level_table: np.ndarray
    terms: tuple[Term, ...]
    df: tuple[int, ...]
    pooled: tuple[Term, ...]
    replicates: int

    @functools.cached_property
    def aliases(self) -> tuple[tuple[Term, ...], ...]:
        """Per term (in model order), the unfitted two-factor interactions not orthogonal to it, in factor order."""
        table, counts = self.level_table, self.level_counts
        bases = [_term_basis(table, counts, term.factors) for term in self.terms]
        fitted = {term.factors for term in self.terms}
        found: list[list[Term]] = [[] for _ in self.terms]
        # One unfitted pair's basis at a time: memory stays that of the model's own bases.
        for pair in itertools.combinations(range(len(self.factor_names)), 2):
            if pair in fitted:
                continue
            other = _term_basis(table, counts, pair)
            for position, (term, basis) in enumerate(zip(self.terms, bases, strict=True)):
                if not set(pair) <= set(term.factors) and _overlap(basis, other):
                    found[position].append(model_term(pair, self.factor_names))
        return tuple(tuple(items) for items in found)

    @property
    def runs(self) -> int:
        """Number of runs of the design."""
        return int(self.level_table.shape[0])

    @property
    def observations(self) -> int:
        """Number of observations (runs x replicates)."""
        return self.runs * self.replicates

    @property
    def total_df(self) -> int:
        """DF of the corrected total: observations - 1."""
        return self.observations - 1

    @property
    def residual_df(self) -> int:
        """DF the model leaves unexplained (replicate scatter and unfitted effects)."""
        return self.total_df - sum(self.df)

    @property
    def error_df(self) -> int:
        """DF of the error: the residual plus the named pooled terms (automatic pooling can add more)."""
        return self.residual_df + sum(df for term, df in zip(self.terms, self.df, strict=True) if term in self.pooled)

    @property
    def saturated(self) -> bool:
        """Whether no DF are left for error (before automatic pooling)."""
        return self.error_df == 0

    def index(self, term: Term | str | Sequence[str]) -> int:
        """Position of ``term`` (a :class:`Term`, or a term as a user writes it) among ``terms``."""
        factors = parse_term(term, self.factor_names)
        for position, item in enumerate(self.terms):
            if item.factors == factors:
                return position
        names = ", ".join(item.name for item in self.terms)
        raise UnknownNameError(f"{_written(term)!r} is not a model term; terms: {names}")

    def df_of(self, term: Term | str | Sequence[str]) -> int:
        """Degrees of freedom of ``term``."""
        return self.df[self.index(term)]

    def aliases_of(self, term: Term | str | Sequence[str]) -> tuple[Term, ...]:
        """The unfitted two-factor interactions confounded with ``term`` (empty when it is clear of them)."""
        return self.aliases[self.index(term)]

    def fit(self, values: np.ndarray, *, auto_pool: bool = False, alpha: float = 0.05) -> AnovaResult:
        """The ANOVA of ``values`` (runs,) or (runs, replicates) with this model; see :func:`anova`."""
        check_alpha(alpha)
        data = run_values(values, self.runs)
        if data.shape[1] != self.replicates:
            raise DesignError(
                f"values with {data.shape[1]} replicates per run for a model of {self.replicates}; build the model "
                "with replicates= the values' count"
            )
        return _fit(self, data, auto_pool, alpha)

    def _summary_lines(self) -> list[str]:
        lines = [
            f"AnovaModel: {self.runs} runs x {self.replicates}, {len(self.terms)} terms, "
            f"{sum(self.df)} model DF, error DF {self.error_df} of {self.total_df}"
        ]
        for term, degrees, aliased in zip(self.terms, self.df, self.aliases, strict=True):
            pooled = " (pooled)" if term in self.pooled else ""
            with_ = f"; aliased with {', '.join(item.name for item in aliased)}" if aliased else ""
            lines.append(f"  {term.name}: {degrees} DF{pooled}{with_}")
        return lines

    def to_frame(self) -> Any:
        """One row per term: ``term`` (display name), ``order``, ``df``, ``pooled``, ``aliased_with`` (names)."""
        return frame_from_columns(
            "AnovaModel.to_frame",
            {
                "term": [term.name for term in self.terms],
                "order": [term.order for term in self.terms],
                "df": list(self.df),
                "pooled": [term in self.pooled for term in self.terms],
                "aliased_with": [", ".join(item.name for item in aliased) for aliased in self.aliases],
            },
            {},
        )

    def to_dict(self) -> dict[str, Any]:
        """The model as JSON-ready data (terms as lists of 0-based factor indices)."""
        return {
            "factor_names": list(self.factor_names),
            "level_table": self.level_table.tolist(),
            "interactions": [list(term.factors) for term in self.terms if term.order > 1],
            "pooled": [list(term.factors) for term in self.pooled],
            "replicates": self.replicates,
        }

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> AnovaModel:
        """Rebuild the model from :meth:`to_dict` data (it is built again from the design, so it is checked)."""
        names = [str(name) for name in data["factor_names"]]
        return anova_model(
            np.array(data["level_table"], dtype=np.int64),
            names,
            [model_term(term, names) for term in data["interactions"]],
            pool=[model_term(term, names) for term in data["pooled"]],
            replicates=int(data["replicates"]),
        )


def _written(term: Term | str | Sequence[str]) -> str:
    if isinstance(term, Term):
        return term.name
    return term if isinstance(term, str) else "*".join(str(part) for part in term)


def anova_model(
    level_table: np.ndarray,
    factor_names: Sequence[str],
    interactions: Sequence[Term | str | Sequence[str]] = (),
    pool: Sequence[Term | str | Sequence[str]] = (),
    *,
    replicates: int = 1,
) -> AnovaModel:
    """The ANOVA model of a design: main effects of every factor and the chosen interactions, checked.

    Parameters
    ----------
    level_table : int array (runs, factors)
        0-based level of each factor in each run.
    factor_names : sequence of str, (factors,)
        One unique name per column.
    interactions : sequence of terms
        Interactions to fit: :class:`Term` objects, ``"AxB"`` / ``"AxBxC"`` text or sequences of factor names.
    pool : sequence of terms
        Terms (main effects or fitted interactions) to pool into error.
    replicates : int
        Observations per run the model will be fitted to.

    Raises
    ------
    DesignError
        Unbalanced or aliased terms, more model DF than the design has, every term pooled, bad shapes.
    UnknownNameError
        An interaction or pooled term names an unknown factor or term.
    """
    table = level_table_array(level_table)
    names = checked_factor_names(factor_names, table.shape[1])
    counts = level_counts(table)
    if isinstance(replicates, bool) or not isinstance(replicates, numbers.Integral) or replicates < 1:
        raise DesignError(f"replicates {replicates!r}: expected a whole number >= 1")
    terms: list[Term] = [model_term((index,), names) for index in range(len(names))]
    for interaction in interactions:
        term = model_term(parse_term(interaction, names), names)
        if term.order < 2:
            raise DesignError(
                f"interaction {_written(interaction)!r} names one factor; main effects are always in the model"
            )
        if term in terms:
            raise DesignError(f"interaction {term.name} is given twice")
        terms.append(term)
    for term in terms:
        _check_balanced(table, counts, term)
    bases = [_term_basis(table, counts, term.factors) for term in terms]
    for (first, first_basis), (second, second_basis) in itertools.combinations(zip(terms, bases, strict=True), 2):
        if _overlap(first_basis, second_basis):
            raise DesignError(
                f"terms {first.name} and {second.name} are aliased (confounded) in this design; drop one of them"
            )
    degrees = tuple(math.prod(counts[index] - 1 for index in term.factors) for term in terms)
    total_df = table.shape[0] * int(replicates) - 1
    if total_df - sum(degrees) < 0:
        raise DesignError(f"the model has {sum(degrees)} DF but the design only {total_df}; drop terms")

    pooled_factors = {parse_term(item, names) for item in pool}
    model_factors = [term.factors for term in terms]
    unknown = sorted(model_term(factors, names).name for factors in pooled_factors if factors not in model_factors)
    if unknown:
        listed = ", ".join(term.name for term in terms)
        raise UnknownNameError(f"cannot pool {unknown[0]!r}: not a model term; terms: {listed}")
    if len(pooled_factors) == len(terms):
        raise DesignError("every term would be pooled; keep at least one")
    pooled = tuple(term for term in terms if term.factors in pooled_factors)

    return AnovaModel(
        factor_names=names,
        level_counts=counts,
        level_table=table,
        terms=tuple(terms),
        df=degrees,
        pooled=pooled,
        replicates=int(replicates),
    )


def _pool_up(model: AnovaModel, mean_squares: Sequence[float], pooled: set[int], error_df: int) -> set[int]:
    chosen = set(pooled)
    candidates = sorted(
        (index for index in range(len(model.terms)) if index not in chosen), key=mean_squares.__getitem__
    )
    for index in candidates:
        if 2 * error_df >= model.total_df or len(chosen) >= len(model.terms) - 1:
            break
        chosen.add(index)
        error_df += model.df[index]
    return chosen


def _fit(model: AnovaModel, data: np.ndarray, auto_pool: bool, alpha: float) -> AnovaResult:
    table, counts, terms = model.level_table, model.level_counts, model.terms
    replicates = data.shape[1]
    means = data.mean(axis=1)
    grand = data.mean()
    total_ss = float(np.sum((data - grand) ** 2))
    total_df = model.total_df
    projections = np.concatenate(
        [_projection(means[:, np.newaxis], table, counts, term.factors) for term in terms], axis=1
    )
    sums = (replicates * np.sum(projections**2, axis=0)).tolist()
    degrees = model.df
    # Rounding can leave a residual of -1e-15 in a saturated design; anything below that scale is zero.
    residual_ss = max(total_ss - sum(sums), 0.0)
    mean_squares = [value / df for value, df in zip(sums, degrees, strict=True)]

    pooled = {position for position, term in enumerate(terms) if term in model.pooled}
    rule_parts = [f"named terms pooled: {', '.join(term.name for term in model.pooled)}"] if pooled else []
    if auto_pool:
        before = set(pooled)
        pooled = _pool_up(model, mean_squares, pooled, model.error_df)
        added = [term.name for position, term in enumerate(terms) if position in pooled and position not in before]
        rule_parts.append(f"{AUTO_POOLING_RULE}; pooled: {', '.join(added) if added else 'none'}")
    pooling_rule = "; ".join(rule_parts) if rule_parts else "no pooling"

    error_df = model.residual_df + sum(degrees[position] for position in pooled)
    error_ss = residual_ss + sum(sums[position] for position in pooled)
    warnings: list[str] = []
    lenth = None
    method: SignificanceMethod = "f_test"
    unpooled = [position for position in range(len(terms)) if position not in pooled]
    if error_df > 0:
        error_ms = error_ss / error_df
        unpooled_df = sum(degrees[position] for position in unpooled)
        pure = {position: sums[position] - degrees[position] * error_ms for position in unpooled}
        error_pure = error_ss + unpooled_df * error_ms
    else:
        error_ms = math.nan
        pure = {position: sums[position] for position in unpooled}
        error_pure = error_ss
        warnings.append(SATURATED_WARNING)
        lenth = lenth_of_terms(table, counts, [terms[position] for position in unpooled], means, alpha)
        if lenth is None:
            method = "none"
            warnings.append(_LENTH_NOT_APPLIED)
        else:
            method = "lenth"
            if lenth.note:
                warnings.append(lenth.note)

    def percent(value: float) -> float:
        return 100.0 * value / total_ss if total_ss > 0 else math.nan

    f_values, p_values, contributions = [], [], []
    for position in range(len(terms)):
        is_pooled = position in pooled
        f_value = math.nan if is_pooled or error_df == 0 else _ratio(mean_squares[position], error_ms)
        p_value = math.nan if math.isnan(f_value) else float(special.fdtrc(degrees[position], error_df, f_value))
        f_values.append(f_value)
        p_values.append(p_value)
        contributions.append(math.nan if is_pooled else percent(pure[position]))
    return AnovaResult(
        model=model,
        source=(*(term.name for term in terms), "error", "total"),
        kind=_row_kinds(len(terms)),
        term=(*terms, None, None),
        df=readonly([*degrees, error_df, total_df], dtype=np.int64),
        ss=readonly([*sums, error_ss, total_ss]),
        ms=readonly([*mean_squares, error_ms, total_ss / total_df]),
        f=readonly([*f_values, math.nan, math.nan]),
        p=readonly([*p_values, math.nan, math.nan]),
        contribution_percent=readonly([*contributions, percent(error_pure), percent(total_ss)]),
        pooled=readonly([position in pooled for position in range(len(terms))] + [False, False], dtype=bool),
        pooling_rule=pooling_rule,
        warnings=tuple(warnings),
        lenth=lenth,
        significance_method=method,
    )


_COLUMNS = ("source", "df", "ss", "ms", "f", "p", "contribution_percent", "pooled")


@dataclass(frozen=True, repr=False, eq=False)
class AnovaResult(Displayed):
    """An ANOVA table, column-oriented: one entry per row in every column (the model terms, then error, total).

    Attributes
    ----------
    model : the :class:`AnovaModel` fitted (terms, DF, aliases)
    source : display name of each row ("A", "AxB", ..., "error", "total"); for display only
    kind : "term", "error" or "total" per row
    term : the model term of each row (None for error and total)
    df : int array, degrees of freedom
    ss : sums of squares (in the squared unit of the analysed values: dB^2 for an S/N)
    ms : mean squares ``ss / df`` (NaN when ``df`` is 0)
    f : ``ms / MS_error`` (NaN for pooled terms, error, total, and when no error DF remain)
    p : upper tail probability of ``f`` in F(df, df_error) (NaN where ``f`` is)
    contribution_percent : percent contribution from pure SS (NaN for pooled terms)
    pooled : bool array, whether the term was pooled into error
    pooling_rule : the pooling applied, in words
    warnings : notes on the analysis (saturated design, Lenth not applicable, ...), for the reader
    lenth : Lenth's analysis of the unpooled single-DF effects when significance is judged by it, else None
    significance_method : how :meth:`significant` judges: "f_test", "lenth" or "none"
    zero_error : whether the error SS was found zero to rounding (then F and p are not given)
    """

    model: AnovaModel
    source: tuple[str, ...]
    kind: tuple[RowKind, ...]
    term: tuple[Term | None, ...]
    df: np.ndarray
    ss: np.ndarray
    ms: np.ndarray
    f: np.ndarray
    p: np.ndarray
    contribution_percent: np.ndarray
    pooled: np.ndarray
    pooling_rule: str
    warnings: tuple[str, ...]
    lenth: LenthResult | None
    significance_method: SignificanceMethod
    zero_error: bool = False

    @property
    def observations(self) -> int:
        """Number of observations (runs x replicates)."""
        return self.model.observations

    @property
    def replicates(self) -> int:
        """Observations per run."""
        return self.model.replicates

    def _row(self, position: int) -> AnovaRow:
        return AnovaRow(
            source=self.source[position],
            df=int(self.df[position]),
            ss=_scalar(self.ss[position]),
            ms=_scalar(self.ms[position]),
            f=_scalar(self.f[position]),
            p=_scalar(self.p[position]),
            contribution_percent=_scalar(self.contribution_percent[position]),
            pooled=bool(self.pooled[position]),
            term=self.term[position],
            kind=self.kind[position],
        )

    @property
    def rows(self) -> tuple[AnovaRow, ...]:
        """Every row as an :class:`AnovaRow`: the model terms in order, then error and total."""
        return tuple(self._row(position) for position in range(len(self.source)))

    @property
    def term_rows(self) -> tuple[AnovaRow, ...]:
        """The rows of the model terms (without error and total)."""
        return tuple(self._row(position) for position, kind in enumerate(self.kind) if kind == "term")

    @property
    def error(self) -> AnovaRow:
        """The error row (residual plus pooled terms)."""
        return self._row(self.kind.index("error"))

    @property
    def total(self) -> AnovaRow:
        """The total row (corrected total SS, observations - 1 DF)."""
        return self._row(self.kind.index("total"))

    def row(self, key: Term | str | Sequence[str]) -> AnovaRow:
        """The row of a term (a :class:`Term`, or as a user writes it: ``"AxB"``, ``["A", "B"]``), or of
        ``"error"`` / ``"total"`` given as text; raises ``UnknownNameError`` listing the rows otherwise."""
        if isinstance(key, str) and key in self.source:
            return self._row(self.source.index(key))
        try:
            return self._row(self.model.index(key))
        except (UnknownNameError, DesignError):
            raise UnknownNameError(f"no ANOVA row {_written(key)!r}; rows: {', '.join(self.source)}") from None

    def significant_terms(self, alpha: float = 0.05) -> tuple[Term, ...]:
        """Unpooled terms with ``p < alpha``, or, when judged by Lenth's method, the ones it finds significant."""
        check_alpha(alpha)
        # The model terms are the first rows, in model order; the Lenth effects are the unpooled ones, in that order.
        terms = self.model.terms
        unpooled = [term for term, pooled in zip(terms, self.pooled[: len(terms)], strict=True) if not pooled]
        if self.significance_method == "lenth" and self.lenth is not None:
            return tuple(term for term, flag in zip(unpooled, self.lenth.significant, strict=True) if flag)
        if self.significance_method == "none":
            return ()
        p_values = self.p[: len(terms)]
        return tuple(
            term
            for term, pooled, p_value in zip(terms, self.pooled[: len(terms)], p_values, strict=True)
            if not pooled and p_value < alpha
        )

    def significant(self, alpha: float = 0.05) -> tuple[str, ...]:
        """Display names of :meth:`significant_terms`."""
        return tuple(term.name for term in self.significant_terms(alpha))

    def _summary_lines(self) -> list[str]:
        judged = {"f_test": "F test", "lenth": "Lenth's method", "none": "no significance test"}
        lines = [
            f"AnovaResult: {self.observations} observations, {len(self.model.terms)} terms, error DF "
            f"{self.error.df}; significance by {judged[self.significance_method]}",
            f"  {'source':<14} {'df':>3} {'ss':>11} {'f':>9} {'p':>9} {'contrib %':>9}",
        ]
        for row in self.rows:
            pooled = "  pooled" if row.pooled else ""
            lines.append(
                f"  {row.source[:14]:<14} {row.df:>3} {row.ss:>11.5g} {row.f:>9.4g} {row.p:>9.3g} "
                f"{row.contribution_percent:>9.2f}{pooled}"
            )
        significant = self.significant()
        lines.append(f"  significant: {', '.join(significant) if significant else 'none'}")
        return lines

    def to_frame(self) -> Any:
        """One row per table row: ``source``, ``kind``, ``order``, ``df``, ``ss``, ``ms``, ``f``, ``p``,
        ``contribution`` (unit "%"), ``pooled`` (schema in docs/analysis.md)."""
        return frame_from_columns(
            "AnovaResult.to_frame",
            {
                "source": list(self.source),
                "kind": list(self.kind),
                "order": [0 if term is None else term.order for term in self.term],
                "df": self.df,
                "ss": self.ss,
                "ms": self.ms,
                "f": self.f,
                "p": self.p,
                "contribution": self.contribution_percent,
                "pooled": self.pooled,
            },
            {"contribution": "%"},
        )

    def to_dict(self) -> dict[str, Any]:
        """The table as JSON-ready data: ``rows`` (one mapping per row), the notes, Lenth's analysis, the model."""
        lenth = None
        if self.lenth is not None:
            lenth = {name: getattr(self.lenth, name) for name in LenthResult.__dataclass_fields__}
            lenth = {key: value.tolist() if isinstance(value, np.ndarray) else value for key, value in lenth.items()}
        return {
            "rows": [{name: getattr(row, name) for name in _COLUMNS} for row in self.rows],
            "pooling_rule": self.pooling_rule,
            "warnings": list(self.warnings),
            "lenth": lenth,
            "observations": self.observations,
            "replicates": self.replicates,
            "significance_method": self.significance_method,
            "zero_error": self.zero_error,
            "model": self.model.to_dict(),
        }

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> AnovaResult:
        """Read :meth:`to_dict` data back (also its strict-JSON form: ``null`` for NaN, ``"inf"`` for infinity)."""
        if "model" not in data:
            raise DataFileError(
                "ANOVA data without its model (written by a robotol before typed terms): run the study again"
            )
        model = AnovaModel.from_dict(data["model"])
        rows = data["rows"]
        if len(rows) != len(model.terms) + 2:
            raise DesignError(f"ANOVA data: {len(rows)} rows for a model of {len(model.terms)} terms (+ error, total)")
        lenth = None
        if data["lenth"] is not None:
            entry = data["lenth"]
            lenth = LenthResult(
                sources=tuple(entry["sources"]),
                effects=readonly([_number(value) for value in entry["effects"]]),
                pseudo_standard_error=_number(entry["pseudo_standard_error"]),
                t_ratios=readonly([_number(value) for value in entry["t_ratios"]]),
                margin_of_error=_number(entry["margin_of_error"]),
                simultaneous_margin_of_error=_number(entry["simultaneous_margin_of_error"]),
                significant=tuple(bool(value) for value in entry["significant"]),
                alpha=_number(entry["alpha"]),
                zero_effects=int(entry["zero_effects"]),
                note=str(entry["note"]),
            )

        def column(name: str) -> np.ndarray:
            return readonly([_number(row[name]) for row in rows])

        return cls(
            model=model,
            source=tuple(str(row["source"]) for row in rows),
            kind=_row_kinds(len(model.terms)),
            term=(*model.terms, None, None),
            df=readonly([int(row["df"]) for row in rows], dtype=np.int64),
            ss=column("ss"),
            ms=column("ms"),
            f=column("f"),
            p=column("p"),
            contribution_percent=column("contribution_percent"),
            pooled=readonly([bool(row["pooled"]) for row in rows], dtype=bool),
            pooling_rule=str(data["pooling_rule"]),
            warnings=tuple(str(item) for item in data["warnings"]),
            lenth=lenth,
            significance_method=data["significance_method"],
            zero_error=bool(data["zero_error"]),
        )


def _row_kinds(terms: int) -> tuple[RowKind, ...]:
    term: RowKind = "term"
    return (*((term,) * terms), "error", "total")


def _scalar(value: float) -> float:
    # NaN as the one math.nan object, so that rows with the same (NaN) F compare equal, as their fields read.
    number = float(value)
    return math.nan if math.isnan(number) else number


def _number(value: Any) -> float:
    """A float from JSON data: ``None`` is NaN, ``"inf"`` / ``"-inf"`` the infinities."""
    return math.nan if value is None else float(value)


def anova(
    level_table: np.ndarray,
    values: np.ndarray,
    factor_names: Sequence[str],
    interactions: Sequence[Term | str | Sequence[str]] = (),
    *,
    pool: Sequence[Term | str | Sequence[str]] = (),
    auto_pool: bool = False,
    alpha: float = 0.05,
) -> AnovaResult:
    """ANOVA of a balanced design with main effects of every factor and the chosen interactions.

    The model is :func:`anova_model` of the design (with the values' replicate count), fitted to ``values``.

    Parameters
    ----------
    level_table : int array (runs, factors)
        0-based level of each factor in each run.
    values : array (runs,) or (runs, replicates)
        One value per run (for example the per-case S/N) or replicated raw responses.
    factor_names, interactions, pool
        The factor names, the interactions to fit and the terms to pool, as in :func:`anova_model`.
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
    data = run_values(values, table.shape[0])
    model = anova_model(table, names, interactions, pool, replicates=data.shape[1])
    return _fit(model, data, auto_pool, alpha)


def _ratio(numerator: float, denominator: float) -> float:
    if denominator > 0:
        return numerator / denominator
    return math.inf if numerator > 0 else math.nan
