"""The typed result of a study run, its pandas tables, and its JSON round trip.

Units: tolerances and joint values in user units (degrees for angles, the robot's length unit for lengths);
S/N in dB; mean squares in the response unit squared (length unit^2 or deg^2).

Public names: ``StudyResult``, ``SNEstimate``, ``DeviationSpread``, ``StudyAnalysis``, ``FactorSummary``,
``PoseSummary``, ``DesignSummary``, ``RESULT_FORMAT``, ``save_results(result, path)``, ``load_results(path)``,
``result_to_json_data(result)``, ``result_json_text(result)``, ``result_from_json_data(data)``,
``aggregate_sn(sn, mean_square, name)``.
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
import types
import typing
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from robotol.analysis import AnovaResult, Improvement, Prediction, ResponseTable
from robotol.analysis.identifiability import Identifiability
from robotol.atomic import write_text_atomic
from robotol.design.assignment import Alias
from robotol.errors import RobotolError, StudyFileError
from robotol.evaluate.montecarlo import BLOCK_SAMPLES
from robotol.evaluate.sn import sn_from_mean_square
from robotol.study.schema import StudyConfig
from robotol.study.spec_result import SpecResult
from robotol.study.tightening import DirectTighteningChoice, TighteningBasis
from robotol.study.workspace import WorkspaceSummary

if TYPE_CHECKING:
    # Resolved when a result is read back (_field_hints): the allocation stage is not imported to run a study
    # without [optimize].
    from robotol.optimize.run import OptimizationResult

RESULT_FORMAT = "robotol-study-result/1"
AGGREGATES = ("mean", "worst", "pooled")


def aggregate_sn(sn: np.ndarray, mean_square: np.ndarray, name: str) -> np.ndarray:
    """Per-case S/N (cases,) from per-pose ``sn`` and ``mean_square`` (cases, P), aggregated over poses.

    ``"mean"``: the mean of the per-pose S/N; ``"worst"``: the lowest; ``"pooled"``: -10 log10 of the mean square
    averaged over poses (dB).
    """
    if name == "mean":
        return np.mean(sn, axis=1)
    if name == "worst":
        return np.min(sn, axis=1)
    if name == "pooled":
        return sn_from_mean_square(np.mean(mean_square, axis=1))
    raise StudyFileError(f"unknown aggregate {name!r}; valid: {', '.join(AGGREGATES)}")


@dataclass(frozen=True)
class FactorSummary:
    """One factor: display ``name``, DH ``parameter``, ``unit`` (``"deg"`` or the length unit) and its candidate
    ``tolerances`` in that unit (level 1 first)."""

    name: str
    parameter: str
    unit: str
    tolerances: tuple[float, ...]


@dataclass(frozen=True, eq=False)
class PoseSummary:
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


@dataclass(frozen=True, eq=False)
class DesignSummary:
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

    @property
    def cases(self) -> int:
        """Number of tolerance cases."""
        return int(self.levels.shape[0])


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


@dataclass(frozen=True, eq=False)
class SNEstimate:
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

    def aggregate(self, name: str) -> np.ndarray:
        """The aggregate over poses named ``name`` (``"mean"``, ``"worst"`` or ``"pooled"``), (cases,)."""
        return aggregate_sn(self.sn, self.mean_square, name)


@dataclass(frozen=True, eq=False)
class StudyAnalysis:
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


@dataclass(frozen=True, eq=False)
class StudyResult:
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
        (:meth:`SpecResult.to_json_data`).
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
        if response not in ("position", "orientation"):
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

    def to_frame(self) -> dict[str, Any]:
        """The result's tables as pandas DataFrames, by name (see :func:`robotol.study.tables.result_tables`).

        Raises
        ------
        RobotolError
            When pandas is not installed (``pip install pandas``; from a clone, ``pip install '.[pandas]'``).
        """
        try:
            import pandas
        except ImportError:
            raise RobotolError(
                "StudyResult.to_frame needs pandas, which is not installed: python -m pip install pandas "
                "(or, from a robotol clone, python -m pip install '.[pandas]')"
            ) from None
        from robotol.study.tables import result_tables

        frames = {}
        for table in result_tables(self):
            frames[table.name] = pandas.DataFrame(
                [list(row) for row in table.rows], columns=[column.header for column in table.columns]
            )
        return frames


# --- JSON round trip -------------------------------------------------------------------------------------------


def _to_json(value: Any) -> Any:
    if isinstance(value, StudyConfig):
        return value.to_mapping()
    if isinstance(value, SpecResult):
        return _to_json(value.to_json_data())
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return {field.name: _to_json(getattr(value, field.name)) for field in dataclasses.fields(value)}
    if isinstance(value, np.ndarray):
        return _to_json(value.tolist())
    if isinstance(value, np.generic):
        return _to_json(value.item())
    if isinstance(value, float):
        if math.isnan(value):
            return None
        # Strict JSON has no infinity; a string keeps it exact (an F ratio over a zero error is +inf).
        return value if math.isfinite(value) else ("inf" if value > 0 else "-inf")
    if isinstance(value, list | tuple):
        return [_to_json(item) for item in value]
    if isinstance(value, dict):
        return {str(key): _to_json(item) for key, item in value.items()}
    return value


def result_to_json_data(result: StudyResult) -> dict[str, Any]:
    """The result as strict-JSON data: NaN becomes ``null``, infinities the strings ``"inf"`` / ``"-inf"``."""
    data = _to_json(result)
    if result.optimization is None:
        # Results of studies without [optimize] keep the content they always had.
        del data["optimization"]
    summary = {
        "format": RESULT_FORMAT,
        "robotol_version": result.robotol_version,
        "seed": result.seed,
        # The random-number block: with the seed it fixes every Monte Carlo number, whatever the workers.
        "block_samples": None if result.seed is None else BLOCK_SAMPLES,
        "study_sha256": result.sha256,
        "evaluations": result.evaluation_counts(),
    }
    return {**summary, **data}


def _nan_for_none(value: Any) -> Any:
    if value is None:
        return math.nan
    if value in ("inf", "-inf"):
        return float(value)
    if isinstance(value, list):
        return [_nan_for_none(item) for item in value]
    return value


def _array(value: Any) -> np.ndarray:
    array = np.array(value)
    if array.dtype == object or array.dtype.kind not in "biuf":
        array = np.array(_nan_for_none(value), dtype=float)
    array.setflags(write=False)
    return array


def _from_json(hint: Any, value: Any) -> Any:
    origin = typing.get_origin(hint)
    if origin in (typing.Union, types.UnionType):
        members = [member for member in typing.get_args(hint) if member is not type(None)]
        if value is None:
            if type(None) in typing.get_args(hint):
                return None
            return _from_json(members[0], value)
        return _from_json(members[0], value) if len(members) == 1 else value
    if hint is StudyConfig:
        return StudyConfig.from_mapping(value)
    if hint is SpecResult:
        return SpecResult.from_json_data(value)
    if isinstance(hint, type) and dataclasses.is_dataclass(hint):
        hints = _field_hints(hint)
        fields = {field.name for field in dataclasses.fields(hint) if field.init}
        return hint(**{name: _from_json(hints[name], value[name]) for name in fields if name in value})
    if hint is np.ndarray:
        return _array(value)
    if hint is float:
        return math.nan if value is None else float(value)
    if hint is int and isinstance(value, str):
        return value
    if origin in (tuple, Sequence, list) or hint is tuple:
        arguments = typing.get_args(hint)
        item_hint = arguments[0] if arguments else Any
        return tuple(_from_json(item_hint, item) for item in value)
    return value


def _field_hints(cls: type) -> dict[str, Any]:
    """The resolved type hints of a dataclass's fields (with the names result.py imports only for type checking)."""
    if cls is StudyResult:
        from robotol.optimize.run import OptimizationResult

        return typing.get_type_hints(cls, localns={"OptimizationResult": OptimizationResult})
    return typing.get_type_hints(cls)


def result_from_json_data(data: dict[str, Any]) -> StudyResult:
    """Rebuild a :class:`StudyResult` from :func:`result_to_json_data` output."""
    if not isinstance(data, dict) or data.get("format") != RESULT_FORMAT:
        found = data.get("format") if isinstance(data, dict) else type(data).__name__
        raise StudyFileError(f"not a robotol study result (format {found!r}; expected {RESULT_FORMAT!r})")
    try:
        return _from_json(StudyResult, data)
    except (KeyError, TypeError, ValueError) as error:
        if isinstance(error, RobotolError):
            raise
        raise StudyFileError(f"malformed study result: {type(error).__name__}: {error}") from None


def result_json_text(result: StudyResult) -> str:
    """The text of a results file: :func:`result_to_json_data` as indented strict JSON, ending with a newline."""
    return json.dumps(result_to_json_data(result), indent=2, allow_nan=False) + "\n"


def save_results(result: StudyResult, path: str | os.PathLike[str]) -> Path:
    """Write ``result`` as strict JSON (atomically); :func:`load_results` reads it back."""
    return write_text_atomic(path, result_json_text(result))


def load_results(path: str | os.PathLike[str]) -> StudyResult:
    """Read a result written by :func:`save_results`."""
    try:
        text = Path(path).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as error:
        raise StudyFileError(f"{path}: cannot read the results file: {error}") from None
    try:
        data = json.loads(text)
    except json.JSONDecodeError as error:
        raise StudyFileError(f"{path}: malformed JSON at line {error.lineno}: {error.msg}") from None
    return result_from_json_data(data)
