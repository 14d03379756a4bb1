"""The direct tightening search on closed forms: S/N = -10 log10(sum_j w_j t_j^2), so tightening factor j lowers
the sum by w_j (loose_j^2 - tight_j^2) whatever else is tightened, and the best set of k factors is the k largest
such reductions. The search sees the model only through its evaluation callback, as the study pipeline's estimators.
"""

import contextlib
import io
import itertools
import re
from pathlib import Path

import numpy as np
import pytest

from robotol.analysis import best_tightening, direct_tightening, percent_improvement, tight_and_loose_levels
from robotol.analysis.direct_tightening import SHORTLIST
from robotol.design.factorial import full_factorial
from robotol.design.factors import tolerance_factor
from robotol.errors import DesignError

WEIGHTS = np.array([5.0, 1.0, 3.0, 0.5, 2.0])
FACTORS = tuple(tolerance_factor(f"a{index + 1}", [0.01, 0.02]) for index in range(len(WEIGHTS)))
L8 = np.array([[(row >> bit) & 1 for bit in (2, 1, 0)] for row in range(8)])
DESIGN = np.column_stack([L8[:, 0], L8[:, 1], L8[:, 2], L8[:, 0] ^ L8[:, 1], L8[:, 1] ^ L8[:, 2]])
ESTIMATORS = ("taguchi", "montecarlo", "analytic")


def _sn(levels: np.ndarray) -> np.ndarray:
    tolerances = np.where(levels == 0, 0.01, 0.02)
    return -10.0 * np.log10(tolerances**2 @ WEIGHTS)


def _run(chooser="taguchi", limit=12, montecarlo_cost=None):
    calls = []

    def evaluate(estimator, levels):
        calls.append((estimator, levels.shape[0]))
        return _sn(levels), levels.shape[0]

    design_sn = {name: _sn(DESIGN) for name in ("taguchi", "analytic")}
    choices, basis = direct_tightening(
        FACTORS,
        DESIGN,
        design_sn,
        chooser=chooser,
        estimators=ESTIMATORS,
        evaluate=evaluate,
        montecarlo_cost=montecarlo_cost,
        predict=lambda rows: np.zeros(rows.shape[0]),
        best_levels=np.zeros(len(FACTORS), dtype=int),
        tie_tolerance=0.0,
        exhaustive_limit=limit,
    )
    return choices, basis, calls


def _by_weight(count):
    return tuple(sorted(np.argsort(-WEIGHTS)[:count]))


def test_exhaustive_finds_the_heaviest_factors():
    choices, basis, _ = _run()
    assert basis.method == "exhaustive"
    for choice in choices:
        tightened = tuple(int(name[1:]) - 1 for name in choice.factors[0])
        assert tightened == _by_weight(choice.tightened_count)
        assert choice.sn == pytest.approx(_sn(np.array([[0 if i in tightened else 1 for i in range(5)]]))[0])


def test_greedy_beyond_the_limit_is_stated():
    choices, basis, _ = _run(limit=2)
    assert basis.method == "greedy" and "greedy forward selection" in basis.description
    assert basis.ranked == sum(range(1, len(FACTORS) + 1))
    sn = [choice.sn for choice in choices]
    assert sn == sorted(sn)
    assert tuple(int(name[1:]) - 1 for name in choices[1].factors[0]) == _by_weight(2)


def test_costly_montecarlo_is_not_the_chooser():
    _, basis, calls = _run(chooser="montecarlo", montecarlo_cost=10**9)
    assert basis.chosen_by == "taguchi" and "Monte Carlo would cost too much" in basis.description
    assert not any(estimator == "montecarlo" for estimator, _ in calls)
    assert basis.reference.sn[basis.estimators.index("montecarlo")] is None


# --- a callback on the factors' own tolerances, as the pipeline's: closed form against brute force ---------------


class ClosedForm:
    """S/N = -10 log10(sum_j w_j t_j^2) at the candidate tolerances the levels name; records every set asked for."""

    def __init__(self, factors, weights, *, screen_weights=None):
        self.factors = factors
        self.weights = np.asarray(weights, dtype=float)
        self.screen_weights = self.weights if screen_weights is None else np.asarray(screen_weights, dtype=float)
        self.asked: list[tuple[str, tuple[int, ...]]] = []
        self.evaluations = 0

    def tolerances(self, levels):
        return np.column_stack(
            [np.asarray(factor.tolerances)[levels[:, column]] for column, factor in enumerate(self.factors)]
        )

    def sn(self, levels, weights=None):
        weights = self.weights if weights is None else weights
        return -10.0 * np.log10(self.tolerances(np.asarray(levels, dtype=int)) ** 2 @ weights)

    def __call__(self, estimator, levels):
        self.asked += [(estimator, tuple(int(level) for level in row)) for row in levels]
        # Two kinematics evaluations per set, so that the count the search reports is the callback's sum.
        self.evaluations += 2 * levels.shape[0]
        weights = self.screen_weights if estimator == "analytic" else self.weights
        return self.sn(levels, weights), 2 * levels.shape[0]


def _search(factors, model, design, *, chooser="taguchi", estimators=("taguchi", "analytic"), **options):
    design = np.asarray(design, dtype=int)
    design_sn = {name: model.sn(design) for name in estimators}
    options.setdefault("tie_tolerance", 0.0)
    return direct_tightening(
        factors,
        design,
        design_sn,
        chooser=chooser,
        estimators=estimators,
        evaluate=model,
        montecarlo_cost=None,
        predict=options.pop("predict", lambda rows: np.zeros(rows.shape[0])),
        best_levels=options.pop("best_levels", np.zeros(len(factors), dtype=int)),
        **options,
    )


def _brute_force(factors, weights):
    """The best set of each size k and its S/N, by trying every subset."""
    tight, loose = tight_and_loose_levels(factors)
    model = ClosedForm(factors, weights)
    best = {}
    for size in range(1, len(factors) + 1):
        subsets = list(itertools.combinations(range(len(factors)), size))
        rows = np.array([[tight[j] if j in subset else loose[j] for j in range(len(factors))] for subset in subsets])
        sn = model.sn(rows)
        best[size] = (subsets[int(np.argmax(sn))], float(sn.max()))
    return best


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_exhaustive_search_is_the_brute_force_answer(seed):
    rng = np.random.default_rng(seed)
    weights = rng.uniform(0.2, 5.0, size=6)
    factors = tuple(
        tolerance_factor(f"a{index + 1}", sorted(rng.uniform(0.005, 0.05, size=2))) for index in range(weights.size)
    )
    model = ClosedForm(factors, weights)
    # A half fraction of the 2^6 factorial holds only half of the tightened sets: they are evaluated directly.
    design = full_factorial([2] * 5).table
    design = np.column_stack([design, design.sum(axis=1) % 2])
    choices, basis = _search(factors, model, design)
    assert basis.method == "exhaustive" and basis.chosen_by == "taguchi"
    expected = _brute_force(factors, weights)
    names = [factor.name for factor in factors]
    for choice in choices:
        subset, sn = expected[choice.tightened_count]
        assert choice.factors[0] == tuple(names[j] for j in subset)
        assert choice.sets[0].direct and choice.sn == pytest.approx(sn, abs=1e-12)
    # The reference is every factor loosest; the percentages are against its S/N.
    _, loose = tight_and_loose_levels(factors)
    reference_sn = float(model.sn(loose[np.newaxis, :])[0])
    assert basis.reference.levels == tuple(loose) and basis.reference.tightened == ()
    assert basis.reference.sn[basis.estimators.index("taguchi")] == pytest.approx(reference_sn)
    for choice in choices:
        improvement = percent_improvement(np.array([reference_sn, choice.sn]), 0)
        assert choice.rms_reduction_percent == pytest.approx(improvement.rms_reduction_percent[1])
        assert choice.paper_percent == pytest.approx(improvement.paper_percent[1])
    # Each set is asked for at most once per estimator, and the reported cost is the callback's.
    assert len(model.asked) == len(set(model.asked))
    assert basis.evaluations == model.evaluations
    assert basis.ranked == 2 ** len(factors) - 1


def test_the_screen_ranks_and_the_chooser_confirms():
    # The analytic screen is wrong about factors 0 and 1 (it swaps their weights), which are close: its best single
    # factor is 1, the exact one is 0; both are on the shortlist, so the confirmation picks 0.
    weights = np.array([3.0, 2.9, 1.0, 0.5, 0.2])
    screen = weights.copy()
    screen[[0, 1]] = screen[[1, 0]]
    factors = tuple(tolerance_factor(f"a{index + 1}", [0.01, 0.02]) for index in range(weights.size))
    model = ClosedForm(factors, weights, screen_weights=screen)
    choices, basis = _search(factors, model, DESIGN)
    assert choices[0].factors == (("a1",),)
    assert choices[0].sn == pytest.approx(_brute_force(factors, weights)[1][1])
    # The chooser is asked only for the shortlist of each k (and the reported sets), not for all 2^F sets.
    confirmed = {levels for estimator, levels in model.asked if estimator == "taguchi"}
    screened = {levels for estimator, levels in model.asked if estimator == "analytic"}
    assert len(screened) == 2 ** len(factors)
    assert len(confirmed) < len(screened)
    assert len(confirmed) <= 2 + SHORTLIST * len(factors)

    # With the screen as the chooser nothing is confirmed, and its (wrong) best is what it reports.
    model = ClosedForm(factors, weights, screen_weights=screen)
    choices, basis = _search(factors, model, DESIGN, chooser="analytic", estimators=("analytic",))
    assert basis.chosen_by == "analytic" and choices[0].factors == (("a2",),)
    assert {estimator for estimator, _ in model.asked} == {"analytic"}


def test_a_full_factorial_is_read_from_its_cases_without_evaluating():
    weights = np.array([4.0, 1.0, 2.0, 0.5])
    factors = tuple(tolerance_factor(f"a{index + 1}", [0.01, 0.02]) for index in range(weights.size))
    model = ClosedForm(factors, weights)
    design = full_factorial([2] * weights.size).table

    def refuse(estimator, levels):
        raise AssertionError("a full factorial holds every set: nothing is evaluated")

    design_sn = {"taguchi": model.sn(design), "analytic": model.sn(design)}
    choices, basis = direct_tightening(
        factors,
        design,
        design_sn,
        chooser="taguchi",
        estimators=("taguchi", "analytic"),
        evaluate=refuse,
        montecarlo_cost=None,
        predict=lambda rows: np.zeros(rows.shape[0]),
        best_levels=np.zeros(weights.size, dtype=int),
        tie_tolerance=0.0,
    )
    assert basis.method == "design" and basis.evaluations == 0 and basis.ranked == 2**weights.size
    reference = int(np.flatnonzero(np.all(design == 1, axis=1))[0])
    assert basis.reference.case == reference and not basis.reference.direct
    paper = best_tightening(design, design_sn["taguchi"], [factor.name for factor in factors], reference=reference)
    for before, after in zip(paper, choices, strict=True):
        assert (before.cases, before.factors, before.sn) == (after.cases, after.factors, after.sn)
    expected = _brute_force(factors, weights)
    assert [choice.factors[0] for choice in choices] == [
        tuple(f"a{j + 1}" for j in expected[size][0]) for size in range(1, weights.size + 1)
    ]


def test_ties_are_reported_together_in_factor_order():
    weights = np.array([2.0, 1.0, 2.0, 0.5, 0.1])
    factors = tuple(tolerance_factor(f"a{index + 1}", [0.01, 0.02]) for index in range(weights.size))
    choices, _ = _search(factors, ClosedForm(factors, weights), DESIGN, tie_tolerance=1e-9)
    assert choices[0].factors == (("a1",), ("a3",))
    assert [item.tightened for item in choices[0].sets] == [("a1",), ("a3",)]
    assert choices[1].factors == (("a1", "a3"),)


def test_more_than_two_levels_tighten_to_the_smallest_and_loosen_to_the_largest():
    # Level order is the user's: the tightest candidate need not be level 0.
    factors = (
        tolerance_factor("a1", [0.02, 0.01, 0.03]),
        tolerance_factor("a2", [0.015, 0.03]),
        tolerance_factor("theta1", [0.3, 0.15, 0.2]),
    )
    tight, loose = tight_and_loose_levels(factors)
    assert tight.tolist() == [1, 0, 1] and loose.tolist() == [2, 1, 0]
    weights = np.array([1.0, 3.0, 1000.0])
    model = ClosedForm(factors, weights)
    design = full_factorial([3, 2, 3]).table[::4]
    choices, basis = _search(factors, model, design)
    assert basis.method == "exhaustive"
    assert basis.reference.levels == (2, 1, 0)
    for choice in choices:
        for item in choice.sets:
            assert all(item.levels[j] in (tight[j], loose[j]) for j in range(len(factors)))
    expected = _brute_force(factors, weights)
    for choice in choices:
        assert choice.factors[0] == tuple(factors[j].name for j in expected[choice.tightened_count][0])


def test_the_additive_model_is_reported_and_may_be_missing():
    factors = FACTORS
    model = ClosedForm(factors, WEIGHTS)
    best_levels = np.array([0, 0, 0, 1, 0])
    choices, basis = _search(
        factors, model, DESIGN, predict=lambda rows: rows.sum(axis=1).astype(float), best_levels=best_levels
    )
    assert basis.best_levels.levels == tuple(best_levels) and basis.best_levels.predicted_sn == 1.0
    assert basis.best_levels.tightened == ("a1", "a2", "a3", "a5")
    assert basis.reference.predicted_sn == float(len(factors))
    assert all(item.predicted_sn == len(factors) - choice.tightened_count for choice in choices for item in choice.sets)

    def unavailable(rows):
        raise DesignError("the model cannot be evaluated there")

    choices, basis = _search(factors, ClosedForm(factors, WEIGHTS), DESIGN, predict=unavailable)
    assert np.isnan(basis.reference.predicted_sn) and all(np.isnan(choice.sets[0].predicted_sn) for choice in choices)


def test_the_documented_example_prints_what_the_docs_show():
    text = (Path(__file__).resolve().parents[2] / "docs" / "analysis.md").read_text(encoding="utf-8")
    section = text[text.index("## The direct tightening search") :]
    code, output = re.search(r"```python\n(.*?)```\noutput:\n```\n(.*?)```", section, re.S).groups()
    printed = io.StringIO()
    with contextlib.redirect_stdout(printed):
        exec(compile(code, "docs/analysis.md", "exec"), {})
    assert printed.getvalue() == output


@pytest.mark.parametrize(
    ("change", "fragment"),
    [
        ({"design_levels": DESIGN[:, :4]}, "expected one column per factor, 5"),
        ({"design_levels": np.where(DESIGN == 1, 2, 0)}, "levels [0, 2] used"),
        (
            {"design_levels": np.column_stack([DESIGN[:, :4], DESIGN[:, 4] + DESIGN[:, 0]])},
            "'a5' has 2 candidate tolerances",
        ),
        ({"design_sn": {"taguchi": np.zeros(7)}}, "taguchi S/N of shape (7,): expected one value per case (8,)"),
        ({"chooser": "bootstrap"}, "estimator 'bootstrap': expected one of taguchi, montecarlo, analytic"),
        ({"estimators": ("taguchi", "exact")}, "estimator 'exact'"),
        ({"best_levels": np.zeros(4, dtype=int)}, "best levels [0, 0, 0, 0]: expected one 0-based level per factor"),
        ({"best_levels": np.full(5, 2)}, "best levels [2, 2, 2, 2, 2]"),
        ({"tie_tolerance": -0.1}, "tie tolerance -0.1: expected a non-negative number of dB"),
        ({"tie_tolerance": float("nan")}, "tie tolerance nan"),
    ],
)
def test_bad_inputs_are_one_line_design_errors(change, fragment):
    model = ClosedForm(FACTORS, WEIGHTS)
    arguments = {
        "design_levels": DESIGN,
        "design_sn": {"taguchi": model.sn(DESIGN)},
        "chooser": "taguchi",
        "estimators": ("taguchi",),
        "best_levels": np.zeros(len(FACTORS), dtype=int),
        "tie_tolerance": 0.0,
    } | change
    with pytest.raises(DesignError) as raised:
        direct_tightening(
            FACTORS,
            arguments.pop("design_levels"),
            arguments.pop("design_sn"),
            evaluate=model,
            montecarlo_cost=None,
            predict=lambda rows: np.zeros(rows.shape[0]),
            **arguments,
        )
    assert fragment in str(raised.value) and "\n" not in str(raised.value)
    assert model.asked == []
