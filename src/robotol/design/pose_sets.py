"""Pose sets: many nominal poses at once, from a grid, a low-discrepancy sample or a CSV file.

A pose set covers a region of the workspace, either in joint space (a box of joint values within the limits) or
in Cartesian space (a box of tool positions with one orientation, each point solved by inverse kinematics).
Every generated pose gets a stable name, ``<prefix>-<index>`` with the 1-based index of its point in the set
(zero-padded to at least four digits): the same set definition names the same point alike in every run, and a
Cartesian point that cannot be reached leaves its name unused (it is listed, never silently dropped).

Samples use :mod:`scipy.stats.qmc` (scrambled Sobol or Latin hypercube), seeded, so the same seed gives the same
points. A Sobol sample of a power-of-two size keeps the sequence's balance; other sizes take its first points.

Public names: ``POSE_SET_METHODS``, ``CartesianSolution`` (frozen), ``pose_set_names(prefix, count)``,
``grid_points(lower, upper, points) -> (P, d)``, ``grid_weights(lower, upper, points) -> (P,)``,
``sample_points(lower, upper, count, *, method, seed) -> (P, d)``, ``solve_cartesian_points(robot, positions,
rotation=None, *, initial=None) -> CartesianSolution``, ``read_pose_rows(path, width, *, source) -> (values
(rows, width), line numbers)``.
"""

from __future__ import annotations

import csv
import os
import warnings
from dataclasses import dataclass

import numpy as np

from robotol.compat import generator_keyword
from robotol.design.validation import whole_number
from robotol.errors import DesignError, UnreachablePoseError
from robotol.files import decode_text, parse_number, parse_number_cells, read_bounded
from robotol.kinematics.inverse import inverse_kinematics
from robotol.options import POSE_SET_METHODS as POSE_SET_METHODS

MAX_CSV_BYTES = 64 * 2**20
"""Largest pose CSV file (bytes): about a million rows of six joint values."""


def pose_set_names(prefix: str, count: int) -> tuple[str, ...]:
    """``count`` names ``prefix-0001``, ``prefix-0002``, ... (at least four digits, more for larger sets)."""
    width = max(4, len(str(count)))
    return tuple(f"{prefix}-{index:0{width}d}" for index in range(1, count + 1))


def _bounds(lower, upper) -> tuple[np.ndarray, np.ndarray]:
    low = np.asarray(lower, dtype=float)
    high = np.asarray(upper, dtype=float)
    if low.ndim != 1 or low.shape != high.shape or low.size == 0:
        raise DesignError(f"pose set bounds must be two vectors of one length; got shapes {low.shape}, {high.shape}")
    if not (np.all(np.isfinite(low)) and np.all(np.isfinite(high))) or np.any(low > high):
        raise DesignError(f"pose set bounds must be finite with lower <= upper; got {low.tolist()}, {high.tolist()}")
    return low, high


def _axis_values(low: float, high: float, points: int) -> np.ndarray:
    # One point stands for the whole range: its middle, not one end.
    return np.array([(low + high) / 2.0]) if points == 1 else np.linspace(low, high, points)


def _points_per_axis(points, dimension: int) -> np.ndarray:
    given = np.asarray(points, dtype=object).reshape(-1).tolist()
    counts = [whole_number(value) for value in given]
    if any(count is None or count < 1 for count in counts):
        raise DesignError(f"a grid needs a whole number >= 1 of points per axis; got {given}")
    return np.broadcast_to(np.array(counts, dtype=int), (dimension,))


def grid_points(lower, upper, points: int | tuple[int, ...]) -> np.ndarray:
    """The points (P, d) of a regular grid over the box ``[lower, upper]`` (d,), ``points`` per axis.

    The last axis varies fastest. An axis with one point takes the middle of its range; a degenerate range
    (lower = upper) gives that one value whatever the count.
    """
    low, high = _bounds(lower, upper)
    counts = _points_per_axis(points, low.size)
    axes = [_axis_values(low[axis], high[axis], int(counts[axis])) for axis in range(low.size)]
    mesh = np.meshgrid(*axes, indexing="ij")
    return np.stack([values.reshape(-1) for values in mesh], axis=1)


def grid_weights(lower, upper, points: int | tuple[int, ...]) -> np.ndarray:
    """The volume (P,) each point of :func:`grid_points` stands for: the trapezoid rule's cell share per axis.

    An inner point of an axis stands for one spacing, an end point for half of one; the weights sum to the box's
    volume over its non-degenerate axes.
    """
    low, high = _bounds(lower, upper)
    counts = _points_per_axis(points, low.size)
    per_axis = []
    for axis in range(low.size):
        count, span = int(counts[axis]), float(high[axis] - low[axis])
        if count == 1:
            per_axis.append(np.array([span if span > 0.0 else 1.0]))
            continue
        weights = np.full(count, span / (count - 1))
        weights[[0, -1]] /= 2.0
        per_axis.append(weights)
    mesh = np.meshgrid(*per_axis, indexing="ij")
    return np.prod(np.stack([values.reshape(-1) for values in mesh], axis=1), axis=1)


def sample_points(lower, upper, count: int, *, method: str, seed: int) -> np.ndarray:
    """``count`` points (count, d) of a scrambled, seeded low-discrepancy sample in the box ``[lower, upper]``.

    ``method``: ``"sobol"`` or ``"latin-hypercube"``. Degenerate axes (lower = upper) take their one value.
    """
    low, high = _bounds(lower, upper)
    number = whole_number(count)
    if number is None or number < 1:
        raise DesignError(f"a sample needs a whole number >= 1 of points; got {count!r}")
    count = number
    if method not in ("sobol", "latin-hypercube"):
        raise DesignError(f"unknown sampling method {method!r}; valid: sobol, latin-hypercube")
    from scipy.stats import qmc  # imported here: scipy.stats takes about 0.35 s to import

    kind = qmc.Sobol if method == "sobol" else qmc.LatinHypercube
    engine = kind(low.size, scramble=True, **{generator_keyword(kind): np.random.default_rng(seed)})
    with warnings.catch_warnings():
        # Sobol warns about sizes that are not powers of two; the module docstring says what that means.
        warnings.simplefilter("ignore", category=UserWarning)
        unit = engine.random(count)
    return low + unit * (high - low)


@dataclass(frozen=True, eq=False)
class CartesianSolution:
    """Cartesian points solved by inverse kinematics.

    Attributes
    ----------
    joints : ndarray (R, n)
        Joint values of the R reachable points, in point order.
    reachable : ndarray (P,) bool
        Which points were reached.
    reasons : tuple of str
        Why each unreachable point was not reached (in point order, one per False in ``reachable``).
    """

    joints: np.ndarray
    reachable: np.ndarray
    reasons: tuple[str, ...]


def solve_cartesian_points(
    robot, positions: np.ndarray, rotation: np.ndarray | None = None, *, initial: np.ndarray | None = None
) -> CartesianSolution:
    """Solve each target position (P, 3) with the orientation ``rotation`` (3, 3) or position only.

    Every point is solved on its own from the same start (``initial``, default the middle of the joint limits)
    with :func:`robotol.kinematics.inverse_kinematics`' defaults, so a point gives the same joints as the same
    target written as a single pose.
    """
    targets = np.asarray(positions, dtype=float).reshape(-1, 3)
    reachable = np.zeros(targets.shape[0], dtype=bool)
    solutions = []
    reasons = []
    for index, target in enumerate(targets):
        try:
            solutions.append(inverse_kinematics(robot, target, rotation, initial=initial))
            reachable[index] = True
        except UnreachablePoseError as error:
            reasons.append(str(error))
    joints = np.array(solutions, dtype=float).reshape(-1, robot.n_joints)
    return CartesianSolution(joints=joints, reachable=reachable, reasons=tuple(reasons))


def _looks_numeric(text: str) -> bool:
    try:
        parse_number(text)
    except ValueError:
        return False
    return True


def read_pose_rows(
    path: str | os.PathLike[str], width: int | tuple[int, ...], *, source: str
) -> tuple[np.ndarray, tuple[int, ...]]:
    """The rows (rows, w) of a pose CSV file and their 1-based line numbers: one pose a row, ``width`` numbers a
    row (or any one of the widths).

    Blank lines and lines starting with ``#`` are skipped; a first row without any number is a header. Every
    problem is one :class:`DesignError` line naming ``source`` and the line number (a ragged row, an empty,
    non-numeric or non-finite cell, no data rows).
    """
    widths = (width,) if isinstance(width, int) else tuple(width)
    expected = " or ".join(str(value) for value in widths)
    try:
        content = read_bounded(path, MAX_CSV_BYTES)
    except (OSError, ValueError) as error:
        reason = error.strerror if isinstance(error, OSError) and error.strerror else type(error).__name__
        raise DesignError(f"{source}: cannot read the pose CSV file: {reason}") from None
    if content is None:
        raise DesignError(f"{source}: larger than {MAX_CSV_BYTES // 2**20} MiB; a pose CSV has one row per pose")
    try:
        text = decode_text(content, "a pose CSV file")
    except ValueError as error:
        raise DesignError(f"{source}: {error}") from None
    numbered = [
        (number, [cell.strip() for cell in row])
        for number, row in enumerate(csv.reader(text.splitlines()), start=1)
        if row and any(cell.strip() for cell in row) and not row[0].lstrip().startswith("#")
    ]
    if numbered and not any(_looks_numeric(cell) for cell in numbered[0][1] if cell):
        numbered = numbered[1:]
    if not numbered:
        raise DesignError(f"{source}: no data rows; expected one pose a row with {expected} numbers")
    row_width = len(numbered[0][1])
    if row_width not in widths:
        raise DesignError(f"{source}: line {numbered[0][0]}: {row_width} cells, expected {expected} (one pose a row)")
    rows = []
    for number, cells in numbered:
        if len(cells) != row_width:
            raise DesignError(
                f"{source}: line {number}: {len(cells)} cells, expected {row_width} as in the first row (ragged row)"
            )
        try:
            rows.append(parse_number_cells(cells))
        except ValueError as error:
            raise DesignError(f"{source}: line {number}: {error}") from None
    return np.array(rows, dtype=float), tuple(number for number, _ in numbered)
