"""Model terms: a main effect or an interaction, named by its factors joined with ``x`` (``"AxB"``, ``"AxBxC"``).

A term is a sorted tuple of 0-based factor indices. Text forms accepted by ``parse_term``: ``"AxB"``, ``"A*B"``,
``"A:B"`` (``x`` is resolved against the factor names, so names that contain an ``x`` still work when the split is
unambiguous).
"""

from __future__ import annotations

import re
from collections.abc import Sequence

from robotol.errors import DesignError, UnknownNameError

Term = tuple[int, ...]


def term_name(term: Term, factor_names: Sequence[str]) -> str:
    """The display name of ``term``: its factor names joined with ``x``."""
    return "x".join(factor_names[index] for index in term)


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


def parse_term(term: str | Sequence[str], factor_names: Sequence[str]) -> Term:
    """Parse ``term`` (text such as ``"AxB"`` or a sequence of factor names) into a sorted index tuple."""
    names = list(factor_names)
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
