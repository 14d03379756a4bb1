"""The yield of a study's cases against its ``[spec]``: typed results and their results.json form.

Per response with a limit and per case of the inner design: the Monte Carlo yield at every spec pose at once with
its Clopper-Pearson interval and ppm out of spec, the yield at each spec pose beside the first-order (analytic)
yield there, quantiles of the error per pose, over every (robot, spec pose) pair ("quantiles") and of the worst
spec pose per robot ("worst_pose_quantiles"), the capability index, and a
coarse histogram of the worst-pose error (the fine one rebinned, 20 log-spaced bins per decade). Limits,
quantiles and histogram edges are in the spec's unit.

results.json form (written and read by :mod:`robotol.study.codec`)::

    "spec": {"position": {"limit": f, "unit": str, "cases": [{"case": int, "yield": f, "yield_low": f,
             "yield_high": f, "samples": int, "ppm_out": f, "per_pose": {pose: {"yield": f, "yield_low": f,
             "yield_high": f, "analytic_yield": f, ...}}, "quantiles": {"0.5": f, ..., "0.9973": f, "max": f},
             "worst_pose_quantiles": {...}, "capability": f, ...}], ...}, "orientation": {...}}

Public names: ``CAPABILITY_DEFINITION``, ``PoseYield``, ``SpecCase``, ``SpecResponse``, ``SpecResult``,
``spec_response(limit, population, analytic)``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from robotol.display import Displayed, frame_from_columns, require_pandas
from robotol.evaluate.analytic_yield import AnalyticYield
from robotol.evaluate.population import PopulationStatistics
from robotol.study.spec import ResponseLimit

CAPABILITY_DEFINITION = (
    "Cpu = (limit - mean) / (3 sigma) of the worst spec pose's error per robot; an error norm is not normal "
    "(positive, skewed), so Cpu is a convention for comparison and the yield is the fact"
)
COARSE_PER_DECADE = 20
"""Bins per decade of the reported worst-pose histogram."""


@dataclass(frozen=True)
class PoseYield:
    """One spec pose of one case: Monte Carlo yield and interval, first-order yield, quantiles (spec unit)."""

    pose: str
    yield_fraction: float
    yield_low: float
    yield_high: float
    analytic_yield: float
    quantiles: tuple[float, ...]
    maximum: float
    capability: float


@dataclass(frozen=True)
class SpecCase:
    """One case against one response's limit (see the module docstring for the fields' meaning)."""

    case: int
    yield_fraction: float
    yield_low: float
    yield_high: float
    samples: int
    ppm_out: float
    per_pose: tuple[PoseYield, ...]
    quantiles: tuple[float, ...]
    maximum: float
    worst_pose_quantiles: tuple[float, ...]
    worst_pose_maximum: float
    capability: float
    analytic_worst_pose_yield: float
    histogram: tuple[int, ...]
    histogram_below: int
    histogram_above: int

    @property
    def worst_pose_cdf(self) -> np.ndarray:
        """Fraction of robots whose worst-pose error is at or below each histogram edge (edges + 1,)."""
        counts = np.concatenate([[self.histogram_below], np.cumsum(self.histogram) + self.histogram_below])
        return counts / self.samples


@dataclass(frozen=True, repr=False)
class SpecResponse(Displayed):
    """One response's limit and every case's yield against it.

    Attributes
    ----------
    response : str
    limit : float
        In ``unit``.
    unit : str
    poses : tuple of str
        The spec poses.
    confidence : float
        Level of the yield intervals (the Monte Carlo confidence).
    quantile_levels : tuple of float
    quantile_method : {"exact", "histogram"}
    quantile_resolution : float
        Relative; 0 when exact.
    capability_definition : str
    histogram_edges : tuple of float
        Edges of the coarse worst-pose histograms, in ``unit``.
    cases : tuple of SpecCase
    """

    response: str
    limit: float
    unit: str
    poses: tuple[str, ...]
    confidence: float
    quantile_levels: tuple[float, ...]
    quantile_method: str
    quantile_resolution: float
    capability_definition: str
    histogram_edges: tuple[float, ...]
    cases: tuple[SpecCase, ...]

    def quantile_keys(self) -> tuple[str, ...]:
        """The keys of the quantiles in results.json: ``"0.5"``, ..., ``"0.9973"``."""
        return tuple(f"{level:g}" for level in self.quantile_levels)

    def best_case(self) -> SpecCase:
        """The case with the highest yield (the first of ties)."""
        return max(self.cases, key=lambda case: case.yield_fraction)

    def case_of(self, number: int) -> SpecCase:
        """The case numbered ``number`` (1-based)."""
        return self.cases[number - 1]

    def _summary_lines(self) -> list[str]:
        poses = ", ".join(self.poses) if len(self.poses) <= 4 else f"{len(self.poses)} poses"
        lines = [f"SpecResponse {self.response}: limit {self.limit:g} {self.unit} at {poses}, {len(self.cases)} cases"]
        if self.cases:
            best, worst = self.best_case(), min(self.cases, key=lambda case: case.yield_fraction)
            level = f"{self.confidence:.0%}"
            for word, case in (("best", best), ("worst", worst)):
                lines.append(
                    f"  {word} case {case.case}: yield {100 * case.yield_fraction:.2f} % ({level} interval "
                    f"{100 * case.yield_low:.2f} .. {100 * case.yield_high:.2f} %, {case.samples} robots), "
                    f"Cpu {case.capability:.3g}"
                )
        lines.append("  .cases[i].per_pose, .quantiles; to_frame() for every case")
        return lines

    def to_frame(self) -> Any:
        """One row per case: ``case`` (1-based), ``yield``, ``yield_low``, ``yield_high`` (fractions; the
        Clopper-Pearson interval at ``confidence``), ``ppm_out``, ``first_order_yield`` (the lowest per-pose
        first-order yield, a fraction), ``samples``, ``worst_pose_q<level>`` per quantile level and
        ``worst_pose_max`` (the spec's ``unit``), ``capability`` (Cpu)."""
        columns: dict[str, Any] = {
            "case": [case.case for case in self.cases],
            "yield": [case.yield_fraction for case in self.cases],
            "yield_low": [case.yield_low for case in self.cases],
            "yield_high": [case.yield_high for case in self.cases],
            "ppm_out": [case.ppm_out for case in self.cases],
            "first_order_yield": [case.analytic_worst_pose_yield for case in self.cases],
            "samples": [case.samples for case in self.cases],
        }
        units = {"ppm_out": "ppm"}
        for index, key in enumerate(self.quantile_keys()):
            columns[f"worst_pose_q{key}"] = [case.worst_pose_quantiles[index] for case in self.cases]
            units[f"worst_pose_q{key}"] = self.unit
        columns["worst_pose_max"] = [case.worst_pose_maximum for case in self.cases]
        units["worst_pose_max"] = self.unit
        columns["capability"] = [case.capability for case in self.cases]
        units.update({name: "fraction" for name in ("yield", "yield_low", "yield_high", "first_order_yield")})
        return frame_from_columns("SpecResponse.to_frame", columns, units)


@dataclass(frozen=True, repr=False)
class SpecResult(Displayed):
    """The yield against ``[spec]`` of every response with a limit, in the order position, orientation."""

    responses: tuple[SpecResponse, ...]

    def _summary_lines(self) -> list[str]:
        lines = [f"SpecResult: {', '.join(item.response for item in self.responses) or 'no responses'}"]
        for item in self.responses:
            if item.cases:
                best = item.best_case()
                lines.append(
                    f"  {item.response}: limit {item.limit:g} {item.unit}; best case {best.case} yield "
                    f"{100 * best.yield_fraction:.2f} %"
                )
        lines.append("  .response(name) for one response; to_frame() for every case")
        return lines

    def to_frame(self) -> Any:
        """:meth:`SpecResponse.to_frame` of every response, one under the other, with a ``response`` column first
        and ``limit`` and ``unit`` columns (the quantile columns are in the row's ``unit``)."""
        pandas = require_pandas("SpecResult.to_frame")
        frames = []
        units: dict[str, str] = {}
        for item in self.responses:
            frame = item.to_frame()
            units.update(frame.attrs["units"])
            frame.insert(0, "response", item.response)
            frame.insert(1, "limit", item.limit)
            frame.insert(2, "unit", item.unit)
            frames.append(frame)
        if not frames:
            return frame_from_columns("SpecResult.to_frame", {"response": []}, {})
        combined = pandas.concat(frames, ignore_index=True)
        spec_units = {item.unit for item in self.responses}
        if len(spec_units) == 1:
            combined.attrs["units"] = units | {"limit": next(iter(spec_units))}
        else:
            # Each response's limit and quantiles are in its own unit: the unit column says which.
            combined.attrs["units"] = {
                name: ("the row's unit column" if unit not in ("ppm", "fraction") else unit)
                for name, unit in units.items()
            } | {"limit": "the row's unit column"}
        return combined

    def response(self, name: str) -> SpecResponse | None:
        """The response's spec result, or ``None`` when it has no limit."""
        return next((item for item in self.responses if item.response == name), None)


def _coarse_histogram(population: PopulationStatistics) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Edges (response unit), counts (cases, bins), below and above (cases,) of the worst-pose histograms."""
    bins = population.counts.bins
    fine = population.counts.worst_histogram  # (cases, count + 2)
    group = bins.per_decade // COARSE_PER_DECADE
    regular = fine[:, 1:-1].reshape(fine.shape[0], -1, group).sum(axis=2)
    occupied = np.flatnonzero(regular.sum(axis=0))
    first, last = (occupied[0], occupied[-1] + 1) if occupied.size else (0, 0)
    edges = bins.edges[::group][first : last + 1]
    below = fine[:, 0] + regular[:, :first].sum(axis=1)
    above = fine[:, -1] + regular[:, last:].sum(axis=1)
    return edges, regular[:, first:last], below, above


def spec_response(
    limit: ResponseLimit, population: PopulationStatistics, analytic: AnalyticYield, pose_names: tuple[str, ...]
) -> SpecResponse:
    """Collect one response's population statistics and first-order yields into its :class:`SpecResponse`."""
    scale = limit.per_response_unit
    edges, counts, below, above = _coarse_histogram(population)
    indices = np.flatnonzero(limit.spec_poses)
    cases = []
    for case in range(population.yield_all.shape[0]):
        per_pose = tuple(
            PoseYield(
                pose=pose_names[pose],
                yield_fraction=float(population.yield_pose[case, pose]),
                yield_low=float(population.yield_pose_low[case, pose]),
                yield_high=float(population.yield_pose_high[case, pose]),
                analytic_yield=float(analytic.yield_pose[case, pose]),
                quantiles=tuple(float(value) * scale for value in population.quantiles[case, pose]),
                maximum=float(population.maximum[case, pose]) * scale,
                capability=float(population.capability_pose[case, pose]),
            )
            for pose in indices
        )
        cases.append(
            SpecCase(
                case=case + 1,
                yield_fraction=float(population.yield_all[case]),
                yield_low=float(population.yield_all_low[case]),
                yield_high=float(population.yield_all_high[case]),
                samples=int(population.samples),
                ppm_out=float(population.ppm_out[case]),
                per_pose=per_pose,
                quantiles=tuple(float(value) * scale for value in population.pooled_quantiles[case]),
                maximum=float(np.max(population.maximum[case, indices])) * scale,
                worst_pose_quantiles=tuple(float(value) * scale for value in population.worst_quantiles[case]),
                worst_pose_maximum=float(population.worst_maximum[case]) * scale,
                capability=float(population.capability[case]),
                analytic_worst_pose_yield=float(np.min(analytic.yield_pose[case, indices])),
                histogram=tuple(int(value) for value in counts[case]),
                histogram_below=int(below[case]),
                histogram_above=int(above[case]),
            )
        )
    return SpecResponse(
        response=limit.response,
        limit=limit.maximum,
        unit=limit.unit,
        poses=limit.pose_names,
        confidence=population.confidence,
        quantile_levels=population.quantile_levels,
        quantile_method=population.quantile_method,
        quantile_resolution=population.quantile_resolution,
        capability_definition=CAPABILITY_DEFINITION,
        histogram_edges=tuple(float(value) * scale for value in edges),
        cases=tuple(cases),
    )
