"""Model terms: a main effect or an interaction, as the factors it involves (by index).

A :class:`Term` is a typed value: its sorted 0-based factor indices, its order (1 for a main effect), and a display
name (the factor names joined with ``x``, ``"AxB"``) that is for display only and never read back: code that needs
to know whether a row is a main effect asks ``term.order``, not the name.

Text is read only where a user writes a term (an interaction or a pooled term in a study file or on the command
line): ``parse_term`` accepts ``"AxB"``, ``"A*B"``, ``"A:B"`` (``x`` is resolved against the factor names, so names
that contain an ``x`` still work when the split is unambiguous) or a sequence of factor names.

Public names: ``Term``, ``model_term``, ``parse_term``, ``term_name``, ``interaction_readings``.
"""

from __future__ import annotations

import dataclasses
import re
from collections.abc import Sequence
from dataclasses import dataclass

from robotol.errors import DesignError, UnknownNameError

TermIndices = tuple[int, ...]


@dataclass(frozen=True, order=True)
class Term:
    """A term of an ANOVA model: a main effect (one factor) or an interaction (two or more).

    Attributes
    ----------
    factors : the 0-based indices of the factors it involves, sorted
    name : display name (factor names joined with ``x``); not part of equality, never parsed back
    """

    factors: TermIndices
    name: str = dataclasses.field(default="", compare=False)

    @property
    def order(self) -> int:
        """The number of factors: 1 for a main effect, 2 for a two-factor interaction, ..."""
        return len(self.factors)

    @property
    def is_main_effect(self) -> bool:
        """Whether the term is the main effect of one factor."""
        return len(self.factors) == 1

    def __str__(self) -> str:
        return self.name


def term_name(term: Term | TermIndices, factor_names: Sequence[str]) -> str:
    """The display name of ``term``: its factor names joined with ``x``."""
    indices = term.factors if isinstance(term, Term) else term
    return "x".join(factor_names[index] for index in indices)


def model_term(indices: Sequence[int], factor_names: Sequence[str]) -> Term:
    """The :class:`Term` of the factors ``indices`` (0-based, any order), named from ``factor_names``."""
    ordered = tuple(sorted(int(index) for index in indices))
    if not ordered or ordered[0] < 0 or ordered[-1] >= len(factor_names) or len(set(ordered)) != len(ordered):
        raise DesignError(f"term of factors {list(ordered)}: expected distinct indices 0 .. {len(factor_names) - 1}")
    return Term(ordered, term_name(ordered, factor_names))


def _split_on_x(text: str, names: set[str]) -> list[list[str]]:
    # Every way of cutting ``text`` at some of its "x" characters into known factor names.
    results = [[text]] if text in names else []
    for position, character in enumerate(text):
        if character == "x" and text[:position] in names:
            results.extend([text[:position], *rest] for rest in _split_on_x(text[position + 1 :], names))
    return results


def interaction_readings(text: str, factor_names: Sequence[str]) -> list[list[str]]:
    """Every way ``text`` reads as an interaction of two or more of ``factor_names`` joined with ``x``
    (``"theta1xtheta2"`` with factors theta1 and theta2 -> ``[["theta1", "theta2"]]``)."""
    return [split for split in _split_on_x(text, set(factor_names)) if len(split) > 1]


def parse_term(term: Term | str | Sequence[str], factor_names: Sequence[str]) -> TermIndices:
    """Read ``term`` (a :class:`Term`, text such as ``"AxB"`` or a sequence of factor names) as a sorted index tuple."""
    names = list(factor_names)
    if isinstance(term, Term):
        if any(not 0 <= index < len(names) for index in term.factors):
            raise UnknownNameError(f"term {term.name or term.factors!r}: factor index out of range for {len(names)}")
        return term.factors
    if isinstance(term, str):
        text = term.strip()
        if re.search(r"[*:]", text):
            parts = [part.strip() for part in re.split(r"[*:]", text)]
        else:
            splits = _split_on_x(text, set(names))
            if len(splits) > 1:
                raise DesignError(f"term {term!r} is ambiguous with factors {', '.join(names)}; join names with '*'")
            if not splits:
                raise UnknownNameError(
                    f"term {term!r}: cannot read it as factor names joined by 'x' (or '*'); factors: {', '.join(names)}"
                )
            parts = splits[0]
    else:
        parts = [str(part) for part in term]
    unknown = [part for part in parts if part not in names]
    if unknown:
        raise UnknownNameError(f"term {term!r}: unknown factor {unknown[0]!r}; factors: {', '.join(names)}")
    indices = tuple(sorted(names.index(part) for part in parts))
    if len(set(indices)) != len(indices):
        raise DesignError(f"term {term!r} names a factor twice")
    return indices
