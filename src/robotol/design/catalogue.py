"""The catalogue of standard Taguchi orthogonal arrays.

Regular arrays (``L4``, ``L8``, ``L16``, ``L32``, ``L64`` over GF(2); ``L9``, ``L27``, ``L81`` over GF(3);
``L16(4^5)`` over GF(4); ``L25(5^6)`` over GF(5)) are built by construction in Taguchi's standard column order.
The others are read from the CSV files in ``robotol/design/data``, each of which states its provenance in its
header comments.

Standard column order of a regular array with ``k`` basic factors over GF(q) (run digits ``x1 .. xk``, ``x1``
slowest): basic factor ``b`` first gets its own column ``xb``, followed by ``xb + c1 x1 + ... + c(b-1) x(b-1)`` for
every non-zero coefficient vector ``(c1, ..., c(b-1))``, enumerated with ``c1`` fastest. For two levels this puts
the basic columns at 1, 2, 4, 8, ... and column ``i XOR j`` carries the interaction of columns ``i`` and ``j``.
"""

from __future__ import annotations

import functools
import itertools
from dataclasses import dataclass
from importlib import resources

import numpy as np

from robotol.design.arrays import OrthogonalArray, format_name, parse_name
from robotol.errors import DataFileError, UnknownNameError

# GF(4) = GF(2)[x] / (x^2 + x + 1) with element e <-> bits of e as polynomial coefficients (2 = x, 3 = x + 1),
# the labelling under which the construction reproduces Taguchi's L16(4^5).
_GF4_MULTIPLY = np.array([[0, 0, 0, 0], [0, 1, 2, 3], [0, 2, 3, 1], [0, 3, 1, 2]], dtype=np.int64)


@dataclass(frozen=True)
class GaloisField:
    """Arithmetic of GF(q) for q prime or q = 4, elements 0 .. q-1.

    Attributes
    ----------
    order : int
        The field size q.
    add : numpy.ndarray
        Shape (q, q), ``add[a, b] = a + b``.
    multiply : numpy.ndarray
        Shape (q, q), ``multiply[a, b] = a * b``.
    """

    order: int
    add: np.ndarray
    multiply: np.ndarray


@functools.cache
def galois_field(order: int) -> GaloisField:
    """GF(``order``) for a prime ``order`` or 4."""
    elements = np.arange(order)
    if order == 4:
        add = elements[:, None] ^ elements[None, :]
        multiply = _GF4_MULTIPLY
    elif order >= 2 and all(order % divisor for divisor in range(2, int(order**0.5) + 1)):
        add = (elements[:, None] + elements[None, :]) % order
        multiply = (elements[:, None] * elements[None, :]) % order
    else:
        raise UnknownNameError(f"GF({order}) is not supported; valid orders are primes and 4")
    add.flags.writeable = False
    multiply.flags.writeable = False
    return GaloisField(order=order, add=add, multiply=multiply)


def regular_generators(order: int, basic: int) -> tuple[tuple[int, ...], ...]:
    """Coefficient vectors (over the ``basic`` run digits) of the columns of a regular array, standard order."""
    generators: list[tuple[int, ...]] = []
    for factor in range(basic):
        own = tuple(1 if position == factor else 0 for position in range(basic))
        generators.append(own)
        # itertools.product varies its last position fastest; reversing makes c1 the fastest coefficient.
        for reversed_coefficients in itertools.product(range(order), repeat=factor):
            coefficients = tuple(reversed(reversed_coefficients))
            if any(coefficients):
                generators.append(coefficients + (1,) + (0,) * (basic - factor - 1))
    return tuple(generators)


def regular_array(order: int, basic: int) -> OrthogonalArray:
    """The regular array L(q^k) over GF(q) with ``basic`` = k basic factors, in Taguchi's standard column order."""
    field = galois_field(order)
    runs = order**basic
    # Run digits, x1 slowest: the same order as a full factorial of the basic factors.
    digits = np.stack(np.meshgrid(*[np.arange(order)] * basic, indexing="ij"), axis=-1).reshape(runs, basic)
    generators = np.array(regular_generators(order, basic), dtype=np.int64)
    table = np.zeros((runs, len(generators)), dtype=np.int64)
    for position in range(basic):
        products = field.multiply[generators[None, :, position], digits[:, position, None]]
        table = field.add[table, products]
    levels = (order,) * len(generators)
    return OrthogonalArray(
        name=format_name(runs, levels),
        table=table,
        levels=levels,
        provenance=(
            f"constructed over GF({order}) from {basic} basic columns in Taguchi's standard column order "
            f"(robotol.design.catalogue.regular_array)"
        ),
    )


# Regular arrays: full name -> (field order, number of basic columns).
_REGULAR = {
    "L4(2^3)": (2, 2),
    "L8(2^7)": (2, 3),
    "L16(2^15)": (2, 4),
    "L32(2^31)": (2, 5),
    "L64(2^63)": (2, 6),
    "L9(3^4)": (3, 2),
    "L27(3^13)": (3, 3),
    "L81(3^40)": (3, 4),
    "L16(4^5)": (4, 2),
    "L25(5^6)": (5, 2),
}

# Stored arrays: full name -> data file in robotol/design/data.
_STORED = {
    "L12(2^11)": "L12_2^11.csv",
    "L18(2^1 3^7)": "L18_2^1_3^7.csv",
    "L32(2^1 4^9)": "L32_2^1_4^9.csv",
    "L36(2^11 3^12)": "L36_2^11_3^12.csv",
    "L36(2^3 3^13)": "L36_2^3_3^13.csv",
    "L50(2^1 5^11)": "L50_2^1_5^11.csv",
    "L54(2^1 3^25)": "L54_2^1_3^25.csv",
}

# Short names mean the pure two- or three-level array (Taguchi's usage); L36 means Taguchi's unprimed L36(2^11 3^12),
# L'36 = L36(2^3 3^13) needs its full name, as do L16(4^5) and L32(2^1 4^9).
_SHORT = {
    "L4": "L4(2^3)",
    "L8": "L8(2^7)",
    "L9": "L9(3^4)",
    "L12": "L12(2^11)",
    "L16": "L16(2^15)",
    "L18": "L18(2^1 3^7)",
    "L25": "L25(5^6)",
    "L27": "L27(3^13)",
    "L32": "L32(2^31)",
    "L36": "L36(2^11 3^12)",
    "L50": "L50(2^1 5^11)",
    "L54": "L54(2^1 3^25)",
    "L64": "L64(2^63)",
    "L81": "L81(3^40)",
}


def catalogue_names() -> tuple[str, ...]:
    """Full names of every catalogue array, by run count then name."""
    names = [*_REGULAR, *_STORED]
    return tuple(sorted(names, key=lambda name: (parse_name(name)[0], len(parse_name(name)[1]), name)))


def resolve_name(name: str) -> str:
    """The full catalogue name for a short or full name (spaces and case of the ``L`` are not significant)."""
    text = " ".join(str(name).split())
    candidate = text[:1].upper() + text[1:]
    if candidate in _SHORT:
        return _SHORT[candidate]
    compact = {full.replace(" ", ""): full for full in catalogue_names()}
    key = candidate.replace(" ", "").replace("x", "").replace("*", "")
    if key in compact:
        return compact[key]
    valid = ", ".join([*_SHORT, *catalogue_names()])
    raise UnknownNameError(f"unknown orthogonal array {name!r}; valid names: {valid}")


def get_array(name: str) -> OrthogonalArray:
    """The catalogue array with the given short (``"L8"``) or full (``"L8(2^7)"``) name.

    Raises
    ------
    UnknownNameError
        If the name is not in the catalogue; the message lists the valid names.
    """
    return _load(resolve_name(name))


def regular_parameters(array: OrthogonalArray) -> tuple[int, int] | None:
    """``(field order, basic columns)`` if ``array`` is a catalogue regular array (same table), else None."""
    parameters = _REGULAR.get(array.name)
    if parameters is None or not np.array_equal(array.table, _load(array.name).table):
        return None
    return parameters


@functools.cache
def _load(full_name: str) -> OrthogonalArray:
    if full_name in _REGULAR:
        return regular_array(*_REGULAR[full_name])
    return _read_stored(full_name, _STORED[full_name])


def _read_stored(full_name: str, filename: str) -> OrthogonalArray:
    """Read a stored array: ``#`` header lines (provenance), then rows of comma-separated 1-based levels."""
    text = resources.files("robotol.design").joinpath("data", filename).read_text(encoding="utf-8")
    comments = [line[1:].strip() for line in text.splitlines() if line.startswith("#")]
    rows = [line for line in text.splitlines() if line.strip() and not line.startswith("#")]
    try:
        table = np.array([[int(cell) for cell in row.split(",")] for row in rows], dtype=np.int64) - 1
    except ValueError as error:
        raise DataFileError(f"stored array {filename}: {error}") from None
    runs, levels = parse_name(full_name)
    if table.shape != (runs, len(levels)):
        raise DataFileError(f"stored array {filename}: shape {table.shape}, expected {(runs, len(levels))}")
    provenance = " ".join(line for line in comments if line)
    return OrthogonalArray(name=full_name, table=table, levels=levels, provenance=provenance)
