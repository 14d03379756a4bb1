"""Population statistics of a sampled error against an upper limit: yield, quantiles, histograms, capability.

Every sampled robot (one deviation set) has an error y at every pose; a spec is an upper limit on y applying at a
subset of the poses (the *spec poses*). Per case:

- *counts* (integers): robots within the limit at each pose, and at every spec pose at once (the *yield*);
- *histograms* (integers) of y per pose and of the worst spec pose per robot (max over spec poses of y), on fixed
  log-spaced bins relative to the limit (:class:`HistogramBins`);
- the exact maximum and minimum seen, and the sums of the worst-pose error and its square.

Integers merge exactly, so a population counted in pieces (chunks, tasks) gives the same counts and histograms
as in one piece (:meth:`PopulationCounts.merge`). Memory is bounded by the histograms, whatever the sample count.

Derived statistics (:func:`population_statistics`):

- yields with exact binomial (Clopper-Pearson) intervals and the out-of-spec rate in ppm;
- quantiles 0.5, 0.9, 0.95, 0.99, 0.9973 and the maximum, by the inverted empirical CDF (the smallest y with at
  least q N robots at or below it): exact from the stored population when it fits the memory budget, otherwise
  the upper edge of the histogram bin holding it (an upper bound within the bins' relative resolution);
- the one-sided capability index Cpu = (USL - mean) / (3 sigma) of the error. An error norm is not normally
  distributed (it is positive and skewed), so Cpu is a convention for comparison; the yield is the fact.

Public names
------------
``QUANTILE_LEVELS``, ``HistogramBins``, ``PopulationCounts``, ``population_counts(errors, limit, spec_poses,
bins)``, ``PopulationPiece``, ``population_piece(per_pose, bins, spec_poses, store=...)``,
``PopulationAccumulator``, ``PopulationStatistics``, ``population_statistics(...)``,
``clopper_pearson(within, samples, confidence)``, ``capability_index(limit, mean, standard_deviation)``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy import special

from robotol.display import Displayed, frame_from_columns, freeze_arrays
from robotol.errors import RobotolError

QUANTILE_LEVELS: tuple[float, ...] = (0.5, 0.9, 0.95, 0.99, 0.9973)
"""The quantile levels reported (the maximum seen is reported beside them)."""


@dataclass(frozen=True)
class HistogramBins:
    """Fixed log-spaced bins of the error relative to the limit: ``per_decade`` bins from ``low`` to ``high``
    times ``limit``, plus an underflow bin (below ``low * limit``, index 0) and an overflow bin (at or above
    ``high * limit``, index ``count + 1``).

    Log spacing gives the same relative resolution at every error size: 400 bins per decade make each bin
    ``10**(1/400) - 1`` = 0.58 % of its value wide.
    """

    limit: float
    low: float = 1e-3
    high: float = 1e2
    per_decade: int = 400

    def __post_init__(self) -> None:
        if not (math.isfinite(self.limit) and self.limit > 0.0):
            raise RobotolError(f"the spec limit must be finite and > 0; got {self.limit!r}")
        if not (0.0 < self.low < self.high) or self.per_decade < 1:
            raise RobotolError("histogram bins need 0 < low < high and per_decade >= 1")

    @property
    def count(self) -> int:
        """Number of regular bins (without the underflow and overflow bins)."""
        return round(math.log10(self.high / self.low) * self.per_decade)

    @property
    def edges(self) -> np.ndarray:
        """(count + 1,) bin edges in the error's unit."""
        return self.limit * self.low * 10.0 ** (np.arange(self.count + 1) / self.per_decade)

    @property
    def relative_resolution(self) -> float:
        """Width of a bin relative to its lower edge."""
        return 10.0 ** (1.0 / self.per_decade) - 1.0

    def index(self, errors: np.ndarray) -> np.ndarray:
        """Bin index in [0, count + 1] of each error (same shape); 0 and count + 1 are under- and overflow."""
        with np.errstate(divide="ignore", invalid="ignore"):
            position = np.log10(errors)
        # One shifted, clipped copy: truncation is the floor once every value is >= 0; an error of exactly zero
        # (log -inf) lands in the underflow bin.
        position -= math.log10(self.limit * self.low)
        position *= self.per_decade
        position += 1.0
        np.clip(position, 0.0, self.count + 1.0, out=position)
        return position.astype(np.int64)


def _bincount(indices: np.ndarray, length: int) -> np.ndarray:
    """Histogram of integer bin ``indices`` (..., N) along the last axis, (..., length), int64."""
    rows = int(np.prod(indices.shape[:-1], dtype=np.int64))
    flat = indices.reshape(rows, -1)
    flat += (np.arange(rows, dtype=np.int64) * length)[:, np.newaxis]  # one histogram per row, side by side
    counts = np.bincount(flat.ravel(), minlength=rows * length)
    return counts.reshape(*indices.shape[:-1], length).astype(np.int64, copy=False)


@dataclass(frozen=True, eq=False)
class PopulationCounts:
    """The mergeable summary of a population of errors against a limit.

    Attributes
    ----------
    bins : HistogramBins
    spec_poses : ndarray (P,) bool
        Poses where the limit applies.
    samples : int
        Robots counted.
    within : ndarray (cases, P) int64
        Robots with y <= limit at each pose.
    within_all : ndarray (cases,) int64
        Robots with y <= limit at every spec pose at once.
    histogram : ndarray (cases, P, bins.count + 2) int64
        Per-pose histogram of y (underflow first, overflow last).
    worst_histogram : ndarray (cases, bins.count + 2) int64
        Histogram of the worst spec pose's error per robot.
    maximum, minimum : ndarray (cases, P)
        Largest and smallest y seen.
    worst_sum, worst_square_sum : ndarray (cases,)
        Sums of the worst-pose error and its square (floating point: added in a fixed order by the caller).
    """

    bins: HistogramBins
    spec_poses: np.ndarray
    samples: int
    within: np.ndarray
    within_all: np.ndarray
    histogram: np.ndarray
    worst_histogram: np.ndarray
    maximum: np.ndarray
    minimum: np.ndarray
    worst_sum: np.ndarray
    worst_square_sum: np.ndarray

    def merge(self, other: PopulationCounts) -> PopulationCounts:
        """The counts of both populations together (exact for the integers, the maximum and the minimum)."""
        if other.bins != self.bins or not np.array_equal(other.spec_poses, self.spec_poses):
            raise RobotolError("population counts merge only with the same bins and spec poses")
        return PopulationCounts(
            bins=self.bins,
            spec_poses=self.spec_poses,
            samples=self.samples + other.samples,
            within=self.within + other.within,
            within_all=self.within_all + other.within_all,
            histogram=self.histogram + other.histogram,
            worst_histogram=self.worst_histogram + other.worst_histogram,
            maximum=np.maximum(self.maximum, other.maximum),
            minimum=np.minimum(self.minimum, other.minimum),
            worst_sum=self.worst_sum + other.worst_sum,
            worst_square_sum=self.worst_square_sum + other.worst_square_sum,
        )


def _check_spec_poses(spec_poses: np.ndarray | None, poses: int) -> np.ndarray:
    mask = np.ones(poses, dtype=bool) if spec_poses is None else np.asarray(spec_poses, dtype=bool)
    if mask.shape != (poses,) or not mask.any():
        raise RobotolError(f"spec_poses must be a boolean mask of the {poses} poses with at least one True")
    return mask


def worst_errors(errors: np.ndarray, spec_poses: np.ndarray) -> np.ndarray:
    """The worst spec pose's error per robot: max over the spec poses of ``errors`` (..., P) -> (...)."""
    return np.max(errors[..., spec_poses], axis=-1)


def population_counts(
    errors: np.ndarray, limit: float, spec_poses: np.ndarray | None = None, bins: HistogramBins | None = None
) -> PopulationCounts:
    """Count one piece of a population.

    Parameters
    ----------
    errors : ndarray (cases, N, P)
        Error of each of N robots at each pose.
    limit : float
        Upper spec limit, the errors' unit.
    spec_poses : ndarray (P,) bool, optional
        Where the limit applies (default: every pose).
    bins : HistogramBins, optional
        Default ``HistogramBins(limit)``.
    """
    errors = np.asarray(errors, dtype=float)
    if errors.ndim != 3:
        raise RobotolError(f"errors must have shape (cases, samples, poses); got {errors.shape}")
    bins = HistogramBins(float(limit)) if bins is None else bins
    mask = _check_spec_poses(spec_poses, errors.shape[2])
    return _pose_major_counts(np.ascontiguousarray(np.moveaxis(errors, 1, -1)), bins, mask)


def _pose_major_counts(per_pose: np.ndarray, bins: HistogramBins, mask: np.ndarray) -> PopulationCounts:
    """:func:`population_counts` of errors laid out (cases, P, N), robots along the contiguous last axis."""
    ok = per_pose <= bins.limit
    every = bool(mask.all())
    # The worst pose per robot: a reduction across the pose rows, elementwise along the robots.
    worst = np.max(per_pose if every else per_pose[:, mask], axis=1)
    length = bins.count + 2
    empty = per_pose.shape[2] == 0
    histogram = _bincount(bins.index(per_pose), length)
    # With one spec pose the worst pose is that pose: its histogram is already counted.
    spec_count = int(mask.sum())
    if spec_count == 1:
        worst_histogram = histogram[:, int(np.flatnonzero(mask)[0])].copy()
    else:
        worst_histogram = _bincount(bins.index(worst), length)
    return PopulationCounts(
        bins=bins,
        spec_poses=mask,
        samples=int(per_pose.shape[2]),
        within=ok.sum(axis=2, dtype=np.int64),
        within_all=np.all(ok if every else ok[:, mask], axis=1).sum(axis=1, dtype=np.int64),
        histogram=histogram,
        worst_histogram=worst_histogram,
        maximum=np.full(per_pose.shape[:2], -np.inf) if empty else np.max(per_pose, axis=2),
        minimum=np.full(per_pose.shape[:2], np.inf) if empty else np.min(per_pose, axis=2),
        worst_sum=np.sum(worst, axis=1),
        worst_square_sum=np.sum(worst * worst, axis=1),
    )


@dataclass(frozen=True, eq=False)
class PopulationPiece:
    """The counts of one task's errors: n robots of a group of cases at a run of poses.

    Attributes
    ----------
    within : ndarray (group, poses) int64
    histogram : ndarray (group, poses, bins.count + 2) int64
    maximum, minimum : ndarray (group, poses)
    worst : ndarray (group, n)
        Per robot, the largest error over this run's spec poses (-inf when the run holds none); the worst over
        every spec pose is the maximum over the runs, exact in any order.
    stored : ndarray (group, poses, n) or None
        The errors themselves, when the whole population is kept.
    """

    within: np.ndarray
    histogram: np.ndarray
    maximum: np.ndarray
    minimum: np.ndarray
    worst: np.ndarray
    stored: np.ndarray | None


def population_piece(
    per_pose: np.ndarray, bins: HistogramBins, spec_poses: np.ndarray, *, store: bool
) -> PopulationPiece:
    """Count errors laid out (group, poses, n), robots along the last axis; ``spec_poses`` (poses,) bool."""
    per_pose = np.ascontiguousarray(per_pose)
    mask = np.asarray(spec_poses, dtype=bool)
    group, _, robots = per_pose.shape
    if not mask.any():
        worst = np.full((group, robots), -np.inf)
    else:
        worst = np.max(per_pose if mask.all() else per_pose[:, mask], axis=1)
    empty = robots == 0
    return PopulationPiece(
        within=(per_pose <= bins.limit).sum(axis=2, dtype=np.int64),
        histogram=_bincount(bins.index(per_pose), bins.count + 2),
        maximum=np.full(per_pose.shape[:2], -np.inf) if empty else np.max(per_pose, axis=2),
        minimum=np.full(per_pose.shape[:2], np.inf) if empty else np.min(per_pose, axis=2),
        worst=worst,
        stored=per_pose if store else None,
    )


class PopulationAccumulator:
    """Counts a population piece by piece, keeping the whole population too while it fits ``memory_bytes``.

    Parameters
    ----------
    cases, samples, poses : int
        The population's shape (``samples`` robots per case).
    limit : float
    spec_poses : ndarray (P,) bool, optional
    memory_bytes : int
        The stored errors (cases x samples x poses floats) are kept for exact quantiles only within this budget.
    """

    def __init__(
        self,
        cases: int,
        samples: int,
        poses: int,
        limit: float,
        spec_poses: np.ndarray | None = None,
        *,
        memory_bytes: int,
    ) -> None:
        self.bins = HistogramBins(float(limit))
        self.spec_poses = _check_spec_poses(spec_poses, poses)
        self.samples = int(samples)
        self.filled = np.zeros(cases, dtype=np.int64)
        length = self.bins.count + 2
        self.within = np.zeros((cases, poses), dtype=np.int64)
        self.within_all = np.zeros(cases, dtype=np.int64)
        self.histogram = np.zeros((cases, poses, length), dtype=np.int64)
        self.worst_histogram = np.zeros((cases, length), dtype=np.int64)
        self.maximum = np.full((cases, poses), -np.inf)
        self.minimum = np.full((cases, poses), np.inf)
        self.worst_sum = np.zeros(cases)
        self.worst_square_sum = np.zeros(cases)
        keep = cases * samples * poses * 8 <= memory_bytes
        # Pose-major, like the pieces: (cases, P, samples).
        self.stored = np.empty((cases, poses, samples)) if keep else None

    def add(self, start: int, per_pose: np.ndarray) -> None:
        """Add the errors of the next n robots of cases ``start`` .. ``start + group - 1``, at every pose.

        ``per_pose`` is laid out (group, P, n), robots along the last axis (as the Monte Carlo loop sums them).
        Pieces of a case must arrive in robot order (the stored population and the float sums depend on it).
        """
        cases = range(start, start + per_pose.shape[0])
        piece = population_piece(per_pose, self.bins, self.spec_poses, store=self.stored is not None)
        self.add_piece(cases, range(self.spec_poses.size), int(self.filled[start]), piece)
        self.add_worst(cases, piece.worst)

    def add_piece(self, cases: range, poses: range, first_sample: int, piece: PopulationPiece) -> None:
        """Add the per-pose counts of one piece (robots ``first_sample`` onwards of ``cases``, at ``poses``).

        Every operation here is exact (integers, maximum, minimum, copies), so pieces may come in any order.
        """
        cells = (slice(cases.start, cases.stop), slice(poses.start, poses.stop))
        self.within[cells] += piece.within
        self.histogram[cells] += piece.histogram
        np.maximum(self.maximum[cells], piece.maximum, out=self.maximum[cells])
        np.minimum(self.minimum[cells], piece.minimum, out=self.minimum[cells])
        if self.stored is not None and piece.stored is not None:
            robots = slice(first_sample, first_sample + piece.stored.shape[2])
            self.stored[cases.start : cases.stop, poses.start : poses.stop, robots] = piece.stored

    def add_worst(self, cases: range, worst: np.ndarray) -> None:
        """Add the worst spec pose's error of the next robots of ``cases``, (group, n), over every spec pose.

        The float sums are added in call order: call once per block, in block order.
        """
        rows = slice(cases.start, cases.stop)
        length = self.bins.count + 2
        self.within_all[rows] += np.sum(worst <= self.bins.limit, axis=1, dtype=np.int64)
        self.worst_histogram[rows] += _bincount(self.bins.index(worst), length)
        self.worst_sum[rows] += np.sum(worst, axis=1)
        self.worst_square_sum[rows] += np.sum(worst * worst, axis=1)
        self.filled[rows] += worst.shape[1]

    def total(self) -> PopulationCounts:
        """The counts of every case (all cases must be complete)."""
        if np.any(self.filled != self.samples):
            raise RobotolError("the population is not complete")
        return PopulationCounts(
            bins=self.bins,
            spec_poses=self.spec_poses,
            samples=self.samples,
            within=self.within,
            within_all=self.within_all,
            histogram=self.histogram,
            worst_histogram=self.worst_histogram,
            maximum=self.maximum,
            minimum=self.minimum,
            worst_sum=self.worst_sum,
            worst_square_sum=self.worst_square_sum,
        )


def clopper_pearson(within: np.ndarray, samples: int, confidence: float) -> tuple[np.ndarray, np.ndarray]:
    """Exact binomial interval on a proportion ``within / samples``, at level ``confidence`` (two-sided)."""
    within = np.asarray(within, dtype=float)
    alpha = 1.0 - float(confidence)
    low = np.where(within > 0, special.betaincinv(within, samples - within + 1.0, alpha / 2.0), 0.0)
    high = np.where(within < samples, special.betaincinv(within + 1.0, samples - within, 1.0 - alpha / 2.0), 1.0)
    return np.nan_to_num(low, nan=0.0), np.nan_to_num(high, nan=1.0)


def capability_index(limit: float, mean: np.ndarray, standard_deviation: np.ndarray) -> np.ndarray:
    """One-sided capability Cpu = (limit - mean) / (3 sigma); +inf where sigma is zero and the mean is inside."""
    mean = np.asarray(mean, dtype=float)
    sigma = np.asarray(standard_deviation, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(sigma > 0, (limit - mean) / (3.0 * sigma), np.where(mean <= limit, np.inf, -np.inf))


def _histogram_quantiles(histogram: np.ndarray, bins: HistogramBins, maximum: np.ndarray, samples: int) -> np.ndarray:
    """Quantiles (..., Q) from histograms (..., count + 2): the upper edge of the bin holding each one."""
    cumulative = np.cumsum(histogram, axis=-1)
    needed = np.ceil(np.asarray(QUANTILE_LEVELS) * samples - 1e-9).astype(np.int64)  # robots at or below
    index = np.stack([np.argmax(cumulative >= count, axis=-1) for count in needed], axis=-1)
    upper_edges = np.concatenate([bins.edges, [np.inf]])  # bin i (1-based regular) ends at edges[i]
    values = upper_edges[index]
    # No bin edge is a better bound than the largest error seen (always so in the overflow bin).
    return np.minimum(values, maximum[..., np.newaxis])


def _exact_quantiles(errors: np.ndarray) -> np.ndarray:
    """Quantiles (..., Q) of ``errors`` (..., N) by the inverted empirical CDF."""
    return np.moveaxis(np.quantile(errors, QUANTILE_LEVELS, axis=-1, method="inverted_cdf"), 0, -1)


@dataclass(frozen=True, eq=False, repr=False)
class PopulationStatistics(Displayed):
    """Yield, quantiles, histograms and capability of a sampled population against an upper limit.

    Attributes
    ----------
    limit : float
        Upper spec limit, the response's unit.
    spec_poses : ndarray (P,) bool
    samples : int
        Robots per case.
    confidence : float
        Level of the Clopper-Pearson intervals.
    within, within_all : ndarray (cases, P), (cases,) int64
        Robots within the limit at each pose, at every spec pose at once.
    yield_pose, yield_pose_low, yield_pose_high : ndarray (cases, P)
        Fraction within the limit at each pose, and its interval.
    yield_all, yield_all_low, yield_all_high : ndarray (cases,)
        Fraction within the limit at every spec pose at once (the yield), and its interval.
    ppm_out : ndarray (cases,)
        Out of spec at some spec pose, parts per million: 1e6 (1 - yield_all).
    quantile_levels : tuple of float
    quantiles : ndarray (cases, P, Q)
        Error quantiles per pose.
    worst_quantiles : ndarray (cases, Q)
        Quantiles of the worst spec pose's error per robot.
    pooled_quantiles : ndarray (cases, Q)
        Quantiles of the error over every (robot, spec pose) pair.
    maximum : ndarray (cases, P)
        Largest error seen per pose; ``worst_maximum`` (cases,) over the spec poses.
    quantile_method : {"exact", "histogram"}
    quantile_resolution : float
        0 (exact) or the bins' relative width: a histogram quantile is at most this fraction above the true one.
    capability, capability_pose : ndarray (cases,), (cases, P)
        Cpu = (limit - mean) / (3 sigma) of the worst-pose error, and of each pose's error.
    counts : PopulationCounts
        The mergeable counts and histograms.
    """

    limit: float
    spec_poses: np.ndarray
    samples: int
    confidence: float
    within: np.ndarray
    within_all: np.ndarray
    yield_pose: np.ndarray
    yield_pose_low: np.ndarray
    yield_pose_high: np.ndarray
    yield_all: np.ndarray
    yield_all_low: np.ndarray
    yield_all_high: np.ndarray
    ppm_out: np.ndarray
    quantile_levels: tuple[float, ...]
    quantiles: np.ndarray
    worst_quantiles: np.ndarray
    pooled_quantiles: np.ndarray
    maximum: np.ndarray
    worst_maximum: np.ndarray
    quantile_method: str
    quantile_resolution: float
    capability: np.ndarray
    capability_pose: np.ndarray
    counts: PopulationCounts

    def __post_init__(self) -> None:
        freeze_arrays(self)

    def _summary_lines(self) -> list[str]:
        cases = self.yield_all.shape[0]
        best = int(np.argmax(self.yield_all))
        return [
            f"PopulationStatistics against limit {self.limit:g}: {cases} cases x {self.samples} robots, "
            f"{int(np.sum(self.spec_poses))} spec poses",
            f"  best case {best + 1}: yield {100 * self.yield_all[best]:.2f} % ({self.confidence:.0%} interval "
            f"{100 * self.yield_all_low[best]:.2f} .. {100 * self.yield_all_high[best]:.2f} %), Cpu "
            f"{self.capability[best]:.3g}; to_frame() for every case",
        ]

    def to_frame(self) -> Any:
        """One row per case: ``case`` (1-based), ``yield``, ``yield_low``, ``yield_high`` (fractions within the
        limit at every spec pose at once), ``ppm_out``, ``worst_pose_q<level>`` per quantile level and
        ``worst_pose_max`` (the response's unit), ``capability`` (Cpu)."""
        columns: dict[str, Any] = {
            "case": np.arange(1, self.yield_all.shape[0] + 1),
            "yield": self.yield_all,
            "yield_low": self.yield_all_low,
            "yield_high": self.yield_all_high,
            "ppm_out": self.ppm_out,
        }
        for index, level in enumerate(self.quantile_levels):
            columns[f"worst_pose_q{level:g}"] = self.worst_quantiles[:, index]
        columns["worst_pose_max"] = self.worst_maximum
        columns["capability"] = self.capability
        units = {name: "fraction" for name in ("yield", "yield_low", "yield_high")} | {"ppm_out": "ppm"}
        return frame_from_columns("PopulationStatistics.to_frame", columns, units)


def population_statistics(
    counts: PopulationCounts,
    *,
    confidence: float,
    pose_mean: np.ndarray,
    pose_mean_square: np.ndarray,
    stored: np.ndarray | None = None,
    stored_pose_major: bool = False,
) -> PopulationStatistics:
    """Yields, intervals, quantiles and capability from the counts of a whole population.

    Parameters
    ----------
    counts : PopulationCounts
        With a case axis (cases, ...).
    confidence : float
        Level of the Clopper-Pearson intervals.
    pose_mean, pose_mean_square : ndarray (cases, P)
        Sample mean of y and of y^2 per pose (for the per-pose capability).
    stored : ndarray (cases, N, P), optional
        The whole population, for exact quantiles; without it they come from the histograms.
    stored_pose_major : bool
        ``stored`` is laid out (cases, P, N) instead (as :class:`PopulationAccumulator` keeps it).
    """
    samples = counts.samples
    bins = counts.bins
    yield_pose = counts.within / samples
    yield_all = counts.within_all / samples
    pose_low, pose_high = clopper_pearson(counts.within, samples, confidence)
    all_low, all_high = clopper_pearson(counts.within_all, samples, confidence)
    worst_maximum = np.max(counts.maximum[:, counts.spec_poses], axis=1)
    if stored is not None:
        per_pose = stored if stored_pose_major else np.moveaxis(stored, 1, -1)  # (cases, P, N)
        quantiles = _exact_quantiles(per_pose)
        spec_indices = np.flatnonzero(counts.spec_poses)
        if spec_indices.size == 1:
            # One spec pose: its error is the worst pose's and the pooled one.
            worst_quantiles = pooled_quantiles = quantiles[:, spec_indices[0]]
        else:
            spec = per_pose[:, spec_indices]
            worst_quantiles = _exact_quantiles(np.max(spec, axis=1))
            pooled_quantiles = _exact_quantiles(spec.reshape(spec.shape[0], -1))
        method, resolution = "exact", 0.0
    else:
        quantiles = _histogram_quantiles(counts.histogram, bins, counts.maximum, samples)
        worst_quantiles = _histogram_quantiles(counts.worst_histogram, bins, worst_maximum, samples)
        pooled = np.sum(counts.histogram[:, counts.spec_poses], axis=1)
        pooled_quantiles = _histogram_quantiles(pooled, bins, worst_maximum, samples * int(counts.spec_poses.sum()))
        method, resolution = "histogram", bins.relative_resolution
    correction = samples / (samples - 1) if samples > 1 else math.nan
    pose_sigma = np.sqrt(np.maximum(pose_mean_square - pose_mean**2, 0.0) * correction)
    worst_mean = counts.worst_sum / samples
    worst_sigma = np.sqrt(np.maximum(counts.worst_square_sum / samples - worst_mean**2, 0.0) * correction)
    return PopulationStatistics(
        limit=bins.limit,
        spec_poses=counts.spec_poses,
        samples=samples,
        confidence=float(confidence),
        within=counts.within,
        within_all=counts.within_all,
        yield_pose=yield_pose,
        yield_pose_low=pose_low,
        yield_pose_high=pose_high,
        yield_all=yield_all,
        yield_all_low=all_low,
        yield_all_high=all_high,
        ppm_out=1e6 * (samples - counts.within_all) / samples,
        quantile_levels=QUANTILE_LEVELS,
        quantiles=quantiles,
        worst_quantiles=worst_quantiles,
        pooled_quantiles=pooled_quantiles,
        maximum=counts.maximum,
        worst_maximum=worst_maximum,
        quantile_method=method,
        quantile_resolution=resolution,
        capability=capability_index(bins.limit, worst_mean, worst_sigma),
        capability_pose=capability_index(bins.limit, pose_mean, pose_sigma),
        counts=counts,
    )
