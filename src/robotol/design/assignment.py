"""Array choice and column assignment for factors with given level counts and requested two-factor interactions.

``choose_array`` returns the catalogue array with the fewest runs that admits a valid assignment, and it proves it:
every array with fewer runs is searched completely (or the call fails, see ``search_limit``). An assignment is
valid when the factors' main effects are mutually orthogonal and every requested interaction is estimable (full
rank) and orthogonal to every main effect and to every other requested interaction; the check is made on the
contrasts of the runs, so it covers regular and non-regular arrays alike.

Supported placements of a factor with ``l`` levels:

- ``column``: a column with ``l`` levels;
- ``dummy``: a column with ``c > l`` levels whose levels are grouped into ``l`` classes with the class sizes of
  ``code mod l`` (any such grouping: which column levels share a factor level is part of the search);
- ``merged`` (``l`` = 3 or 4): three two-level columns ``i, j, i^j`` read as one four-level column with code
  ``2 a_i + a_j``, grouped like a dummy column when ``l`` = 3.

The search is a backtracking over factors (most-connected first), pruned by degrees of freedom and column counts.
In the regular arrays it also uses their symmetry: a map ``x -> A x + t`` of the run digits that fixes every
column in the span ``S`` of the columns used so far maps solutions to solutions, so among columns outside ``S``
one representative column (and one grouping per class of groupings under ``c -> a c + b``) is enough, and among
lines meeting ``S`` in one point ``s`` (or not at all) one line per ``s`` (or one line). Among the arrays with the
fewest runs, the assignment with the fewest dummy-level factors, then merged factors, then array columns wins.
"""

from __future__ import annotations

import functools
import itertools
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np

from robotol.design.arrays import OrthogonalArray
from robotol.design.catalogue import catalogue_names, galois_field, get_array, regular_generators, regular_parameters
from robotol.design.interactions import contrast_basis, product_basis, spaces_overlap
from robotol.design.validation import factor_pairs, level_counts
from robotol.errors import DesignError
from robotol.options import DEFAULT_SEARCH_LIMIT as DEFAULT_SEARCH_LIMIT
from robotol.options import LIMIT_ACTIONS
from robotol.options import LimitAction as LimitAction

PlacementKind = Literal["column", "dummy", "merged"]
_TOLERANCE = 1e-9
# Pools up to this many candidates get every interaction with a placed partner computed at once.
_WHOLE_POOL = 400


class SearchLimitError(DesignError):
    """The array search hit ``search_limit`` before settling whether a smaller array fits.

    ``problem`` says what happened (without advice); the message adds the Python API's advice. A caller with its
    own words for the limit (``--search-limit`` on the command line, a study key) words the advice from ``problem``
    and ``limit``.
    """

    def __init__(self, problem: str, *, limit: int, unsettled: tuple[str, ...]) -> None:
        super().__init__(f"{problem}; raise search_limit, or pass on_limit='continue' to accept a larger array")
        self.problem = problem
        self.limit = limit
        self.unsettled = unsettled


@dataclass(frozen=True)
class FactorPlacement:
    """Where one factor sits.

    Attributes
    ----------
    factor : int
        0-based factor index.
    levels : int
        The factor's level count.
    columns : tuple of int
        0-based array column(s): one, or three (``i, j, i^j``) when merged.
    kind : {"column", "dummy", "merged"}
        Own column with as many levels; own column with more levels (dummy level); merged two-level columns.
    level_map : tuple of int
        Factor level (0-based) for each column code (column level, or ``2 a_i + a_j`` when merged). The largest
        class of codes is factor level 0 (the doubled, dummy level).
    """

    factor: int
    levels: int
    columns: tuple[int, ...]
    kind: PlacementKind
    level_map: tuple[int, ...]


@dataclass(frozen=True)
class InteractionPlacement:
    """A requested interaction and the 0-based columns that carry it (reserved: no factor sits there)."""

    factors: tuple[int, int]
    columns: tuple[int, ...]


@dataclass(frozen=True)
class Alias:
    """An estimated effect and the unrequested two-factor interactions confounded (fully or partly) with it.

    Effects are labelled 1-based: ``"F2"`` for a main effect, ``"F1xF2"`` for an interaction; the labels are for
    display, ``factors`` says what the effect is (one index: a main effect).
    """

    effect: str
    aliased_with: tuple[str, ...]
    factors: tuple[int, ...] = ()
    """The 0-based indices of the effect's factors."""


@dataclass(frozen=True)
class Assignment:
    """A chosen array with its column assignment.

    Attributes
    ----------
    array : OrthogonalArray
        The chosen catalogue array.
    levels : tuple of int
        Level count of each factor, in factor order.
    factors : tuple of FactorPlacement
        One per factor, in factor order.
    interactions : tuple of InteractionPlacement
        One per requested interaction, in request order.
    free_columns : tuple of int
        0-based columns holding no factor and carrying no requested interaction (available for error).
    aliases : tuple of Alias
        For each main effect and requested interaction, the unrequested interactions aliased with it.
    unsettled : tuple of str
        Names of catalogue arrays with fewer runs whose search hit ``search_limit`` (only possible with
        ``on_limit="continue"``); empty when ``array`` is proved to be the smallest that fits.
    """

    array: OrthogonalArray
    levels: tuple[int, ...]
    factors: tuple[FactorPlacement, ...]
    interactions: tuple[InteractionPlacement, ...]
    free_columns: tuple[int, ...]
    aliases: tuple[Alias, ...]
    unsettled: tuple[str, ...] = ()

    @property
    def proved_smallest(self) -> bool:
        """Whether every catalogue array with fewer runs was searched completely and holds no valid assignment."""
        return not self.unsettled

    def design(self) -> np.ndarray:
        """Factor levels (0-based) of every run, shape (runs, factors)."""
        return np.stack([_factor_codes(self.array, placement) for placement in self.factors], axis=1)


def _codes(array: OrthogonalArray, columns: tuple[int, ...]) -> np.ndarray:
    if len(columns) == 3:
        return 2 * array.table[:, columns[0]] + array.table[:, columns[1]]
    return array.table[:, columns[0]]


def _factor_codes(array: OrthogonalArray, placement: FactorPlacement) -> np.ndarray:
    return np.asarray(placement.level_map)[_codes(array, placement.columns)]


def _label(factors: Sequence[int]) -> str:
    return "x".join(f"F{factor + 1}" for factor in factors)


def _validated(levels: Sequence[int], interactions: Sequence[Sequence[int]]) -> tuple[tuple[int, ...], tuple]:
    counts = level_counts(levels)
    return counts, factor_pairs(interactions, len(counts))


def choose_array(
    levels: Sequence[int],
    interactions: Sequence[Sequence[int]] = (),
    *,
    search_limit: int = DEFAULT_SEARCH_LIMIT,
    on_limit: LimitAction = "error",
) -> Assignment:
    """Pick the smallest catalogue array that fits and assign its columns.

    Parameters
    ----------
    levels : sequence of int
        Level count of each factor.
    interactions : sequence of (int, int)
        0-based factor pairs whose interaction must be estimable (kept off every main effect and each other).
    search_limit : int
        Most candidate placements tried per array before its search is called unsettled.
    on_limit : {"error", "continue"}
        What an unsettled array with fewer runs than the answer does: raise ``DesignError`` (default), or move on
        to larger arrays and name it in ``Assignment.unsettled``.

    Raises
    ------
    DesignError
        If no catalogue array fits (the message says why), or if the search of a smaller array hit
        ``search_limit`` and ``on_limit`` is ``"error"``.
    """
    if on_limit not in LIMIT_ACTIONS:
        raise DesignError(f"on_limit must be one of {', '.join(LIMIT_ACTIONS)}, got {on_limit!r}")
    if int(search_limit) < 1:
        raise DesignError(f"search_limit must be a positive number of placements, got {search_limit}")
    counts, pairs = _validated(levels, interactions)
    needed = sum(level - 1 for level in counts) + sum((counts[a] - 1) * (counts[b] - 1) for a, b in pairs)
    arrays = sorted((get_array(name) for name in catalogue_names()), key=lambda array: array.runs)
    requested = ", ".join(f"{a + 1}x{b + 1}" for a, b in pairs) or "none"
    largest = max(array.runs for array in arrays)
    if needed > largest - 1:
        raise DesignError(
            f"no catalogue array fits levels {list(counts)} with interactions {requested}: they need {needed} "
            f"degrees of freedom, the largest array has {largest - 1}"
        )
    widest = max(max(array.levels) for array in arrays)
    if max(counts) > widest:
        raise DesignError(
            f"no catalogue array fits levels {list(counts)}: no array has a column with {max(counts)} levels "
            f"(the most is {widest}; a factor with fewer levels than its column uses a dummy level)"
        )
    unsettled: list[str] = []
    for runs, group in itertools.groupby(arrays, key=lambda array: array.runs):
        if runs - 1 < needed:
            continue
        found = []
        for array in group:
            search = _Search(array, counts, pairs, int(search_limit))
            best = search.run()
            if best is not None:
                found.append((best[0], array.columns, best[1], search))
            elif search.exhausted:
                unsettled.append(array.name)
        if found:
            _, _, placements, search = min(found, key=lambda item: (item[0], item[1]))
            # Only arrays with fewer runs matter for the guarantee; an unsettled one of the same run count does not.
            smaller = tuple(name for name in unsettled if get_array(name).runs < runs)
            return search.assignment(placements, smaller)
        if unsettled and on_limit == "error":
            raise SearchLimitError(
                f"the search for levels {list(counts)} with interactions {requested} hit the limit of "
                f"{search_limit} placements in {', '.join(unsettled)} without settling whether it fits",
                limit=int(search_limit),
                unsettled=tuple(unsettled),
            )
    reason = (
        "no array with enough degrees of freedom offers columns of the needed levels without confounding a requested "
        "interaction with a main effect or another requested interaction"
    )
    if unsettled:
        reason += f" (the search hit search_limit={search_limit} in {', '.join(unsettled)})"
    raise DesignError(
        f"no catalogue array fits levels {list(counts)} with interactions {requested} ({needed} degrees of freedom): "
        f"{reason}"
    )


@functools.cache
def _sorted_triple(first: int, second: int, third: int) -> tuple[int, int, int]:
    low, middle, high = sorted((first, second, third))
    return low, middle, high


def _groupings(codes: int, levels: int) -> tuple[tuple[int, ...], ...]:
    """Every level map from ``codes`` column codes to ``levels`` factor levels with the class sizes of ``c mod l``.

    Classes are labelled by size (largest first), then by smallest code, so ``c mod l`` itself is in canonical
    form and each grouping appears once.
    """
    shape = sorted(np.bincount(np.arange(codes) % levels).tolist(), reverse=True)
    maps = set()
    for labels in itertools.product(range(levels), repeat=codes):
        classes = [[code for code in range(codes) if labels[code] == level] for level in range(levels)]
        if sorted((len(members) for members in classes), reverse=True) != shape:
            continue
        ordered = sorted(classes, key=lambda members: (-len(members), members[0]))
        level_map = [0] * codes
        for level, members in enumerate(ordered):
            for code in members:
                level_map[code] = level
        maps.add(tuple(level_map))
    canonical = tuple(code % levels for code in range(codes))
    return tuple(sorted(maps, key=lambda level_map: (level_map != canonical, level_map)))


@functools.cache
def _grouping_representatives(order: int, levels: int) -> tuple[tuple[int, ...], ...]:
    """One grouping per orbit under the relabellings ``c -> a c + b`` of GF(order)."""
    field = galois_field(order)
    seen: set[tuple[int, ...]] = set()
    representatives = []
    groupings = _groupings(order, levels)
    for level_map in groupings:
        if level_map in seen:
            continue
        representatives.append(level_map)
        for scale in range(1, order):
            for shift in range(order):
                image = [0] * order
                for code in range(order):
                    image[int(field.add[field.multiply[scale, code], shift])] = level_map[code]
                seen.add(_canonical(tuple(image), levels))
    return tuple(representatives)


def _canonical(level_map: tuple[int, ...], levels: int) -> tuple[int, ...]:
    classes = [[code for code, level in enumerate(level_map) if level == value] for value in range(levels)]
    ordered = sorted(classes, key=lambda members: (-len(members), members[0]))
    result = [0] * len(level_map)
    for value, members in enumerate(ordered):
        for code in members:
            result[code] = value
    return tuple(result)


@dataclass(frozen=True)
class _Candidate:
    """A placement with its column bit mask, main-effect contrast basis and cost (dummy, merged)."""

    index: int
    placement: FactorPlacement
    mask: int
    basis: np.ndarray
    cost: tuple[int, int]


@dataclass(frozen=True)
class _Pool:
    """All candidates for one level count in one array; every basis has ``levels - 1`` columns, so they stack."""

    candidates: tuple[_Candidate, ...]
    bases: np.ndarray
    masks: np.ndarray
    single: np.ndarray
    position: dict[int, int]


def _orthogonal(space: np.ndarray, bases: np.ndarray) -> np.ndarray:
    """Boolean (n,): which of the stacked bases (n, runs, width) are orthogonal to ``space`` (runs, rank)."""
    if space.shape[1] == 0 or bases.shape[0] == 0:
        return np.ones(bases.shape[0], dtype=bool)
    return np.abs(np.matmul(space.T[None], bases)).max(axis=(1, 2)) <= _TOLERANCE


class _LimitReachedError(Exception):
    """Raised inside the search when it has tried ``search_limit`` placements."""


class _Search:
    """Complete depth-first placement of factors with branch and bound on the assignment cost."""

    def __init__(
        self, array: OrthogonalArray, levels: tuple[int, ...], pairs: tuple[tuple[int, int], ...], limit: int
    ) -> None:
        self.array = array
        self.levels = levels
        self.pairs = pairs
        self.limit = limit
        self.steps = 0
        self.exhausted = False
        self.order = self._factor_order()
        self.partners = {f: {g for pair in pairs if f in pair for g in pair if g != f} for f in range(len(levels))}
        # Interchangeable factors (same levels; swapping them maps the requested interactions onto themselves):
        # in non-regular arrays the later one in the search order takes a higher first column.
        self.twins_before = {
            g: [
                f
                for f in self.order[: self.order.index(g)]
                if levels[f] == levels[g] and self.partners[f] - {g} == self.partners[g] - {f}
            ]
            for g in self.order
        }
        self._candidates: dict[tuple, _Candidate] = {}
        self._products: dict[tuple[int, int], np.ndarray | None] = {}
        self._spans: dict[tuple, frozenset] = {}
        self._span_points: dict[frozenset, list[int]] = {}
        self._pools: dict[int, _Pool] = {}
        # Keyed by id of a cached basis; the basis is kept in the value so the id stays valid.
        self._supports: dict[int, tuple[np.ndarray, int]] = {}
        self._column_bases: np.ndarray | None = None
        self._partner_stacks: dict[tuple[int, int], tuple[np.ndarray, np.ndarray]] = {}
        self.regular = regular_parameters(array)
        if self.regular is not None:
            self._set_up_regular(*self.regular)
        self.triples = self._merge_triples()
        self.translations = self._translations()
        # Lowest cost each factor can have in this array, for the branch-and-bound bound.
        self.floor = {factor: self._floor(levels[factor]) for factor in range(len(levels))}

    # ----- set-up ---------------------------------------------------------------------------------------------

    def _factor_order(self) -> list[int]:
        """Heaviest requested interaction first, then always the factor most tied (in interaction dof) to those placed.

        Completing the most constraining interactions early lets the orthogonality checks prune near the root.
        """
        weight = {pair: (self.levels[pair[0]] - 1) * (self.levels[pair[1]] - 1) for pair in self.pairs}
        total = [sum(w for pair, w in weight.items() if factor in pair) for factor in range(len(self.levels))]
        order: list[int] = []
        remaining = set(range(len(self.levels)))
        while remaining:
            links = {
                factor: sum(w for pair, w in weight.items() if factor in pair and set(pair) & set(order))
                for factor in remaining
            }
            if max(links.values()) == 0:
                open_pairs = [pair for pair in self.pairs if set(pair) <= remaining]
                if open_pairs:
                    heaviest = max(open_pairs, key=lambda pair: (weight[pair], -pair[0], -pair[1]))
                    links = {factor: int(factor in heaviest) for factor in remaining}
            factor = min(remaining, key=lambda f: (-links[f], -total[f], -self.levels[f], f))
            order.append(factor)
            remaining.remove(factor)
        return order

    def _merge_triples(self) -> list[tuple[int, int, int]]:
        two_level = [column for column, level in enumerate(self.array.levels) if level == 2]
        table = self.array.table
        where = {table[:, column].tobytes(): column for column in two_level}
        triples: set[tuple[int, int, int]] = set()
        for first, second in itertools.combinations(two_level, 2):
            third = where.get((table[:, first] ^ table[:, second]).tobytes())
            if third is not None:
                triples.add(_sorted_triple(first, second, third))
        return sorted(triples)

    def _translations(self) -> np.ndarray:
        """Column-wise level shifts ``t`` that map the set of runs onto itself (x -> x + t), shape (count, columns).

        Levels add modulo the column's level count (four-level columns: as two bits, by XOR). Each shift is a row
        permutation, so it maps valid assignments to valid assignments.
        """
        table = self.array.table
        levels = np.asarray(self.array.levels)
        four = levels == 4
        rows = {row.tobytes() for row in table}
        shifts = []
        for row in table:
            shift = np.where(four, row ^ table[0], (row - table[0]) % levels)
            moved = np.where(four, table ^ shift, (table + shift) % levels)
            if all(moved_row.tobytes() in rows for moved_row in moved):
                shifts.append(shift)
        return np.array(shifts, dtype=np.int64)

    def _distinct_up_to_shifts(self, options: list[_Candidate], shifts: np.ndarray) -> list[_Candidate]:
        """One candidate per orbit under the level shifts that fix every used column (they fix the state)."""
        if len(shifts) <= 1:
            return options
        kept, seen = [], set()
        for candidate in options:
            placement = candidate.placement
            key = (placement.columns, placement.level_map)
            if key in seen:
                continue
            kept.append(candidate)
            columns = placement.columns
            codes = len(placement.level_map)
            for shift in shifts:
                if len(columns) == 3:
                    offset = 2 * int(shift[columns[0]]) + int(shift[columns[1]])
                    image = [placement.level_map[code ^ offset] for code in range(codes)]
                elif codes == 4:
                    image = [placement.level_map[code ^ int(shift[columns[0]])] for code in range(codes)]
                else:
                    image = [placement.level_map[(code - int(shift[columns[0]])) % codes] for code in range(codes)]
                seen.add((columns, _canonical(tuple(image), placement.levels)))
        return kept

    def _floor(self, level: int) -> tuple[int, int]:
        if level in self.array.levels:
            return (0, 0)
        if any(column_levels > level for column_levels in self.array.levels):
            return (1, 0)
        return (1 if level == 3 else 0, 1)

    def _set_up_regular(self, order: int, basic: int) -> None:
        self.field = galois_field(order)
        self.generators = [np.array(g, dtype=np.int64) for g in regular_generators(order, basic)]
        self.column_of = {tuple(int(v) for v in g): column for column, g in enumerate(self.generators)}
        self.inverse = {value: int(np.nonzero(self.field.multiply[value] == 1)[0][0]) for value in range(1, order)}
        self.representatives = {level: _grouping_representatives(order, level) for level in range(2, order + 1)}

    def _candidate(
        self, levels: int, columns: tuple[int, ...], level_map: tuple[int, ...], basis: np.ndarray | None = None
    ) -> _Candidate:
        key = (levels, columns, level_map)
        candidate = self._candidates.get(key)
        if candidate is None:
            codes = 4 if len(columns) == 3 else self.array.levels[columns[0]]
            if len(columns) == 3:
                kind: PlacementKind = "merged"
            else:
                kind = "column" if codes == levels else "dummy"
            placement = FactorPlacement(-1, levels, columns, kind, level_map)
            if basis is None:
                basis = contrast_basis(np.asarray(level_map)[_codes(self.array, columns)], levels)
            mask = sum(1 << column for column in columns)
            cost = (int(codes > levels), int(kind == "merged"))
            candidate = _Candidate(len(self._candidates), placement, mask, basis, cost)
            self._candidates[key] = candidate
        return candidate

    # ----- regular arrays: span of the used columns ----------------------------------------------------------

    def _normalised(self, vector: np.ndarray) -> tuple[int, ...]:
        last = int(vector[np.nonzero(vector)[0][-1]])
        return tuple(int(v) for v in self.field.multiply[self.inverse[last], vector])

    def _extend(self, span: frozenset, columns: Sequence[int]) -> frozenset:
        key = (span, tuple(columns))
        if key not in self._spans:
            self._spans[key] = self._extended(span, columns)
        return self._spans[key]

    def _extended(self, span: frozenset, columns: Sequence[int]) -> frozenset:
        vectors = set(span)
        for column in columns:
            generator = self.generators[column]
            if tuple(int(v) for v in generator) in vectors:
                continue
            vectors |= {
                tuple(int(v) for v in self.field.add[np.array(vector), self.field.multiply[scale, generator]])
                for vector in vectors
                for scale in range(self.field.order)
            }
        return frozenset(vectors)

    def _span_columns(self, span: frozenset) -> list[int]:
        if span not in self._span_points:
            self._span_points[span] = sorted({self.column_of[self._normalised(np.array(v))] for v in span if any(v)})
        return self._span_points[span]

    # ----- candidates -----------------------------------------------------------------------------------------

    def _general_options(self, level: int, used: int) -> list[_Candidate]:
        specs: list[tuple[tuple[int, ...], tuple[int, ...]]] = []
        for column, column_levels in enumerate(self.array.levels):
            if used >> column & 1 or column_levels < level:
                continue
            specs.extend(((column,), m) for m in _groupings(column_levels, level))
        if level in (3, 4):
            for triple in self.triples:
                if not any(used >> column & 1 for column in triple):
                    specs.extend((triple, m) for m in _groupings(4, level))
        missing = [spec for spec in specs if (level, *spec) not in self._candidates]
        if missing:
            # All bases in one batched SVD: every factor level occurs (columns are balanced), so the rank is
            # levels - 1 and the leading left singular vectors span the centred indicator contrasts.
            factor_levels = np.stack([np.asarray(m)[_codes(self.array, columns)] for columns, m in missing])
            indicators = (factor_levels[:, :, None] == np.arange(level)[None, None, :]).astype(float)
            indicators -= indicators.mean(axis=1, keepdims=True)
            left = np.linalg.svd(indicators, full_matrices=False)[0][:, :, : level - 1]
            for (columns, m), basis in zip(missing, left, strict=True):
                self._candidate(level, columns, m, np.ascontiguousarray(basis))
        return [self._candidate(level, columns, m) for columns, m in specs]

    def _regular_options(self, factor: int, used: int, span: frozenset) -> list[_Candidate]:
        """Candidates up to the symmetries that fix the columns used so far (see the module docstring)."""
        level = self.levels[factor]
        # Called for regular arrays only (the search's other branch handles the rest).
        assert self.regular is not None
        order, _ = self.regular
        inside = [column for column in self._span_columns(span) if not used >> column & 1]
        inside_set = set(self._span_columns(span))
        outside = [column for column in range(self.array.columns) if column not in inside_set]
        options: list[_Candidate] = []
        if level <= order:
            for column in inside:
                options.extend(self._candidate(level, (column,), m) for m in _groupings(order, level))
            if outside:
                options.extend(self._candidate(level, (outside[0],), m) for m in self.representatives[level])
        elif order == 2 and level in (3, 4):
            groupings = _groupings(4, level)
            lines = set()
            # Lines inside the span: every one.
            for first, second in itertools.combinations(inside, 2):
                lines.add(self._line(first, second))
            if outside:
                new = outside[0]
                # Lines meeting the span in one point s: one line per s (all are equivalent under maps fixing S).
                for point in inside:
                    lines.add(self._line(point, new))
                # Lines missing the span: one.
                wider = set(self._span_columns(self._extend(span, [new])))
                beyond = [column for column in range(self.array.columns) if column not in wider]
                if beyond:
                    lines.add(self._line(new, beyond[0]))
            for line in sorted(lines):
                if not any(used >> column & 1 for column in line):
                    options.extend(self._candidate(level, line, m) for m in groupings)
        return options

    def _line(self, first: int, second: int) -> tuple[int, int, int]:
        third = self.column_of[self._normalised(self.field.add[self.generators[first], self.generators[second]])]
        return _sorted_triple(first, second, third)

    # ----- search ---------------------------------------------------------------------------------------------

    def _pool(self, level: int) -> _Pool:
        """Every candidate for a factor with ``level`` levels, with stacked bases for vectorised checks."""
        if level not in self._pools:
            candidates = tuple(self._general_options(level, 0))
            bases = np.stack([c.basis for c in candidates]) if candidates else np.zeros((0, self.array.runs, 1))
            self._pools[level] = _Pool(
                candidates=candidates,
                bases=bases,
                masks=np.array([c.mask for c in candidates], dtype=np.uint64),
                single=np.array([len(c.placement.columns) == 1 for c in candidates], dtype=bool),
                position={c.index: position for position, c in enumerate(candidates)},
            )
        return self._pools[level]

    def _product(self, first: _Candidate, second: _Candidate) -> np.ndarray | None:
        """Interaction basis of two placements, or None when it is not of full rank (not estimable)."""
        if first.index > second.index:
            first, second = second, first
        key = (first.index, second.index)
        if key not in self._products:
            basis = product_basis(first.basis, second.basis)
            full = (first.placement.levels - 1) * (second.placement.levels - 1)
            self._products[key] = basis if basis.shape[1] == full else None
        return self._products[key]

    def run(self) -> tuple[tuple[int, int], dict[int, _Candidate]] | None:
        """Lowest-cost valid placements ``(cost, {factor: candidate})``, or None if none exists or the limit hit."""
        self.best: tuple[tuple[int, int], dict[int, _Candidate]] | None = None
        self.lower = tuple(sum(values) for values in zip(*self.floor.values(), strict=True))
        domains = {f: (np.ones(len(self._pool(self.levels[f]).candidates), dtype=bool), 0) for f in self.order}
        if any(not domain.any() for domain, _ in domains.values()):
            return None
        span = frozenset({(0,) * len(self.generators[0])}) if self.regular else frozenset()
        try:
            self._place(0, {}, 0, span, np.zeros((self.array.runs, 0)), (0, 0), domains, self.translations)
        except _LimitReachedError:
            if self.best is None:
                self.exhausted = True
        return self.best

    def _remaining_dof(self, depth: int) -> int:
        rest = set(self.order[depth:])
        mains = sum(self.levels[factor] - 1 for factor in rest)
        joint = sum((self.levels[a] - 1) * (self.levels[b] - 1) for a, b in self.pairs if a in rest or b in rest)
        return mains + joint

    def _done(self) -> bool:
        return self.best is not None and self.best[0] == self.lower

    def _place(self, depth, placed, used, span, spaces, cost, domains, shifts) -> None:
        if self._done():
            return
        if depth == len(self.order):
            if self.best is None or cost < self.best[0]:
                self.best = (cost, dict(placed))
            return
        if spaces.shape[1] + self._remaining_dof(depth) > self.array.runs - 1:
            return
        rest = self.order[depth:]
        # Each unplaced factor needs one column, or three when only merged columns are left for it.
        least = sum(1 if np.any(domains[f][0] & self._pool(self.levels[f]).single) else 3 for f in rest)
        if least > self.array.columns - used.bit_count():
            return
        rest_floor = [self.floor[factor] for factor in rest[1:]]
        floor = (sum(item[0] for item in rest_floor), sum(item[1] for item in rest_floor))
        factor = self.order[depth]
        pool = self._pool(self.levels[factor])
        domain, applied = domains[factor]
        if applied < spaces.shape[1]:
            domain = domain.copy()
            positions = np.flatnonzero(domain)
            domain[positions] = _orthogonal(spaces[:, applied:], pool.bases[positions])
        if self.regular is None:
            options = [pool.candidates[position] for position in np.flatnonzero(domain)]
            if self.twins_before[factor]:
                floor_column = max(min(placed[f].placement.columns) for f in self.twins_before[factor])
                options = [c for c in options if min(c.placement.columns) > floor_column]
            options.sort(key=lambda candidate: candidate.cost)
            options = self._distinct_up_to_shifts(options, shifts)
        else:
            options = [c for c in self._regular_options(factor, used, span) if domain[pool.position[c.index]]]
        options.sort(key=lambda candidate: candidate.cost)
        for candidate in options:
            total = (cost[0] + candidate.cost[0], cost[1] + candidate.cost[1])
            if self.best is not None and (total[0] + floor[0], total[1] + floor[1]) >= self.best[0]:
                continue
            self.steps += 1
            if self.steps > self.limit:
                raise _LimitReachedError
            new = self._interactions(factor, candidate, placed, spaces)
            if new is None:
                continue
            added = np.hstack(new)
            after = np.hstack([spaces, added])
            support = candidate.mask
            for interaction in new[1:]:
                support |= self._support(interaction)
            next_domains = {}
            for other in rest[1:]:
                other_pool = self._pool(self.levels[other])
                domain, applied = domains[other]
                remaining = domain & ((other_pool.masks & np.uint64(candidate.mask)) == 0)
                # A main effect lies in its columns' contrast spaces: only candidates on a column that the new
                # spaces touch can fail, so only those are checked.
                touched = remaining & ((other_pool.masks & np.uint64(support)) != 0)
                positions = np.flatnonzero(touched)
                remaining[positions] = _orthogonal(after[:, applied:], other_pool.bases[positions])
                applied = after.shape[1]
                if not remaining.any():
                    break
                next_domains[other] = (remaining, applied)
            else:
                placed[factor] = candidate
                if not self._filter_partners(factor, placed, next_domains, added, np.hstack([spaces, added])):
                    del placed[factor]
                    continue
                next_span = self._extend(span, candidate.placement.columns) if self.regular else span
                columns = list(candidate.placement.columns)
                next_shifts = shifts[np.all(shifts[:, columns] == 0, axis=1)] if len(shifts) > 1 else shifts
                self._place(depth + 1, placed, used | candidate.mask, next_span, np.hstack([spaces, added]), total,
                            next_domains, next_shifts)  # fmt: skip
                del placed[factor]
                if self._done():
                    return

    def _filter_partners(self, factor, placed, domains, added, spaces) -> bool:
        """Drop the candidates whose interaction with a placed partner is already impossible.

        Returns False when some domain becomes empty. Only a necessary condition is used (the interaction must be
        of full rank and orthogonal to every space placed so far), so no valid assignment is lost. Partners placed
        earlier were checked against the earlier spaces already; they are checked against ``added`` only.
        """
        for other, (domain, _) in domains.items():
            for first, second in self.pairs:
                if other not in (first, second):
                    continue
                partner = second if first == other else first
                if partner not in placed:
                    continue
                against = spaces if partner == factor else added
                pool = self._pool(self.levels[other])
                positions = np.flatnonzero(domain)
                stacked, estimable = self._partner_products(placed[partner], pool, positions)
                domain[positions[~estimable]] = False
                if estimable.any():
                    domain[positions[estimable]] = _orthogonal(against, stacked)
                if not domain.any():
                    return False
        return True

    def _product_batch(self, partner: _Candidate, candidates: Sequence[_Candidate]) -> list[np.ndarray | None]:
        """``_product(partner, c)`` for each candidate; the ones not cached yet in one batched SVD."""
        missing = [
            c for c in candidates if (min(c.index, partner.index), max(c.index, partner.index)) not in self._products
        ]
        if missing:
            others = np.stack([c.basis for c in missing])
            products = (partner.basis[None, :, :, None] * others[:, :, None, :]).reshape(
                len(missing), self.array.runs, -1
            )
            products -= products.mean(axis=1, keepdims=True)
            left, singular, _ = np.linalg.svd(products, full_matrices=False)
            full = products.shape[2]
            for candidate, vectors, values in zip(missing, left, singular, strict=True):
                estimable = values[-1] > _TOLERANCE * max(1.0, float(values[0]))
                key = (min(candidate.index, partner.index), max(candidate.index, partner.index))
                self._products[key] = np.ascontiguousarray(vectors[:, :full]) if estimable else None
        return [self._product(partner, c) for c in candidates]

    def _partner_products(self, partner: _Candidate, pool: _Pool, positions: np.ndarray):
        """Stacked interaction bases of ``partner`` with the pool's candidates at ``positions`` that are estimable.

        Returns ``(stacked, estimable)``: bases (m, runs, width) of the estimable ones, and a boolean per position.
        Small pools are computed whole once per partner and sliced.
        """
        if len(pool.candidates) <= _WHOLE_POOL:
            key = (partner.index, id(pool))
            if key not in self._partner_stacks:
                products = self._product_batch(partner, pool.candidates)
                width = (partner.placement.levels - 1) * (pool.candidates[0].placement.levels - 1)
                filler = np.zeros((self.array.runs, width))
                self._partner_stacks[key] = (
                    np.stack([filler if product is None else product for product in products]),
                    np.array([product is not None for product in products], dtype=bool),
                )
            stacked, valid = self._partner_stacks[key]
            estimable = valid[positions]
            return stacked[positions[estimable]], estimable
        products = self._product_batch(partner, [pool.candidates[position] for position in positions])
        estimable = np.array([product is not None for product in products], dtype=bool)
        kept = [product for product in products if product is not None]
        stacked = np.stack(kept) if kept else np.zeros((0, self.array.runs, 1))
        return stacked, estimable

    def _support(self, space: np.ndarray) -> int:
        """Bit mask of the columns whose contrast space is not orthogonal to ``space`` (cached per basis object)."""
        key = id(space)
        if key not in self._supports:
            if self._column_bases is None:
                bases = [contrast_basis(self.array.table[:, k], level) for k, level in enumerate(self.array.levels)]
                self._column_bases = np.hstack(bases)
                self._column_owner = np.repeat(np.arange(self.array.columns), [b.shape[1] for b in bases])
            touched = np.abs(space.T @ self._column_bases).max(axis=0) > _TOLERANCE / 10
            self._supports[key] = (space, sum(1 << int(k) for k in np.unique(self._column_owner[touched])))
        return self._supports[key][1]

    def _interactions(self, factor, candidate, placed, spaces) -> list[np.ndarray] | None:
        """The candidate's main-effect basis and its requested interactions with placed factors, or None if invalid.

        The candidate's main effect is already orthogonal to ``spaces`` (its domain was filtered).
        """
        new = [candidate.basis]
        for first, second in self.pairs:
            other = second if first == factor else first if second == factor else None
            if other is None or other not in placed:
                continue
            partner = placed[other]
            interaction = self._product(candidate, partner)
            if interaction is None or _overlaps(spaces, interaction):
                return None
            if any(_overlaps(space, interaction) for space in new):
                return None
            new.append(interaction)
        return new

    # ----- result ---------------------------------------------------------------------------------------------

    def assignment(self, chosen: dict[int, _Candidate], unsettled: tuple[str, ...]) -> Assignment:
        array = self.array
        placements = tuple(
            FactorPlacement(factor, p.levels, p.columns, p.kind, p.level_map)
            for factor in range(len(self.levels))
            for p in [chosen[factor].placement]
        )
        mains = {factor: chosen[factor].basis for factor in range(len(self.levels))}
        columns = [contrast_basis(array.table[:, column], level) for column, level in enumerate(array.levels)]
        interactions = []
        carried: set[int] = set()
        for first, second in self.pairs:
            space = product_basis(mains[first], mains[second])
            carriers = tuple(column for column in range(array.columns) if spaces_overlap(columns[column], space))
            carried.update(carriers)
            interactions.append(InteractionPlacement((first, second), carriers))
        holding = {column for placement in placements for column in placement.columns}
        free = tuple(column for column in range(array.columns) if column not in holding and column not in carried)
        unrequested = {
            pair: product_basis(mains[pair[0]], mains[pair[1]])
            for pair in itertools.combinations(range(len(self.levels)), 2)
            if pair not in self.pairs
        }
        effects: list[tuple[tuple[int, ...], np.ndarray]] = [
            ((factor,), mains[factor]) for factor in range(len(self.levels))
        ]
        effects += [(pair, product_basis(mains[pair[0]], mains[pair[1]])) for pair in self.pairs]
        aliases = []
        for effect, space in effects:
            hits = tuple(
                _label(pair) for pair, other in unrequested.items() if pair != effect and spaces_overlap(space, other)
            )
            if hits:
                aliases.append(Alias(_label(effect), hits, tuple(effect)))
        return Assignment(
            array=array,
            levels=self.levels,
            factors=placements,
            interactions=tuple(interactions),
            free_columns=free,
            aliases=tuple(aliases),
            unsettled=unsettled,
        )


def _overlaps(first: np.ndarray, second: np.ndarray) -> bool:
    if first.shape[1] == 0 or second.shape[1] == 0:
        return False
    return bool(np.max(np.abs(first.T @ second)) > _TOLERANCE)
