"""The best way to tighten k factors (the paper's "Choice 1-4"), by evaluating tolerance sets directly.

A *tightened set* puts some factors at their tightest candidate tolerance and every other factor at its loosest
(for a factor of more than two levels, "tightened" is its tightest level); the *reference* is the set with none
tightened, every factor loosest. For k = 1 .. F the best set of k factors is the one of highest S/N (by the
analysed estimator, aggregated over poses as the analysis is); sets within the tie tolerance of it are reported
with it (the paper's "Case 5 or 9").

Where the inner design holds every such set as a case (a full factorial), the sets are read from its cases: the
paper's procedure, unchanged (:func:`robotol.analysis.best_tightening` on the same cases). An orthogonal array
holds few of them (and perhaps no all-loose case), and picking among its runs is meaningless for a designer; so
then the sets are evaluated directly. With F <= ``EXHAUSTIVE_LIMIT`` factors every one of the 2^F sets is ranked
by the analytic estimator (first order, one Jacobian per pose for all of them) and the best few per k
(``SHORTLIST``, and any within ``SCREEN_MARGIN_DB`` of the best) are confirmed by the analysed estimator; with
more factors a greedy forward selection (tighten one more factor at a time, chosen the same way) replaces the
exhaustive ranking. Monte Carlo is evaluated at the reported sets only when that costs at most
``MONTECARLO_BUDGET`` kinematics evaluations. The :class:`TighteningBasis` states which method was used, in
words, for the report.

The search never evaluates the robot itself: like the ``func`` of :func:`scipy.stats.sobol_indices`, the caller
passes ``evaluate`` (a :data:`SetEvaluation`), which maps tolerance sets, as 0-based levels (m, F), to their S/N
(m,) by a named estimator. The study pipeline builds it on :mod:`robotol.evaluate`; a test can pass a closed form.

Public names: ``TightenedSet``, ``DirectTighteningChoice``, ``TighteningBasis``, ``SetEvaluation``,
``direct_tightening``, ``tight_and_loose_levels``, ``EXHAUSTIVE_LIMIT``, ``SHORTLIST``, ``SCREEN_MARGIN_DB``,
``MONTECARLO_BUDGET``.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from robotol.analysis._design import level_table_array
from robotol.analysis.improvement import percent_improvement
from robotol.analysis.tightening import TighteningChoice
from robotol.errors import DesignError, RobotolError

if TYPE_CHECKING:
    from robotol.design.factors import ToleranceFactor
from robotol.options import ESTIMATORS

EXHAUSTIVE_LIMIT = 12
"""Up to this many factors every one of the 2^F tightened sets is ranked; beyond it, greedy forward selection."""
SHORTLIST = 4
"""Sets per k, best by the analytic ranking, that the analysed estimator confirms (plus those within the margin)."""
SCREEN_MARGIN_DB = 0.1
"""Sets within this many dB of the analytic best of their k are confirmed too (a first-order ranking can swap
near neighbours)."""
MAX_SHORTLIST = 32
MONTECARLO_BUDGET = 2_000_000
"""Monte Carlo runs at directly evaluated sets only if that costs at most this many kinematics evaluations."""

SetEvaluation = Callable[[str, np.ndarray], tuple[np.ndarray, int]]
"""``evaluate(estimator, levels) -> (sn, evaluations)``: the S/N (m,) of m tolerance sets by ``estimator``
(``"taguchi"``, ``"montecarlo"`` or ``"analytic"``), aggregated over poses as the analysis is, and the number of
kinematics evaluations that cost (reported in :attr:`TighteningBasis.evaluations`). Set i puts factor j at its
candidate tolerance ``factors[j].tolerances[levels[i, j]]``; ``levels`` is an int array (m, F). Each set is asked
for at most once per estimator."""


@dataclass(frozen=True)
class TightenedSet:
    """One tolerance set: the ``tightened`` factors at their tightest tolerance, the others at their loosest.

    Attributes
    ----------
    tightened : tuple of str
        Names of the tightened factors, in factor order (for the best-levels set: the factors not at their
        loosest level).
    levels : tuple of int
        0-based level of every factor.
    case : int or None
        0-based case of the inner design at exactly these levels, ``None`` if the design has no such case.
    direct : bool
        True when the S/N values were evaluated directly for this set (not read from a case of the design).
    sn : tuple of (float or None)
        S/N aggregated over poses, dB, by each estimator of :attr:`TighteningBasis.estimators` (``None``: not
        evaluated).
    predicted_sn : float
        The additive model of the analysis (its significant terms, fitted on the design's cases) at these levels,
        dB; NaN where the model cannot be evaluated there.
    """

    tightened: tuple[str, ...]
    levels: tuple[int, ...]
    case: int | None
    direct: bool
    sn: tuple[float | None, ...]
    predicted_sn: float


@dataclass(frozen=True)
class DirectTighteningChoice(TighteningChoice):
    """The best set(s) of ``tightened_count`` factors, with how each was obtained.

    The inherited fields keep their meaning: ``cases`` are the 0-based design cases among ``sets`` (all of them
    when the design holds every set, as a full factorial does), ``factors`` the tightened names of each set in
    ``sets``, ``sn`` the S/N of the best set by :attr:`TighteningBasis.chosen_by`, and the percentages are
    against :attr:`TighteningBasis.reference`.

    Attributes
    ----------
    sets : tuple of TightenedSet
        The best set and those tied with it, best first.
    """

    sets: tuple[TightenedSet, ...] = ()


@dataclass(frozen=True)
class TighteningBasis:
    """How the tightening choices were obtained.

    Attributes
    ----------
    method : {"design", "exhaustive", "greedy"}
        ``"design"``: read from the cases of the inner design (it holds every set); ``"exhaustive"``: every set
        ranked by direct evaluation; ``"greedy"``: forward selection by direct evaluation.
    description : str
        The method in one sentence, for the report.
    chosen_by : str
        The estimator whose S/N picks the best set of each k.
    estimators : tuple of str
        The estimators of :attr:`TightenedSet.sn`, in order.
    reference : TightenedSet
        Every factor at its loosest tolerance.
    best_levels : TightenedSet
        Every factor at the best level of the response table (the confirmation run of the additive model).
    ranked : int
        Number of tolerance sets whose S/N was compared.
    evaluations : int
        Kinematics evaluations made for the direct evaluations (0 for ``"design"``).
    """

    method: str
    description: str
    chosen_by: str
    estimators: tuple[str, ...]
    reference: TightenedSet
    best_levels: TightenedSet
    ranked: int
    evaluations: int


def tight_and_loose_levels(factors: Sequence[ToleranceFactor]) -> tuple[np.ndarray, np.ndarray]:
    """The 0-based level of the smallest and of the largest candidate tolerance of every factor, (F,) each."""
    tight = np.array([int(np.argmin(factor.tolerances)) for factor in factors], dtype=int)
    loose = np.array([int(np.argmax(factor.tolerances)) for factor in factors], dtype=int)
    return tight, loose


class _Values:
    """S/N of tolerance sets by estimator, from the design's cases or evaluated (each set at most once)."""

    def __init__(self, evaluate: SetEvaluation) -> None:
        self.evaluate = evaluate
        self.cache: dict[tuple[str, tuple[int, ...]], float] = {}
        self.evaluations = 0

    def get(self, estimator: str, levels: np.ndarray) -> np.ndarray:
        keys = [tuple(int(level) for level in row) for row in levels]
        missing = [key for key in dict.fromkeys(keys) if (estimator, key) not in self.cache]
        if missing:
            values, evaluations = self.evaluate(estimator, np.array(missing, dtype=int))
            self.evaluations += int(evaluations)
            for key, value in zip(missing, np.asarray(values, dtype=float), strict=True):
                self.cache[(estimator, key)] = float(value)
        return np.array([self.cache[(estimator, key)] for key in keys])


def _subset_masks(count: int) -> np.ndarray:
    """Every subset of ``count`` factors as a boolean mask (2^count, count), in binary counting order."""
    numbers = np.arange(2**count, dtype=np.int64)
    return ((numbers[:, np.newaxis] >> np.arange(count)) & 1).astype(bool)


def _shortlist(values: np.ndarray, order_keys: np.ndarray) -> np.ndarray:
    """Indices of the sets to confirm: the best ``SHORTLIST`` and any within the margin, best first."""
    order = np.lexsort((order_keys, -values))
    within = int(np.sum(values >= values[order[0]] - SCREEN_MARGIN_DB))
    return order[: min(max(SHORTLIST, within), MAX_SHORTLIST)]


def direct_tightening(
    factors: Sequence[ToleranceFactor],
    design_levels: np.ndarray,
    design_sn: Mapping[str, np.ndarray],
    *,
    chooser: str,
    estimators: Sequence[str],
    evaluate: SetEvaluation,
    montecarlo_cost: int | None,
    predict: Callable[[np.ndarray], np.ndarray],
    best_levels: np.ndarray,
    tie_tolerance: float,
    exhaustive_limit: int = EXHAUSTIVE_LIMIT,
) -> tuple[tuple[DirectTighteningChoice, ...], TighteningBasis]:
    """The best tightened set for each k = 1 .. F, from the design's cases or by direct evaluation.

    Parameters
    ----------
    factors : the F tolerance factors
    design_levels : int array (cases, F), 0-based levels of the inner design
    design_sn : the aggregated S/N (cases,) of the design's cases, by estimator (every estimator the study ran)
    chooser : the estimator whose S/N picks the best sets (the analysed one)
    estimators : the estimators the study ran (reported at every set where cheap)
    evaluate : evaluates sets directly (see :data:`SetEvaluation`); must accept ``"analytic"`` even if the study
        did not run it
    montecarlo_cost : kinematics evaluations of one Monte Carlo set (samples x poses), ``None`` without Monte Carlo
    predict : the additive model, 0-based levels (m, F) -> S/N (m,)
    best_levels : int array (F,), the response table's best level of every factor
    tie_tolerance : sets within this many dB of the best are reported with it
    exhaustive_limit : direct evaluation ranks all 2^F sets up to this many factors, else selects greedily
    """
    names = tuple(factor.name for factor in factors)
    count = len(names)
    levels = _checked_inputs(factors, design_levels, design_sn, chooser, estimators, best_levels, tie_tolerance)
    tight, loose = tight_and_loose_levels(factors)
    case_of: dict[tuple[int, ...], int] = {}
    for index, row in enumerate(levels):
        case_of.setdefault(tuple(int(level) for level in row), index)
    values = _Values(evaluate)
    # Read S/N from the design where it holds every set (a full factorial: exactly the paper's procedure).
    in_design = 2**count <= levels.shape[0] and all(
        tuple(int(level) for level in np.where(mask, tight, loose)) in case_of for mask in _subset_masks(count)
    )

    def level_rows(masks: np.ndarray) -> np.ndarray:
        return np.where(masks, tight, loose).astype(int)

    def from_design(estimator: str, rows: np.ndarray) -> np.ndarray:
        return np.asarray(design_sn[estimator])[[case_of[tuple(int(level) for level in row)] for row in rows]]

    used_chooser = chooser
    note = ""
    if in_design:
        method = "design"
        masks = _subset_masks(count)
        rows = level_rows(masks)
        score = from_design(chooser, rows)
        cases = np.array([case_of[tuple(int(level) for level in row)] for row in rows])
        ranked = masks.shape[0]
        selected = []
        for size in range(1, count + 1):
            members = np.flatnonzero(masks.sum(axis=1) == size)
            order = members[np.lexsort((cases[members], -score[members]))]
            selected.append((masks[order], score[order]))
    else:
        method = "exhaustive" if count <= exhaustive_limit else "greedy"
        if chooser == "montecarlo" and (
            montecarlo_cost is None or montecarlo_cost * count * SHORTLIST > MONTECARLO_BUDGET
        ):
            used_chooser = "taguchi" if "taguchi" in estimators else "analytic"
            note = f" (Monte Carlo would cost too much at every candidate set: {used_chooser} picks instead)"
        selected = []
        ranked = 0

        def confirm(candidates: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
            nonlocal ranked
            rows = level_rows(candidates)
            screen = values.get("analytic", rows)
            keys = candidates @ (1 << np.arange(count, dtype=np.int64))
            ranked += candidates.shape[0]
            if used_chooser == "analytic":
                order = np.lexsort((keys, -screen))
                return candidates[order], screen[order]
            short = _shortlist(screen, keys)
            score = values.get(used_chooser, rows[short])
            order = np.lexsort((keys[short], -score))
            return candidates[short][order], score[order]

        if method == "exhaustive":
            masks = _subset_masks(count)
            sizes = masks.sum(axis=1)
            for size in range(1, count + 1):
                selected.append(confirm(masks[sizes == size]))
        else:
            current = np.zeros(count, dtype=bool)
            for _ in range(count):
                free = np.flatnonzero(~current)
                candidates = np.repeat(current[np.newaxis, :], free.size, axis=0)
                candidates[np.arange(free.size), free] = True
                chosen = confirm(candidates)
                selected.append(chosen)
                current = chosen[0][0]

    # The reported sets: reference, best of each k with its ties, and the best levels.
    best_sets = []
    for masks_k, score_k in selected:
        tied = masks_k[score_k >= score_k[0] - tie_tolerance]
        best_sets.append((tied, float(score_k[0])))
    reported_rows = [level_rows(np.zeros((1, count), dtype=bool))]
    reported_rows += [level_rows(tied) for tied, _ in best_sets]
    reported_rows.append(np.asarray(best_levels, dtype=int).reshape(1, count))
    every_row = np.concatenate(reported_rows)
    shown = tuple(name for name in ESTIMATORS if name in estimators or name == "analytic")
    unique_rows = len({tuple(int(level) for level in row) for row in every_row})
    montecarlo_ok = montecarlo_cost is not None and (in_design or montecarlo_cost * unique_rows <= MONTECARLO_BUDGET)
    try:
        predicted_all = np.asarray(predict(every_row), dtype=float)
    except RobotolError:
        predicted_all = np.full(every_row.shape[0], np.nan)

    def make_set(row: np.ndarray, predicted: float, *, direct: bool) -> TightenedSet:
        key = tuple(int(level) for level in row)
        sn: list[float | None] = []
        for name in shown:
            if not direct:
                sn.append(float(from_design(name, row[np.newaxis, :])[0]) if name in design_sn else None)
            elif name == "montecarlo" and not montecarlo_ok:
                sn.append(None)
            else:
                sn.append(float(values.get(name, row[np.newaxis, :])[0]))
        return TightenedSet(
            tightened=tuple(names[column] for column in np.flatnonzero(row != loose)),
            levels=key,
            case=case_of.get(key),
            direct=direct,
            sn=tuple(sn),
            predicted_sn=float(predicted),
        )

    reference = make_set(every_row[0], predicted_all[0], direct=not in_design)
    position = 1
    reference_sn = reference.sn[shown.index(used_chooser)]
    choices = []
    for size, (tied, best_sn) in enumerate(best_sets, start=1):
        rows = level_rows(tied)
        sets = tuple(
            make_set(row, predicted_all[position + index], direct=not in_design) for index, row in enumerate(rows)
        )
        position += rows.shape[0]
        improvement = percent_improvement(np.array([reference_sn, best_sn]), 0)
        choices.append(
            DirectTighteningChoice(
                tightened_count=size,
                cases=tuple(item.case for item in sets if item.case is not None),
                factors=tuple(item.tightened for item in sets),
                sn=best_sn,
                paper_percent=float(improvement.paper_percent[1]),
                rms_reduction_percent=float(improvement.rms_reduction_percent[1]),
                sets=sets,
            )
        )
    best_row = every_row[-1]
    best_case = case_of.get(tuple(int(level) for level in best_row))
    best = make_set(best_row, predicted_all[-1], direct=best_case is None)
    description = _describe(method, count, ranked, used_chooser, note, montecarlo_ok, "montecarlo" in estimators)
    basis = TighteningBasis(
        method=method,
        description=description,
        chosen_by=used_chooser,
        estimators=shown,
        reference=reference,
        best_levels=best,
        ranked=int(ranked),
        evaluations=int(values.evaluations),
    )
    return tuple(choices), basis


def _checked_inputs(
    factors: Sequence[ToleranceFactor],
    design_levels: np.ndarray,
    design_sn: Mapping[str, np.ndarray],
    chooser: str,
    estimators: Sequence[str],
    best_levels: np.ndarray,
    tie_tolerance: float,
) -> np.ndarray:
    """The design's level table, checked against the factors; every other input checked for shape and name."""
    levels = level_table_array(design_levels)
    count = len(factors)
    if levels.shape[1] != count:
        raise DesignError(f"design levels of shape {levels.shape}: expected one column per factor, {count}")
    level_counts = np.array([len(factor.tolerances) for factor in factors])
    if np.any(levels.max(axis=0) >= level_counts):
        column = int(np.flatnonzero(levels.max(axis=0) >= level_counts)[0])
        raise DesignError(
            f"design levels: factor {factors[column].name!r} has {level_counts[column]} candidate tolerances, "
            f"level {int(levels[:, column].max())} found (levels are 0-based)"
        )
    for name in (chooser, *estimators, *design_sn):
        if name not in ESTIMATORS:
            raise DesignError(f"estimator {name!r}: expected one of {', '.join(ESTIMATORS)}")
    for name, values in design_sn.items():
        if np.shape(values) != (levels.shape[0],):
            raise DesignError(
                f"{name} S/N of shape {np.shape(values)}: expected one value per case ({levels.shape[0]},)"
            )
    best = np.asarray(best_levels)
    if best.shape != (count,) or np.any(best < 0) or np.any(best >= level_counts):
        raise DesignError(f"best levels {best.tolist()}: expected one 0-based level per factor ({count})")
    if not tie_tolerance >= 0:
        raise DesignError(f"tie tolerance {tie_tolerance}: expected a non-negative number of dB")
    return levels


def _describe(
    method: str, count: int, ranked: int, chooser: str, note: str, montecarlo_ok: bool, has_montecarlo: bool
) -> str:
    if method == "design":
        return (
            f"every set of the {count} factors at their tightest tolerance (the others loosest) is a case of the "
            f"inner design: the {ranked} sets are compared by their {chooser} S/N"
        )
    confirm = "" if chooser == "analytic" else f", the best {SHORTLIST} per k (and any within {SCREEN_MARGIN_DB} dB) "
    confirm += "" if chooser == "analytic" else f"confirmed by {chooser}"
    montecarlo = ""
    if has_montecarlo:
        montecarlo = "; Monte Carlo at the reported sets" if montecarlo_ok else "; Monte Carlo skipped (too costly)"
    if method == "exhaustive":
        return (
            f"evaluated directly (the inner array holds few of these sets): all {ranked + 1} sets of the {count} "
            f"factors at their tightest tolerance, the others loosest, ranked by the analytic estimator{confirm}"
            f"{note}{montecarlo}"
        )
    return (
        f"evaluated directly by greedy forward selection ({count} factors is more than {EXHAUSTIVE_LIMIT}, too many to "
        f"try all 2^{count} sets): from all loose, tighten the one factor that helps most, {ranked} sets ranked by the "
        f"analytic estimator{confirm}{note}{montecarlo}; the result need not be the best set of each size"
    )
