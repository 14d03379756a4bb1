"""Placing factors on a given orthogonal array with the best alias structure (resolution, then aberration).

``place_factors(array, levels, interactions)`` puts one factor on each of ``len(levels)`` columns of a GIVEN array
so that every requested two-factor interaction is clear of every main effect and of every other requested
interaction (the guarantee of :func:`robotol.design.assignment.choose_array`), and among such placements takes the
one with the best alias structure:

1. the fewest main-effect/two-factor-interaction aliasings (zero means resolution IV or more),
2. then the fewest two-factor/two-factor aliasings (zero as well means resolution V or more),
3. then, among the placements of the requested interactions, the fewest unrequested interactions aliased with them.

Counts are over every pair of factors, so (1, 2) is minimum aberration in the word-length pattern ``(A3, A4)``
(each word of length 3 gives three main-effect/2fi aliasings, each of length 4 three 2fi/2fi ones).

Regular arrays (a catalogue array over GF(q) whose columns all have the factors' level count q; columns are the
points of the projective space over GF(q)^m): the search is exact. Two facts make it small:

- the group GL(m, q) acting on the column generators maps an array onto itself up to a permutation of its runs
  and of the levels inside columns, and it preserves every aliasing, so WLOG ``r`` of the factors sit on the basic
  columns ``e_1 .. e_r`` and the others on points of span(e_1 .. e_r);
- the best placement has the largest possible rank ``r = min(m, F)``: in a placement of rank ``r < m`` with a factor
  ``v`` outside an independent set, ``v -> v + e_(r+1)`` removes every defining word containing ``v`` and creates
  none (nor any clash of requested interactions), and it halves the repeats of runs.

So the search enumerates the ``C(N, F - r)`` choices of the other factors among the ``N`` non-basic points of
span(e_1 .. e_r) (for L16 and 7 factors: C(11, 3) = 165 subsets rather than C(15, 7) = 6435), ranks them by
(1, 2), and labels the factors of the requested interactions onto the best subset that admits a clear labelling.
When there are more than ``search_limit`` subsets (large arrays with many factors) it places the factors greedily
instead (each next factor on the point that adds the fewest aliasings; for two levels, the odd-weight columns,
which form a resolution IV fold-over design, when they do better), which is not proved optimal:
``Placement.method`` says which was done (``"exact"`` or ``"greedy"``).

Other arrays (non-regular ones such as L12 or L18, or factors with fewer levels than the columns) are placed by
``choose_array``'s complete search restricted to that array (``method = "assignment"``): requested interactions
are kept clear, but the alias structure is not optimised beyond that.

``describe_placement(array, columns, interactions)`` evaluates given columns (e.g. a study file's own): their
aliases, resolution and repeated runs. Repeated runs (duplicate inner rows, as 7 factors on L16 columns 1-7 give)
make the part of the ANOVA error that the model does not explain pure replicate noise: exactly zero in a
deterministic simulation, so F ratios become infinite.

Public names: ``Placement``, ``place_factors``, ``describe_placement``, ``duplicate_runs``.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np

from robotol.design.arrays import OrthogonalArray
from robotol.design.assignment import DEFAULT_SEARCH_LIMIT, Alias, _Search
from robotol.design.catalogue import regular_generators, regular_parameters
from robotol.design.interactions import column_basis, interaction_columns, product_basis, spaces_overlap
from robotol.design.validation import column_indices, factor_pairs, level_counts
from robotol.errors import DesignError

PlacementMethod = Literal["exact", "greedy", "assignment", "given", "smallest", "full-factorial"]
SUBSET_LIMIT = 200_000
"""Most column subsets the exact search of a regular array ranks before it places the factors greedily."""
_LABELLING_LIMIT = 20_000
# Words are enumerated (for the exact resolution) while the kernel has at most this many vectors.
_KERNEL_LIMIT = 1 << 16


@dataclass(frozen=True)
class Placement:
    """Factors placed on the columns of one array, with the alias structure of the placement.

    Attributes
    ----------
    array : OrthogonalArray
    columns : tuple of int
        0-based column of each factor, in factor order.
    interactions : tuple of (int, int)
        The requested interactions (0-based factor pairs, low first).
    interaction_columns : tuple of tuple of int
        0-based columns carrying each requested interaction (empty for a non-regular array, where it is spread).
    aliases : tuple of Alias
        For each main effect and requested interaction with any, the unrequested two-factor interactions aliased
        (fully or partly) with it; labels are factor names (``"theta4"``, ``"theta1xtheta2"``).
    main_effect_aliasings : int
        Number of (main effect, two-factor interaction) pairs that share a column, over all pairs of factors.
    interaction_aliasings : int
        Number of pairs of two-factor interactions that share a column.
    resolution : int or None
        Length of the shortest defining word (3: main effects aliased with 2fi; 4: 2fi aliased with each other;
        5 or more: neither); None when there is no word (a full factorial of the factors, perhaps repeated) or the
        array is not regular.
    resolution_exact : bool
        False when ``resolution`` is only a lower bound (too many words to enumerate; then it reads 5).
    duplicate_runs : int
        Runs that repeat an earlier run (0 when every run is distinct).
    method : {"exact", "greedy", "assignment", "given", "smallest", "full-factorial"}
        How the columns were found (see the module docstring); ``"given"`` for :func:`describe_placement` (a
        caller may relabel it: ``"smallest"`` for ``choose_array``'s array, ``"full-factorial"``).
    """

    array: OrthogonalArray
    columns: tuple[int, ...]
    interactions: tuple[tuple[int, int], ...]
    interaction_columns: tuple[tuple[int, ...], ...]
    aliases: tuple[Alias, ...]
    main_effect_aliasings: int
    interaction_aliasings: int
    resolution: int | None
    resolution_exact: bool
    duplicate_runs: int
    method: PlacementMethod

    @property
    def one_based_columns(self) -> tuple[int, ...]:
        """The columns as printed (1-based)."""
        return tuple(column + 1 for column in self.columns)

    def aliases_of(self, effect: str) -> tuple[str, ...]:
        """The unrequested interactions aliased with ``effect`` (a main effect or requested interaction label)."""
        for alias in self.aliases:
            if alias.effect == effect:
                return alias.aliased_with
        return ()


def duplicate_runs(levels: np.ndarray) -> int:
    """Number of rows of a level table (runs, factors) that repeat an earlier row."""
    table = np.asarray(levels)
    return int(table.shape[0] - np.unique(table, axis=0).shape[0])


def _checked(
    array: OrthogonalArray, levels: Sequence[int], interactions: Sequence[Sequence[int]]
) -> tuple[tuple[int, ...], tuple[tuple[int, int], ...]]:
    counts = level_counts(levels)
    if len(counts) > array.columns:
        raise DesignError(f"{array.name} has {array.columns} columns but there are {len(counts)} factors")
    return counts, factor_pairs(interactions, len(counts))


def _labels(names: Sequence[str] | None, count: int) -> tuple[str, ...]:
    if names is None:
        return tuple(f"F{index + 1}" for index in range(count))
    labels = tuple(str(name) for name in names)
    if len(labels) != count:
        raise DesignError(f"{len(labels)} names given for {count} factors")
    return labels


class _Regular:
    """Carrier table of a regular array: ``carries[a, b, c]`` when column c carries the interaction of a and b."""

    def __init__(self, array: OrthogonalArray, order: int, basic: int) -> None:
        self.array = array
        self.order = order
        self.basic = basic
        self.generators = regular_generators(order, basic)
        columns = array.columns
        self.carriers: dict[tuple[int, int], tuple[int, ...]] = {}
        self.carries = np.zeros((columns, columns, columns), dtype=bool)
        for first, second in itertools.combinations(range(columns), 2):
            carried = interaction_columns(array, first, second)
            self.carriers[(first, second)] = self.carriers[(second, first)] = carried
            self.carries[first, second, list(carried)] = True
            self.carries[second, first, list(carried)] = True

    def counts(self, subsets: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(main-effect/2fi, 2fi/2fi) aliasing counts of each column subset, subsets (N, F) -> two (N,) arrays."""
        factors = subsets.shape[1]
        if factors < 2:
            zero = np.zeros(subsets.shape[0], dtype=np.int64)
            return zero, zero
        first, second = (np.array(side) for side in zip(*itertools.combinations(range(factors), 2), strict=True))
        if self.order == 2:
            return self._binary_counts(subsets, first, second)
        carried = self.carries[subsets[:, first], subsets[:, second]]  # (N, P, columns)
        on_mains = np.take_along_axis(carried, subsets[:, None, :].repeat(carried.shape[1], axis=1), axis=2)
        main = on_mains.sum(axis=(1, 2))
        overlap = np.einsum("npc,nqc->npq", carried.astype(np.int64), carried.astype(np.int64)) > 0
        upper = np.triu(np.ones(overlap.shape[1:], dtype=bool), k=1)
        pairs = (overlap & upper).sum(axis=(1, 2))
        return main.astype(np.int64), pairs.astype(np.int64)

    def _binary_counts(
        self, subsets: np.ndarray, first: np.ndarray, second: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        # Two levels: the 1-based column number is its generator's bit mask and a 2fi sits on the XOR column, so
        # with n_x interactions on column x: main/2fi aliasings = sum of n_x over the main-effect columns, 2fi/2fi
        # aliasings = sum of C(n_x, 2).
        points = subsets + 1
        xors = points[:, first] ^ points[:, second]  # (N, P)
        width = self.array.columns + 1
        rows = np.arange(subsets.shape[0])[:, None]
        histogram = np.bincount((rows * width + xors).ravel(), minlength=subsets.shape[0] * width)
        histogram = histogram.reshape(subsets.shape[0], width)
        main = np.take_along_axis(histogram, points, axis=1).sum(axis=1)
        pairs = (histogram * (histogram - 1) // 2).sum(axis=1)
        return main.astype(np.int64), pairs.astype(np.int64)

    def span_points(self, rank: int) -> list[int]:
        """0-based columns whose generators lie in span(e_1 .. e_rank): the first ones in Taguchi's order."""
        return [index for index, generator in enumerate(self.generators) if not any(generator[rank:])]

    def basic_columns(self, rank: int) -> list[int]:
        units = [tuple(1 if position == axis else 0 for position in range(self.basic)) for axis in range(rank)]
        return [self.generators.index(unit) for unit in units]

    def resolution(self, columns: Sequence[int], main: int, pairs: int) -> tuple[int | None, bool]:
        """Shortest defining word of the placement (None: no word), and whether it is exact."""
        table = np.asarray(self.array.table)[:, list(columns)]
        factors = len(columns)
        # No word at all exactly when the columns hold every level combination (a full factorial, maybe repeated).
        if np.unique(table, axis=0).shape[0] == self.order**factors:
            return None, True
        if main:
            return 3, True
        if pairs:
            return 4, True
        if self.order == 4:
            return 5, False
        generators = np.array([self.generators[column] for column in columns], dtype=np.int64).T  # (m, F)
        # A word is a nonzero x with generators @ x = 0 over GF(p); scale its first nonzero coefficient to 1.
        checked = 0
        for length in range(5, factors + 1):
            for support in itertools.combinations(range(factors), length):
                block = generators[:, list(support)]
                for coefficients in itertools.product(range(1, self.order), repeat=length - 1):
                    checked += 1
                    if checked > _KERNEL_LIMIT:
                        return 5, False
                    if not np.any((block @ np.array((1, *coefficients), dtype=np.int64)) % self.order):
                        return length, True
        return None, True


_REGULAR_CACHE: dict[str, _Regular] = {}


def _regular(array: OrthogonalArray, parameters: tuple[int, int]) -> _Regular:
    # regular_parameters has checked that the table is the catalogue's, so the name identifies it.
    if array.name not in _REGULAR_CACHE:
        _REGULAR_CACHE[array.name] = _Regular(array, *parameters)
    return _REGULAR_CACHE[array.name]


def place_factors(
    array: OrthogonalArray,
    levels: Sequence[int],
    interactions: Sequence[Sequence[int]] = (),
    *,
    names: Sequence[str] | None = None,
    search_limit: int = SUBSET_LIMIT,
) -> Placement:
    """Place the factors on ``array`` with requested interactions clear and the best alias structure.

    Parameters
    ----------
    array : OrthogonalArray
        The array to use (any catalogue array, not only the smallest that fits).
    levels : sequence of int
        Level count of each factor.
    interactions : sequence of (int, int)
        0-based factor pairs whose interactions must be clear of every main effect and of each other.
    names : sequence of str, optional
        Factor names used in the alias labels (default ``F1, F2, ...``).
    search_limit : int
        Most column subsets the exact search ranks (see the module docstring) before placing greedily.

    Raises
    ------
    DesignError
        Too many factors, no column with a factor's level count, or no placement keeps the requested interactions
        clear of the main effects and of each other on this array.
    """
    counts, pairs = _checked(array, levels, interactions)
    labels = _labels(names, len(counts))
    parameters = regular_parameters(array)
    if parameters is not None and all(level == parameters[0] for level in counts):
        regular = _regular(array, parameters)
        columns, method = _regular_search(regular, len(counts), pairs, int(search_limit))
        return _describe(array, columns, pairs, labels, method, regular)
    columns = _assignment_columns(array, counts, pairs)
    return _describe(array, columns, pairs, labels, "assignment", None)


def describe_placement(
    array: OrthogonalArray,
    columns: Sequence[int],
    interactions: Sequence[Sequence[int]] = (),
    *,
    names: Sequence[str] | None = None,
) -> Placement:
    """The alias structure and repeated runs of factors on the given 0-based ``columns`` of ``array``."""
    picked = column_indices(columns)
    if len(set(picked)) != len(picked) or any(not 0 <= column < array.columns for column in picked):
        raise DesignError(f"columns must be distinct and in 0 .. {array.columns - 1}; got {list(picked)}")
    counts, pairs = _checked(array, [array.levels[column] for column in picked], interactions)
    parameters = regular_parameters(array)
    regular = _regular(array, parameters) if parameters is not None else None
    return _describe(array, picked, pairs, _labels(names, len(counts)), "given", regular)


def _regular_search(
    regular: _Regular, factors: int, pairs: tuple[tuple[int, int], ...], limit: int
) -> tuple[tuple[int, ...], PlacementMethod]:
    rank = min(regular.basic, factors)
    basics = regular.basic_columns(rank)
    others = [column for column in regular.span_points(rank) if column not in basics]
    extra = factors - rank
    # The non-binary counts hold a (subsets, pairs, columns) block in memory: a tighter bound keeps it small.
    bound = limit if regular.order == 2 else max(1, limit // 20)
    if math.comb(len(others), extra) > bound:
        return _greedy(regular, factors, pairs, basics), "greedy"
    combos = np.array(list(itertools.combinations(others, extra)), dtype=np.int64)
    combos = combos.reshape(max(1, combos.shape[0]), extra)
    subsets = np.concatenate([np.broadcast_to(np.array(basics), (combos.shape[0], rank)), combos], axis=1)
    main, twofold = regular.counts(subsets)
    # Stable sort: ties keep the lexicographic order of the combinations (deterministic).
    order = np.lexsort((twofold, main))
    for index in order:
        columns = sorted(int(column) for column in subsets[index])
        labelled = _label_interactions(regular, columns, factors, pairs)
        if labelled is not None:
            return labelled, "exact"
    raise DesignError(
        f"no placement of {factors} factors on {regular.array.name} keeps the interactions "
        f"{', '.join(f'{a + 1}x{b + 1}' for a, b in pairs)} clear of the main effects and of each other; "
        "choose a larger array"
    )


def _label_interactions(
    regular: _Regular, columns: list[int], factors: int, pairs: tuple[tuple[int, int], ...]
) -> tuple[int, ...] | None:
    """Factor -> column labelling of a column subset with every requested interaction clear, or None.

    Factors outside the requested interactions take the remaining columns in ascending order; among the clear
    labellings the one with the fewest unrequested interactions aliased with the requested ones wins (first found
    on ties).
    """
    if not pairs:
        return tuple(columns)
    involved = sorted({factor for pair in pairs for factor in pair})
    best: tuple[int, tuple[int, ...]] | None = None
    for count, chosen in enumerate(itertools.permutations(columns, len(involved))):
        if count >= _LABELLING_LIMIT:
            break
        mapping = dict(zip(involved, chosen, strict=True))
        rest = iter(column for column in columns if column not in chosen)
        placed = tuple(mapping[factor] if factor in mapping else next(rest) for factor in range(factors))
        carried = [set(regular.carriers[(placed[a], placed[b])]) for a, b in pairs]
        mains = set(placed)
        if any(group & mains for group in carried):
            continue
        if any(left & right for left, right in itertools.combinations(carried, 2)):
            continue
        unrequested = [pair for pair in itertools.combinations(range(factors), 2) if pair not in pairs]
        score = sum(
            1 for group in carried for a, b in unrequested if group & set(regular.carriers[(placed[a], placed[b])])
        )
        if best is None or score < best[0]:
            best = (score, placed)
            if score == 0:
                break
    return None if best is None else best[1]


def _greedy(regular: _Regular, factors: int, pairs: tuple[tuple[int, int], ...], basics: list[int]) -> tuple[int, ...]:
    chosen = list(basics)
    candidates = [column for column in range(regular.array.columns) if column not in chosen]
    while len(chosen) < factors:
        trial = np.array([[*chosen, column] for column in candidates], dtype=np.int64)
        main, twofold = regular.counts(trial)
        pick = candidates[int(np.lexsort((twofold, main))[0])]
        chosen.append(pick)
        candidates.remove(pick)
    if regular.order == 2:
        # Odd-weight generators never sum to zero in threes: any F <= 2^(m-1) of them are of resolution IV (the
        # fold-over construction). Keep it when it beats the greedy choice.
        odd = [index for index, generator in enumerate(regular.generators) if sum(generator) % 2]
        if factors <= len(odd):
            trial = np.array([sorted(chosen), odd[:factors]], dtype=np.int64)
            main, twofold = regular.counts(trial)
            if (main[1], twofold[1]) < (main[0], twofold[0]):
                chosen = odd[:factors]
    labelled = _label_interactions(regular, sorted(chosen), factors, pairs)
    if labelled is None:
        raise DesignError(
            f"the greedy placement of {factors} factors on {regular.array.name} does not keep the requested "
            "interactions clear; give the columns"
        )
    return labelled


def _assignment_columns(
    array: OrthogonalArray, counts: tuple[int, ...], pairs: tuple[tuple[int, int], ...]
) -> tuple[int, ...]:
    search = _Search(array, counts, pairs, DEFAULT_SEARCH_LIMIT)
    found = search.run()
    if found is None:
        limit = " (search limit reached)" if search.exhausted else ""
        raise DesignError(
            f"no assignment of factors with levels {list(counts)} on {array.name} keeps the requested interactions "
            f"clear of the main effects and of each other{limit}"
        )
    assignment = search.assignment(found[1], ())
    unusual = [placement for placement in assignment.factors if placement.kind != "column"]
    if unusual:
        raise DesignError(
            f"factor {unusual[0].factor + 1} needs a {unusual[0].kind} column of {array.name}; no column has its "
            f"{unusual[0].levels} levels"
        )
    return tuple(placement.columns[0] for placement in assignment.factors)


def _describe(
    array: OrthogonalArray,
    columns: tuple[int, ...],
    pairs: tuple[tuple[int, int], ...],
    labels: tuple[str, ...],
    method: PlacementMethod,
    regular: _Regular | None,
) -> Placement:
    factors = len(columns)
    table = np.asarray(array.table)[:, list(columns)]
    all_pairs = list(itertools.combinations(range(factors), 2))
    if regular is not None:
        # Keyed by pair; looked up by an effect (a pair) too.
        carried: dict[tuple[int, ...], set[int]] = {
            pair: set(regular.carriers[(columns[pair[0]], columns[pair[1]])]) for pair in all_pairs
        }

        def overlaps(effect: tuple[int, ...], pair: tuple[int, int]) -> bool:
            space = {columns[effect[0]]} if len(effect) == 1 else carried[effect]
            return bool(space & carried[pair])

        interaction_cols = tuple(tuple(sorted(carried[pair])) for pair in pairs)
    else:
        mains = [column_basis(array, column) for column in columns]
        spaces: dict[tuple[int, ...], np.ndarray] = {
            pair: product_basis(mains[pair[0]], mains[pair[1]]) for pair in all_pairs
        }

        def overlaps(effect: tuple[int, ...], pair: tuple[int, int]) -> bool:
            space = mains[effect[0]] if len(effect) == 1 else spaces[effect]
            return spaces_overlap(space, spaces[pair])

        interaction_cols = tuple(() for _ in pairs)
    main_count = sum(
        1 for factor in range(factors) for pair in all_pairs if factor not in pair and overlaps((factor,), pair)
    )
    pair_count = sum(1 for left, right in itertools.combinations(all_pairs, 2) if overlaps(left, right))
    aliases = []
    unrequested = [pair for pair in all_pairs if pair not in pairs]
    for effect in [(factor,) for factor in range(factors)] + list(pairs):
        hits = tuple(
            "x".join(labels[index] for index in pair)
            for pair in unrequested
            if pair != effect and not set(effect) >= set(pair) and _clash(effect, pair) and overlaps(effect, pair)
        )
        if hits:
            aliases.append(
                Alias("x".join(labels[index] for index in effect), hits, tuple(int(index) for index in effect))
            )
    if regular is not None:
        resolution, exact = regular.resolution(columns, main_count, pair_count)
    else:
        resolution, exact = None, False
    return Placement(
        array=array,
        columns=tuple(int(column) for column in columns),
        interactions=pairs,
        interaction_columns=interaction_cols,
        aliases=tuple(aliases),
        main_effect_aliasings=main_count,
        interaction_aliasings=pair_count,
        resolution=resolution,
        resolution_exact=exact,
        duplicate_runs=duplicate_runs(table),
        method=method,
    )


def _clash(effect: tuple[int, ...], pair: tuple[int, int]) -> bool:
    # A main effect is not "aliased" with an interaction it belongs to (their contrasts are orthogonal anyway).
    return not (len(effect) == 1 and effect[0] in pair)
