"""The typed result of a study run and its display (``repr``, HTML, a tidy pandas frame); its JSON round trip
is :mod:`robotol.study.codec`.

Units: tolerances and joint values in user units (degrees for angles, the robot's length unit for lengths);
S/N in dB; mean squares in the response unit squared (length unit^2 or deg^2).

Public names: ``StudyResult``, ``SNEstimate``, ``DeviationSpread``, ``StudyAnalysis``, ``FactorSummary``,
``PoseSummary``, ``DesignSummary``, ``aggregate_sn(sn, mean_square, name)`` (the one in
``robotol.evaluate.aggregate``); ``RESULT_FORMAT``, ``save_results``, ``load_results``, ``result_to_json_data``,
``result_json_text``, ``result_from_json_data`` are those of :mod:`robotol.study.codec`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from robotol.analysis import AnovaResult, Improvement, Prediction, ResponseTable
from robotol.analysis.direct_tightening import DirectTighteningChoice, TighteningBasis
from robotol.analysis.identifiability import Identifiability
from robotol.design.assignment import Alias
from robotol.display import Displayed, frame_from_columns, freeze_arrays
from robotol.errors import RobotolError
from robotol.evaluate.aggregate import aggregate_sn as aggregate_sn
from robotol.options import RESPONSES, PoseAggregate
from robotol.study.config.schema import StudyConfig
from robotol.study.spec_result import SpecResult
from robotol.study.workspace import WorkspaceSummary

if TYPE_CHECKING:
    # Resolved when a result is read back (robotol.study.codec): the allocation stage is not imported to run a
    # study without [optimize].
    from robotol.optimize.run import OptimizationResult


@dataclass(frozen=True, repr=False)
class FactorSummary(Displayed):
    """One factor: display ``name``, DH ``parameter``, ``unit`` (``"deg"`` or the length unit) and its candidate
    ``tolerances`` in that unit (level 1 first)."""

    name: str
    parameter: str
    unit: str
    tolerances: tuple[float, ...]

    def _summary_lines(self) -> list[str]:
        values = ", ".join(f"{value:g}" for value in self.tolerances)
        return [f"FactorSummary {self.name} ({self.parameter}): tolerances {values} {self.unit}"]

    def to_frame(self) -> Any:
        """One row per level: ``level`` (1-based), ``tolerance`` (the factor's unit)."""
        return frame_from_columns(
            "FactorSummary.to_frame",
            {"level": range(1, len(self.tolerances) + 1), "tolerance": self.tolerances},
            {"tolerance": self.unit},
        )


@dataclass(frozen=True, eq=False, repr=False)
class PoseSummary(Displayed):
    """The nominal poses.

    Attributes
    ----------
    names : tuple of str, (P,)
    sources : tuple of str, (P,)
        ``"joints"`` or ``"target"`` (solved by inverse kinematics).
    joints : ndarray (P, n)
        Joint values: degrees for revolute joints, the length unit for prismatic ones.
    position : ndarray (P, 3)
        Nominal end-effector position, length unit.
    rpy_deg : ndarray (P, 3)
        Nominal roll, pitch, yaw (phi, Gamma, psi of Rz Ry Rx), degrees.
    rpy_inflation : ndarray (P,) or None
        With the ``"rpy"`` orientation metric: RMS RPY distance over RMS rotation angle at the loosest tolerances
        (1 far from pitch = +-90 deg; large near it); None otherwise.
    """

    names: tuple[str, ...]
    sources: tuple[str, ...]
    joints: np.ndarray
    position: np.ndarray
    rpy_deg: np.ndarray
    rpy_inflation: np.ndarray | None = None

    def __post_init__(self) -> None:
        freeze_arrays(self)

    def _summary_lines(self) -> list[str]:
        count = len(self.names)
        lines = [f"PoseSummary: {count} nominal pose{'s' if count != 1 else ''}"]
        shown = min(count, 8)
        for index in range(shown):
            x, y, z = (float(value) for value in self.position[index])
            lines.append(f"  {self.names[index]} ({self.sources[index]}): position {x:.6g}, {y:.6g}, {z:.6g}")
        if count > shown:
            lines.append(f"  ... and {count - shown} more (to_frame() lists them all)")
        return lines

    def to_frame(self) -> Any:
        """One row per pose: ``pose``, ``source``, ``joint1`` ... ``jointN`` (degrees for revolute joints, the
        length unit for prismatic ones: no single unit), ``x``, ``y``, ``z`` (length unit, not recorded here:
        :attr:`StudyResult.length_unit`), ``roll``, ``pitch``, ``yaw`` (deg) and, with the RPY metric,
        ``rpy_inflation``."""
        columns: dict[str, Any] = {"pose": self.names, "source": self.sources}
        for joint in range(self.joints.shape[1]):
            columns[f"joint{joint + 1}"] = self.joints[:, joint]
        for axis, name in enumerate(("x", "y", "z")):
            columns[name] = self.position[:, axis]
        for axis, name in enumerate(("roll", "pitch", "yaw")):
            columns[name] = self.rpy_deg[:, axis]
        if self.rpy_inflation is not None:
            columns["rpy_inflation"] = self.rpy_inflation
        return frame_from_columns("PoseSummary.to_frame", columns, {"roll": "deg", "pitch": "deg", "yaw": "deg"})


@dataclass(frozen=True, eq=False, repr=False)
class DesignSummary(Displayed):
    """The inner and outer designs.

    Attributes
    ----------
    inner_array : str
        Full name of the inner array (a full factorial is named like ``"L16(2^4)"``).
    inner_columns : tuple of int
        1-based columns of the inner array, one per factor.
    levels : ndarray (cases, F) int
        0-based level of each factor in each case (level 0 = the first candidate tolerance).
    tolerances : ndarray (cases, F)
        Each case's tolerances, user units (see :class:`FactorSummary`).
    outer_array : str
    outer_columns : tuple of int
        1-based.
    outer_levels : int
        2 or 3.
    outer_runs : int
    inner_aliases : tuple of Alias
        For each main effect and requested interaction with any, the unrequested two-factor interactions aliased
        with it (factor names, e.g. ``theta4`` with ``theta1xtheta2``): their effects cannot be told apart.
    inner_resolution : int or None
        Shortest defining word of the inner design (3: main effects aliased with 2fi, 4: 2fi with 2fi, 5+:
        neither); None for a full factorial or a non-regular array.
    inner_duplicate_runs : int
        Cases that repeat an earlier case (their scatter, the ANOVA's pure error, is zero in a simulation).
    inner_placement : str
        How the inner columns were chosen: ``exact`` / ``greedy`` / ``assignment`` (robotol.design.resolution on
        the named array), ``given`` (design.inner.columns), ``smallest`` (array = "auto"), ``full-factorial``.
    """

    inner_array: str
    inner_columns: tuple[int, ...]
    levels: np.ndarray
    tolerances: np.ndarray
    outer_array: str
    outer_columns: tuple[int, ...]
    outer_levels: int
    outer_runs: int
    inner_aliases: tuple[Alias, ...] = ()
    inner_resolution: int | None = None
    inner_duplicate_runs: int = 0
    inner_placement: str = ""

    def __post_init__(self) -> None:
        freeze_arrays(self)

    @property
    def cases(self) -> int:
        """Number of tolerance cases."""
        return int(self.levels.shape[0])

    def _summary_lines(self) -> list[str]:
        factors = self.levels.shape[1]
        lines = [f"DesignSummary: inner {self.inner_array} ({self.cases} cases, {factors} factors)"]
        placement = f" ({self.inner_placement})" if self.inner_placement else ""
        lines.append(f"  inner columns {', '.join(map(str, self.inner_columns))}{placement}")
        if self.inner_resolution is not None:
            lines.append(f"  resolution {self.inner_resolution}")
        if self.inner_duplicate_runs:
            lines.append(f"  {self.inner_duplicate_runs} duplicate cases")
        if self.inner_aliases:
            lines.append(f"  {len(self.inner_aliases)} aliased effects (inner_aliases)")
        lines.append(
            f"  outer {self.outer_array}: {self.outer_runs} runs, {self.outer_levels} levels, "
            f"columns {', '.join(map(str, self.outer_columns))}"
        )
        return lines

    def to_frame(self) -> Any:
        """One row per case: ``case`` (1-based), then per factor j = 1, 2, ...: ``level<j>`` (1-based level) and
        ``tolerance<j>`` (the factor's user unit, see :attr:`StudyResult.factors`; the result's own frame names
        the columns by factor)."""
        columns: dict[str, Any] = {"case": range(1, self.cases + 1)}
        for factor in range(self.levels.shape[1]):
            columns[f"level{factor + 1}"] = self.levels[:, factor] + 1
            columns[f"tolerance{factor + 1}"] = self.tolerances[:, factor]
        return frame_from_columns("DesignSummary.to_frame", columns, {})


@dataclass(frozen=True)
class DeviationSpread:
    """The deviations an estimator applies to a factor of tolerance t, and their second moment.

    Estimators whose deviations have different second moments measure different things: for an error linear in
    the deviations the mean square scales with ``second_moment``, so their S/N differ by 10 log10 of the ratio.

    Attributes
    ----------
    kind : {"two-level", "three-level", "normal", "uniform", "truncated-normal"}
        The outer array's levels (-t, +t or -t, 0, +t: Taguchi) or the distribution (Monte Carlo, analytic).
    k : float or None
        sigma = t / k (normal, truncated normal cut at +-t); ``None`` otherwise.
    second_moment : float
        E[d^2] / t^2: 1 (two levels), 2/3 (three levels), 1/k^2 (normal), 1/3 (uniform), the truncated normal's own.
    """

    kind: str
    k: float | None
    second_moment: float


@dataclass(frozen=True, eq=False, repr=False)
class SNEstimate(Displayed):
    """One estimator's per-case, per-pose S/N of one response.

    Attributes
    ----------
    estimator : {"taguchi", "montecarlo", "analytic"}
    response : {"position", "orientation"}
    unit : str
        Unit of the response (length unit or ``"deg"``).
    orientation_metric : str or None
    sn : ndarray (cases, P)
        dB.
    mean_square : ndarray (cases, P)
        unit^2.
    sn_low, sn_high : ndarray (cases, P) or None
        Confidence interval (Monte Carlo only), dB.
    evaluations : int
    evaluation_kind : str
        ``"forward kinematics"`` or ``"parameter jacobian"``.
    settings : str
        The estimator's settings in words (outer array, samples and distribution, ...).
    spread : DeviationSpread or None
        The deviations it applies (``None`` in results written before it existed).
    """

    estimator: str
    response: str
    unit: str
    orientation_metric: str | None
    sn: np.ndarray
    mean_square: np.ndarray
    sn_low: np.ndarray | None
    sn_high: np.ndarray | None
    evaluations: int
    evaluation_kind: str
    settings: str
    spread: DeviationSpread | None = None

    @property
    def sn_mean(self) -> np.ndarray:
        """(cases,) mean over poses of the per-pose S/N, dB."""
        return aggregate_sn(self.sn, self.mean_square, "mean")

    @property
    def sn_worst(self) -> np.ndarray:
        """(cases,) the lowest per-pose S/N, dB."""
        return aggregate_sn(self.sn, self.mean_square, "worst")

    @property
    def sn_pooled(self) -> np.ndarray:
        """(cases,) -10 log10 of the mean square averaged over poses, dB."""
        return aggregate_sn(self.sn, self.mean_square, "pooled")

    def aggregate(self, name: PoseAggregate) -> np.ndarray:
        """The aggregate over poses named ``name`` (``"mean"``, ``"worst"`` or ``"pooled"``), (cases,)."""
        return aggregate_sn(self.sn, self.mean_square, name)

    def __post_init__(self) -> None:
        freeze_arrays(self)

    def _summary_lines(self) -> list[str]:
        cases, poses = self.sn.shape
        mean = self.sn_mean
        best, worst = int(np.argmax(mean)), int(np.argmin(mean))
        return [
            f"SNEstimate {self.response} by {self.estimator}: {cases} cases x {poses} poses, "
            f"{self.evaluations} {self.evaluation_kind} evaluations",
            f"  settings: {self.settings}",
            f"  S/N mean over poses: best case {best + 1} {mean[best]:.4f} dB, worst case {worst + 1} "
            f"{mean[worst]:.4f} dB",
            f"  per case and pose: .sn (dB), .mean_square ({self.unit}^2); to_frame() for a table",
        ]

    def to_frame(self) -> Any:
        """One row per case and pose: ``case`` (1-based), ``pose_index`` (0-based, as in ``sn``), ``sn`` (dB),
        ``sn_low`` and ``sn_high`` (dB, the Monte Carlo interval, NaN for other estimators), ``rms_error`` (the
        response's unit)."""
        cases, poses = self.sn.shape
        missing = np.full((cases, poses), np.nan)
        return frame_from_columns(
            "SNEstimate.to_frame",
            {
                "case": np.repeat(np.arange(1, cases + 1), poses),
                "pose_index": np.tile(np.arange(poses), cases),
                "sn": self.sn.ravel(),
                "sn_low": (missing if self.sn_low is None else self.sn_low).ravel(),
                "sn_high": (missing if self.sn_high is None else self.sn_high).ravel(),
                "rms_error": np.sqrt(self.mean_square).ravel(),
            },
            {"sn": "dB", "sn_low": "dB", "sn_high": "dB", "rms_error": self.unit},
        )


@dataclass(frozen=True, eq=False, repr=False)
class StudyAnalysis(Displayed):
    """Steps 6-8 of the paper on one estimator's S/N of one response, aggregated over poses.

    Attributes
    ----------
    response, estimator, aggregate : str
    sn : ndarray (cases,)
        The analysed S/N, dB.
    response_table : ResponseTable
    anova : AnovaResult
    improvement : Improvement
        Against ``improvement.reference`` (0-based).
    tightening : tuple of DirectTighteningChoice
        The best sets of 1, 2, ... factors at their tightest tolerance (the others loosest), from the cases of the
        design when it holds every such set (a full factorial), else evaluated directly (see ``tightening_basis``).
    prediction : Prediction
        The additive model of the significant terms at the best level of every factor, beside the observed S/N
        (NaN when the design has no case there: ``tightening_basis.best_levels`` then holds a direct evaluation).
    tightening_basis : TighteningBasis or None
        How ``tightening`` was obtained: the method in words, the all-loose reference set and the best-levels set
        with their S/N by every estimator (``None`` in results written before it existed).
    """

    response: str
    estimator: str
    aggregate: str
    sn: np.ndarray
    response_table: ResponseTable
    anova: AnovaResult
    improvement: Improvement
    tightening: tuple[DirectTighteningChoice, ...]
    prediction: Prediction
    tightening_basis: TighteningBasis | None = None

    def __post_init__(self) -> None:
        freeze_arrays(self)

    def _summary_lines(self) -> list[str]:
        best = int(np.argmax(self.sn))
        reference = self.improvement.reference
        lines = [
            f"StudyAnalysis {self.response} by {self.estimator} ({self.aggregate} over poses): "
            f"{self.sn.shape[0]} cases",
            f"  best case {best + 1}: S/N {self.sn[best]:.4f} dB, RMS error "
            f"{self.improvement.rms_reduction_percent[best]:.1f} % lower than case {reference + 1} "
            f"({self.sn[reference]:.4f} dB)",
        ]
        for choice in self.tightening[:3]:
            names = " or ".join(", ".join(names) for names in choice.factors)
            lines.append(
                f"  tighten {choice.tightened_count}: {names}: S/N {choice.sn:.4f} dB, RMS error "
                f"{choice.rms_reduction_percent:.1f} % lower"
            )
        if len(self.tightening) > 3:
            lines.append(f"  ... {len(self.tightening) - 3} more sets in .tightening")
        lines.append("  .response_table, .anova, .prediction; to_frame() for the cases")
        return lines

    def to_frame(self) -> Any:
        """One row per case: ``case`` (1-based), ``sn`` (dB, the analysed aggregate), ``rms_reduction`` (%,
        against the reference case ``improvement.reference``)."""
        return frame_from_columns(
            "StudyAnalysis.to_frame",
            {
                "case": range(1, self.sn.shape[0] + 1),
                "sn": self.sn,
                "rms_reduction": self.improvement.rms_reduction_percent,
            },
            {"sn": "dB", "rms_reduction": "%"},
        )


@dataclass(frozen=True, eq=False, repr=False)
class StudyResult(Displayed):
    """Everything a study run produced.

    Attributes
    ----------
    config : StudyConfig
        The validated study.
    origin : str
        The study file as given (or ``"<config>"``).
    sha256 : str or None
        SHA-256 of the study file's bytes.
    robotol_version : str
    seed : int or None
        The Monte Carlo seed (``None`` without Monte Carlo).
    robot_name, robot_source, length_unit : str
    factors : tuple of FactorSummary
    poses : PoseSummary
    design : DesignSummary
    estimates : tuple of SNEstimate
        One per response and estimator, responses in order position, orientation.
    analyses : tuple of StudyAnalysis
        One per response and estimator.
    primary_estimator : str
        The estimator the analysis headline uses (``[analysis] estimator``).
    spec : SpecResult or None
        The cases' yield against ``[spec]`` (``None`` without one); results.json holds it in its own form
        (:mod:`robotol.study.codec`).
    workspace : WorkspaceSummary or None
        The pose sets and the per-pose, share, region and ranking view of each response (studies with
        ``[[pose_sets]]``; see :mod:`robotol.study.workspace`).
    identifiability : Identifiability or None
        Factors with no first-order effect, or redundant, over the poses (None in results of older versions).
    optimization : OptimizationResult or None
        The ``[optimize]`` section's allocation, Monte Carlo confirmation and Sobol cross-check (``None`` without
        one): what ``robotol optimize`` shows. results.json holds it under ``"optimization"`` only when present.
    """

    config: StudyConfig
    origin: str
    sha256: str | None
    robotol_version: str
    seed: int | None
    robot_name: str
    robot_source: str
    length_unit: str
    factors: tuple[FactorSummary, ...]
    poses: PoseSummary
    design: DesignSummary
    estimates: tuple[SNEstimate, ...]
    analyses: tuple[StudyAnalysis, ...]
    primary_estimator: str
    spec: SpecResult | None = None
    workspace: WorkspaceSummary | None = None
    identifiability: Identifiability | None = None
    optimization: OptimizationResult | None = None

    @property
    def responses(self) -> tuple[str, ...]:
        """The responses studied, in order."""
        return tuple(dict.fromkeys(estimate.response for estimate in self.estimates))

    @property
    def estimators(self) -> tuple[str, ...]:
        """The estimators run, in order."""
        return tuple(dict.fromkeys(estimate.estimator for estimate in self.estimates))

    @property
    def factor_names(self) -> tuple[str, ...]:
        """Display names of the factors."""
        return tuple(factor.name for factor in self.factors)

    def estimate(self, response: str, estimator: str) -> SNEstimate:
        """The estimate of ``response`` by ``estimator``; raises :class:`RobotolError` listing the valid pairs."""
        for item in self.estimates:
            if item.response == response and item.estimator == estimator:
                return item
        valid = ", ".join(f"{item.response}/{item.estimator}" for item in self.estimates)
        raise RobotolError(f"no estimate {response}/{estimator}; valid: {valid}")

    def primary_estimator_of(self, response: str) -> str:
        """The estimator the analysis of ``response`` uses: ``[analysis.<response>] estimator``, else the primary."""
        if response not in RESPONSES:
            return self.primary_estimator
        return self.config.analysis.for_response(response).estimator or self.primary_estimator

    def analysis_settings(self, response: str):
        """The merged ``[analysis]`` settings of ``response`` (:meth:`AnalysisSection.for_response`)."""
        return self.config.analysis.for_response(response)

    def analysis(self, response: str, estimator: str | None = None) -> StudyAnalysis:
        """The analysis of ``response`` by ``estimator`` (default the response's primary estimator)."""
        wanted = estimator or self.primary_estimator_of(response)
        for item in self.analyses:
            if item.response == response and item.estimator == wanted:
                return item
        valid = ", ".join(f"{item.response}/{item.estimator}" for item in self.analyses)
        raise RobotolError(f"no analysis {response}/{wanted}; valid: {valid}")

    def evaluation_counts(self) -> dict[str, int]:
        """Kinematics evaluations per estimator, summed over responses."""
        counts: dict[str, int] = {}
        for item in self.estimates:
            counts[item.estimator] = counts.get(item.estimator, 0) + item.evaluations
        return counts

    def _summary_lines(self) -> list[str]:
        design = self.design
        poses = len(self.poses.names)
        lines = [
            f"StudyResult {self.config.study.name!r}: robot {self.robot_name} ({self.length_unit}), "
            f"{len(self.factors)} factors, {design.inner_array} ({design.cases} cases) x {design.outer_array} "
            f"({design.outer_runs} runs), {poses} pose{'s' if poses != 1 else ''}",
            f"  estimators: {', '.join(self.estimators)}; evaluations "
            + ", ".join(f"{name} {count}" for name, count in self.evaluation_counts().items())
            + ("" if self.seed is None else f"; seed {self.seed}"),
        ]
        for response in self.responses:
            estimator = self.primary_estimator_of(response)
            try:
                analysis = self.analysis(response, estimator)
            except RobotolError:
                continue
            unit = self.estimate(response, estimator).unit
            best, worst = int(np.argmax(analysis.sn)), int(np.argmin(analysis.sn))
            line = (
                f"  {response} ({estimator} S/N, {analysis.aggregate} over poses): best case {best + 1} "
                f"{analysis.sn[best]:.3f} dB (RMS {10 ** (-analysis.sn[best] / 20):.4g} {unit}), worst case "
                f"{worst + 1} {analysis.sn[worst]:.3f} dB"
            )
            if analysis.tightening:
                first = analysis.tightening[0]
                line += (
                    f"; tighten first {' or '.join(', '.join(names) for names in first.factors)} "
                    f"(RMS -{first.rms_reduction_percent:.1f} %)"
                )
            lines.append(line)
        if self.spec is not None:
            for item in self.spec.responses:
                case = item.best_case()
                lines.append(
                    f"  {item.response} spec: best case {case.case} {100 * case.yield_fraction:.1f} % within "
                    f"{item.limit:g} {item.unit}"
                )
        if self.workspace is not None:
            lines.append(f"  workspace: {len(self.workspace.pose_sets)} pose sets (.workspace)")
        if self.optimization is not None:
            # The optimisation's own summary line, indented as one line of this one (.optimization for the rest).
            lines.append("  optimize: " + self.optimization._summary_lines()[0].removeprefix("OptimizationResult: "))
        if self.identifiability is not None and self.identifiability.flagged:
            flagged = ", ".join(self.identifiability.flagged)
            lines.append(f"  no effect or redundant to first order over these poses: {flagged} (.identifiability)")
        lines.append(
            "  next: .to_frame() (a row per response, estimator and case), .analysis(response).anova, "
            ".estimate(response, estimator), robotol.report.write_study_report(result, directory)"
        )
        return lines

    def to_frame(self) -> Any:
        """The result as one tidy pandas DataFrame: one row per response, estimator and case.

        Columns (units in ``frame.attrs["units"]``; docs/python-api.md):

        - ``response`` (``"position"`` / ``"orientation"``), ``estimator``, ``case`` (1-based);
        - one column per factor, named by its display name (``"<name> tolerance"`` when the name is one of the
          other columns): the case's tolerance, in the factor's user unit (degrees for angles, the length unit);
        - ``sn`` (dB): the S/N aggregated over poses by the response's ``[analysis] aggregate``;
        - ``aggregate``: that aggregate (``"mean"``, ``"worst"``, ``"pooled"``);
        - ``rms_error``: the RMS error over every pose (the root of the mean square averaged over poses), in the
          row's ``unit`` (the length unit for position, ``"deg"`` for orientation);
        - ``rms_reduction`` (%): the analysed S/N's RMS reduction against the analysis' reference case (NaN without
          an analysis of that response and estimator).

        Raises
        ------
        RobotolError
            When pandas is not installed (``pip install pandas``; from a clone, ``pip install '.[pandas]'``).
        """
        fixed = ("response", "estimator", "case", "sn", "aggregate", "rms_error", "unit", "rms_reduction")
        factor_columns = [name if name not in fixed else f"{name} tolerance" for name in self.factor_names]
        cases = self.design.cases
        columns: dict[str, list[Any]] = {name: [] for name in ("response", "estimator", "case", *factor_columns)}
        columns.update({name: [] for name in ("sn", "aggregate", "rms_error", "unit", "rms_reduction")})
        for estimate in self.estimates:
            aggregate = self.analysis_settings(estimate.response).aggregate
            reduction = np.full(cases, np.nan)
            for analysis in self.analyses:
                if analysis.response == estimate.response and analysis.estimator == estimate.estimator:
                    reduction = analysis.improvement.rms_reduction_percent
            columns["response"] += [estimate.response] * cases
            columns["estimator"] += [estimate.estimator] * cases
            columns["case"] += list(range(1, cases + 1))
            for index, name in enumerate(factor_columns):
                columns[name] += self.design.tolerances[:, index].tolist()
            columns["sn"] += estimate.aggregate(aggregate).tolist()
            columns["aggregate"] += [aggregate] * cases
            columns["rms_error"] += np.sqrt(np.mean(estimate.mean_square, axis=1)).tolist()
            columns["unit"] += [estimate.unit] * cases
            columns["rms_reduction"] += np.asarray(reduction, dtype=float).tolist()
        units = {name: factor.unit for name, factor in zip(factor_columns, self.factors, strict=True)}
        response_units = sorted({estimate.unit for estimate in self.estimates})
        units.update(
            {
                "sn": "dB",
                "rms_error": response_units[0]
                if len(response_units) == 1
                else f"{' or '.join(response_units)}: the row's unit column",
                "rms_reduction": "%",
            }
        )
        return frame_from_columns("StudyResult.to_frame", columns, units)


_CODEC_NAMES = frozenset(
    (
        "RESULT_FORMAT",
        "result_to_json_data",
        "result_from_json_data",
        "result_json_text",
        "save_results",
        "load_results",
    )
)


def __getattr__(name: str) -> Any:
    # The JSON round trip lives in robotol.study.codec (which imports this module); these names stay reachable here.
    if name in _CODEC_NAMES:
        from robotol.study import codec

        return getattr(codec, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
