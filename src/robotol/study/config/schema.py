"""The study file schema (``schema_version = 1``): pydantic models of every section, validated once at load.

The models check each value on its own (types, ranges, allowed names, unknown keys); checks that relate several
values (factor names, interactions, the robot's joint count) are in :mod:`robotol.study.config.checks` and
:mod:`robotol.study.resolve`. ``docs/study-files.md`` documents the schema with a complete example.

Units are explicit in the keys: ``*_deg`` keys are degrees; ``tolerances`` and ``position`` are in the robot's
length unit (the robot file declares it).

Public names: ``SCHEMA_VERSION``, ``StudyConfig`` and its sections (``StudySection``, ``RobotSection``,
``PoseSection``, ``PoseSetSection``, ``WorkspaceSection``, ``RunSection``, ``FactorSection``,
``InnerDesignSection``, ``OuterDesignSection``, ``DesignSection``,
``ResponsesSection``, ``TaguchiSection``, ``MonteCarloSection``, ``AnalyticSection``, ``EstimatorsSection``,
``AnalysisSection``, ``AnalysisOverrideSection``), ``ESTIMATOR_NAMES``, ``ANALYSIS_KEYS``, ``RESPONSE_NAMES``,
``MIN_SAMPLES``, ``MAX_SAMPLES``, ``as_immutable``, ``TransformSection``.
"""

from __future__ import annotations

import math
from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, field_validator

from robotol.options import (
    ESTIMATORS,
    RESPONSES,
    Distribution,
    Estimator,
    ImprovementMeasure,
    LengthUnit,
    Measure,
    OrientationMetric,
    PoseAggregate,
    PoseSetMethod,
)
from robotol.study.config.iso9283_section import Iso9283Section
from robotol.study.config.optimize_section import OptimizeSection
from robotol.study.config.spec_section import SpecSection

SCHEMA_VERSION = 1
ESTIMATOR_NAMES = ESTIMATORS
MIN_SAMPLES = 100
MAX_SAMPLES = 100_000_000
MAX_SEARCH_LIMIT = 10**9
"""Largest ``[design.inner] search_limit`` (hours of search)."""

FiniteFloat = Annotated[float, Field(allow_inf_nan=False)]
PositiveFloat = Annotated[float, Field(gt=0.0, allow_inf_nan=False)]
Name = Annotated[str, Field(min_length=1, max_length=64, pattern=r"^[A-Za-z][A-Za-z0-9_.+-]*$")]
ReferenceCase = int | Literal["loosest"]
"""A tolerance case: its 1-based number, or ``"loosest"`` (every factor at its loosest tolerance)."""
Parameter = Annotated[
    str,
    Field(
        pattern=r"^((theta|alpha|d|a)[1-9][0-9]*|\S+\.(x|y|z|roll_deg|pitch_deg|yaw_deg|offset_deg|offset|axis_a_deg|axis_b_deg))$"
    ),
]
"""A DH parameter (``theta2``), a URDF joint's (``elbow_joint.yaw_deg``) or a frame's (``base.x``)."""
Row3 = tuple[FiniteFloat, FiniteFloat, FiniteFloat]
Column = Annotated[int, Field(ge=1, le=1000)]


class _Section(BaseModel):
    # strict: no silent conversion of "1" to 1 or true to 1; frozen: a validated config cannot change.
    model_config = ConfigDict(extra="forbid", strict=True, frozen=True)


class StudySection(_Section):
    """``[study]``: what the study is."""

    name: Annotated[str, Field(min_length=1, max_length=200)]
    description: str = ""


class TransformSection(_Section):
    """A rigid transform: ``xyz`` (length unit) and ``rpy_deg`` = (phi, Gamma, psi) of Rz(phi) Ry(Gamma) Rx(psi),
    as in robot files and poses."""

    xyz: Row3 = (0.0, 0.0, 0.0)
    rpy_deg: Row3 = (0.0, 0.0, 0.0)


class RobotSection(_Section):
    """``[robot]``: exactly one of ``builtin``, ``file`` (relative to the study file), ``inline`` or ``urdf``.

    ``inline`` is a table with the content of a robot file (the schema of ``robotol robots show``). ``urdf`` is a
    URDF file (relative to the study file) with the chain from ``base_link`` (default: the root link) to
    ``tip_link`` (default: the single leaf link), an optional ``tool`` transform after ``tip_link`` and the
    ``length_unit`` of the study (default ``"m"``, the URDF's own; the file's lengths are converted).
    """

    builtin: Annotated[str, Field(min_length=1)] | None = None
    file: Annotated[str, Field(min_length=1)] | None = None
    inline: dict[str, Any] | None = None
    urdf: Annotated[str, Field(min_length=1)] | None = None
    base_link: Annotated[str, Field(min_length=1)] | None = None
    tip_link: Annotated[str, Field(min_length=1)] | None = None
    tool: TransformSection | None = None
    length_unit: LengthUnit | None = None


class PoseSection(_Section):
    """``[[poses]]``: a nominal pose, by joint values or by a Cartesian target solved by inverse kinematics.

    ``joints_deg``: one value per joint, degrees for revolute joints (the robot's length unit for prismatic ones).
    ``position`` (length unit) with an optional orientation, either ``rpy_deg`` = (phi, Gamma, psi) of
    Rz(phi) Ry(Gamma) Rx(psi) or ``rotation`` (3 rows of 3; a printed, slightly non-orthonormal matrix is replaced
    by the nearest rotation); the optional ``initial_deg`` seeds the inverse kinematics.
    """

    name: Name | None = None
    joints_deg: tuple[FiniteFloat, ...] | None = None
    position: tuple[FiniteFloat, FiniteFloat, FiniteFloat] | None = None
    rpy_deg: tuple[FiniteFloat, FiniteFloat, FiniteFloat] | None = None
    rotation: tuple[Row3, Row3, Row3] | None = None
    initial_deg: tuple[FiniteFloat, ...] | None = None


MAX_POSE_SET_POINTS = 100_000
"""Most points of one pose set (and most poses of a study): the results hold an S/N per case and pose."""
Range = tuple[FiniteFloat, FiniteFloat]
Points = Annotated[int, Field(ge=1, le=MAX_POSE_SET_POINTS)]


class PoseSetSection(_Section):
    """``[[pose_sets]]``: many nominal poses at once (beside or instead of ``[[poses]]``).

    ``space = "joint"``: joint values within ``ranges_deg`` (one ``[low, high]`` per joint, degrees for revolute
    joints, the length unit for prismatic ones; default the joint limits). ``space = "cartesian"``: tool positions
    in the box ``box_low`` .. ``box_high`` (length unit) with the orientation ``rpy_deg`` or ``rotation`` (none:
    position only), each solved by inverse kinematics from ``initial_deg``; unreachable points are listed in the
    results and left out. ``method``: ``"grid"`` (``points`` per axis: one count, or one per joint / per x, y,
    z), ``"sobol"`` or ``"latin-hypercube"`` (``samples`` points, scrambled with ``seed``) or ``"csv"`` (``file``,
    relative to the study file: one pose a row, n joint values, or x, y, z [, rpy in degrees] for a Cartesian
    set). ``name``: the prefix of the poses' names (``name-0001``, ...; default the method).
    """

    name: Name | None = None
    space: Literal["joint", "cartesian"] = "joint"
    method: PoseSetMethod
    points: Points | tuple[Points, ...] | None = None
    samples: Points | None = None
    seed: Annotated[int, Field(ge=0, lt=2**63)] = 0
    ranges_deg: tuple[Range, ...] | None = None
    box_low: Row3 | None = None
    box_high: Row3 | None = None
    rpy_deg: Row3 | None = None
    rotation: tuple[Row3, Row3, Row3] | None = None
    initial_deg: tuple[FiniteFloat, ...] | None = None
    file: Annotated[str, Field(min_length=1)] | None = None


class WorkspaceSection(_Section):
    """``[workspace]``: how the per-pose results of the pose sets are summarised.

    ``sn_threshold_db``: the S/N the workspace share is measured against (the share of poses, and of volume for a
    Cartesian grid, at or above it). ``case``: the tolerance case whose per-pose S/N is mapped (1-based or
    ``"loosest"``; default the analysis' reference case). ``map_joints``: the two joints (1-based) of the
    joint-space heat map and of the regions of a joint set (default the first two whose values vary).
    ``region_bins``: each region axis is cut into this many equal ranges.
    """

    sn_threshold_db: FiniteFloat | None = None
    case: Any = None
    map_joints: tuple[Annotated[int, Field(ge=1, le=64)], Annotated[int, Field(ge=1, le=64)]] | None = None
    region_bins: Annotated[int, Field(ge=1, le=10)] = 2

    @field_validator("case")
    @classmethod
    def _case(cls, value: Any) -> ReferenceCase | None:
        return None if value is None else _check_reference_case(value)


class RunSection(_Section):
    """``[run]``: how the run uses the machine. ``memory_mib``: the working-memory budget (MiB) every estimator
    with a ``memory_bytes`` argument chunks its batches under (default the estimators' own, 64 MiB)."""

    memory_mib: Annotated[int, Field(ge=1, le=2**20)] | None = None


class FactorSection(_Section):
    """``[[factors]]``: one toleranced parameter and its candidate tolerances, tightest first (level 1 is the
    tightest, the last level the loosest; a wrong order is an error, see :mod:`robotol.study.config.checks`).

    Angles (``theta<i>``, ``alpha<i>``, names ending in ``_deg``) take ``tolerances_deg``; lengths (``d<i>``,
    ``a<i>``, ``<joint>.x``, ``base.z``, a prismatic ``<joint>.offset``) take ``tolerances`` in the robot's length
    unit; ``unit``, if given, must equal that unit (a guard, not a conversion).
    """

    parameter: Parameter
    name: Name | None = None
    tolerances_deg: tuple[PositiveFloat, ...] | None = None
    tolerances: tuple[PositiveFloat, ...] | None = None
    unit: Annotated[str, Field(min_length=1)] | None = None


class InnerDesignSection(_Section):
    """``[design.inner]``: the tolerance cases: ``"full-factorial"``, ``"auto"`` or an orthogonal array name.

    ``"auto"`` takes the smallest catalogue array that holds every factor and keeps the ``interactions`` (pairs
    of factor names) free of main effects. With a named array, ``columns`` (1-based, one per factor) assigns the
    factors; without it the first fitting columns are used (or, with ``interactions``, the assignment that keeps
    them free). The ANOVA fits these interactions, plus any listed in ``[analysis]``. ``search_limit``: the most
    placements ``"auto"`` tries per array (as ``robotol arrays choose --search-limit``; default
    ``DEFAULT_SEARCH_LIMIT``).
    """

    array: Annotated[str, Field(min_length=1)] = "full-factorial"
    columns: tuple[Column, ...] | None = None
    interactions: tuple[tuple[Name, Name], ...] = ()
    search_limit: Annotated[int, Field(ge=1, le=MAX_SEARCH_LIMIT)] | None = None


class OuterDesignSection(_Section):
    """``[design.outer]``: the noise array of the Taguchi estimator.

    ``array = "auto"`` picks the smallest array of strength >= 2 with a column per factor; otherwise an array name
    with optional 1-based ``columns`` (one per factor). ``levels``: 2 (nominal -/+ tolerance, the paper) or 3
    (-t, 0, +t).
    """

    array: Annotated[str, Field(min_length=1)] = "auto"
    columns: tuple[Column, ...] | None = None
    levels: Literal[2, 3] = 2


class DesignSection(_Section):
    """``[design]``: the inner (tolerance cases) and outer (noise) designs."""

    inner: InnerDesignSection = InnerDesignSection()
    outer: OuterDesignSection = OuterDesignSection()


class ResponsesSection(_Section):
    """``[responses]``: which pose error is measured, and the S/N type.

    ``measure``: position error (length unit), orientation error (degrees) or both. ``orientation_metric``:
    ``"geodesic"`` (the default: the angle of the rotation from nominal to actual) or ``"rpy"`` (the paper: root
    sum of squares of the roll-pitch-yaw differences, which overstates the error near pitch = +-90 deg). ``sn``:
    the S/N ratio of the per-case errors; a pose error is smaller-the-better, the only S/N that all three
    estimators compute.
    """

    measure: Measure = "position"
    orientation_metric: OrientationMetric = "geodesic"
    sn: Literal["smaller"] = "smaller"


class TaguchiSection(_Section):
    """``[estimators.taguchi]``: the outer array estimator (its design is ``[design.outer]``)."""


class MonteCarloSection(_Section):
    """``[estimators.montecarlo]``: sampled deviations.

    ``distribution``: normal with sigma = tolerance / ``k``, uniform on +-tolerance, or normal truncated at
    +-tolerance (sigma = tolerance / ``k``). ``common_random_numbers``: the same draws, scaled by each case's
    tolerances, for every case (the paper). ``confidence``: level of the interval on each S/N.
    """

    samples: Annotated[int, Field(ge=MIN_SAMPLES, le=MAX_SAMPLES)] = 10_000
    distribution: Distribution = "normal"
    k: Annotated[float, Field(gt=0.0, le=100.0, allow_inf_nan=False)] = 1.0
    common_random_numbers: bool = True
    seed: Annotated[int, Field(ge=0, lt=2**63)] = 0
    confidence: Annotated[float, Field(gt=0.0, lt=1.0, allow_inf_nan=False)] = 0.95


class AnalyticSection(_Section):
    """``[estimators.analytic]``: first-order propagation through the parameter Jacobian."""

    distribution: Distribution | None = None
    k: Annotated[float, Field(gt=0.0, le=100.0, allow_inf_nan=False)] | None = None


class EstimatorsSection(_Section):
    """``[estimators]``: each sub-table present runs that estimator (an empty table runs it with defaults)."""

    taguchi: TaguchiSection | None = None
    montecarlo: MonteCarloSection | None = None
    analytic: AnalyticSection | None = None

    def enabled(self) -> tuple[str, ...]:
        """Names of the estimators to run, in the order taguchi, montecarlo, analytic."""
        return tuple(name for name in ESTIMATOR_NAMES if getattr(self, name) is not None)


def _check_reference_case(value: Any) -> ReferenceCase:
    if value == "loosest" and isinstance(value, str):
        return "loosest"
    if isinstance(value, int) and not isinstance(value, bool) and value >= 1:
        return value
    raise ValueError(f'got {value!r}; allowed: a case number >= 1 or "loosest"')


Interactions = tuple[tuple[Name, Name], ...]
PoolTerms = tuple[Annotated[str, Field(min_length=1)], ...]
TieTolerance = Annotated[float, Field(ge=0.0, le=10.0, allow_inf_nan=False)]
ANALYSIS_KEYS: tuple[str, ...] = (
    "estimator",
    "aggregate",
    "interactions",
    "pool",
    "auto_pool",
    "reference_case",
    "tie_tolerance_db",
)
"""The keys of ``[analysis]`` that ``[analysis.position]`` and ``[analysis.orientation]`` may override."""
RESPONSE_NAMES = RESPONSES


class AnalysisOverrideSection(_Section):
    """``[analysis.position]`` / ``[analysis.orientation]``: the keys of ``[analysis]`` for one response only.

    Every key is optional and defaults to the top-level ``[analysis]`` value (so a study without these tables
    analyses both responses alike). Use it where the responses differ, e.g. a term that matters for orientation
    but not for position must not be pooled for both.
    """

    estimator: Estimator | None = None
    aggregate: PoseAggregate | None = None
    interactions: Interactions | None = None
    pool: PoolTerms | None = None
    auto_pool: bool | None = None
    reference_case: Any = None
    tie_tolerance_db: TieTolerance | None = None

    @field_validator("reference_case")
    @classmethod
    def _reference_case(cls, value: Any) -> ReferenceCase | None:
        return None if value is None else _check_reference_case(value)


class AnalysisSection(_Section):
    """``[analysis]``: response tables, ANOVA and improvements, on one estimator's S/N aggregated over poses.

    ``estimator`` (default: the first run of taguchi, montecarlo, analytic); ``aggregate`` over poses:
    ``"mean"`` (the mean of the per-pose S/N), ``"worst"`` (the lowest per-pose S/N) or ``"pooled"`` (the S/N of
    the mean square over poses); the ANOVA has a main effect per factor and the ``interactions`` (pairs of factor
    names); ``pool``: terms pooled into the error (a factor name, or ``"AxB"`` for an interaction);
    ``auto_pool``: pool small terms by the rule stated in the report; ``reference_case``: the case improvements
    are measured against (1-based, or ``"loosest"``: every factor at its last, loosest tolerance);
    ``tie_tolerance_db``: tightening choices within this many dB of the best are reported as ties.
    ``improvement``: how the report states an improvement: ``"rms"`` (the reduction of the RMS error, always
    shown) or ``"db_ratio"`` (also the paper's ratio of dB values, ``(SN - SN_ref) / SN_ref x 100``, which
    depends on the length unit; docs/analysis.md). ``position`` / ``orientation``: optional per-response tables
    overriding any of these keys but ``improvement`` (:class:`AnalysisOverrideSection`); :meth:`for_response`
    merges them.
    """

    estimator: Estimator | None = None
    aggregate: PoseAggregate = "mean"
    interactions: Interactions = ()
    pool: PoolTerms = ()
    auto_pool: bool = False
    reference_case: Any = "loosest"
    tie_tolerance_db: TieTolerance = 0.005
    improvement: ImprovementMeasure = "rms"
    position: AnalysisOverrideSection | None = None
    orientation: AnalysisOverrideSection | None = None

    @field_validator("reference_case")
    @classmethod
    def _reference_case(cls, value: Any) -> ReferenceCase:
        if value is None:
            raise ValueError('got None; allowed: a case number >= 1 or "loosest"')
        return _check_reference_case(value)

    def override(self, response: str) -> AnalysisOverrideSection | None:
        """The ``[analysis.<response>]`` table, or ``None``."""
        if response not in RESPONSE_NAMES:
            raise ValueError(f"unknown response {response!r}; valid: {', '.join(RESPONSE_NAMES)}")
        return getattr(self, response)

    def for_response(self, response: str) -> AnalysisSection:
        """The analysis settings of ``response``: ``[analysis]`` with ``[analysis.<response>]``'s keys over it.

        The result has no per-response tables of its own.
        """
        values = {key: getattr(self, key) for key in ANALYSIS_KEYS}
        override = self.override(response)
        if override is not None:
            values.update({key: getattr(override, key) for key in ANALYSIS_KEYS if getattr(override, key) is not None})
        return AnalysisSection(**values)

    def source_of(self, response: str, key: str) -> tuple[str, ...]:
        """The key path that sets ``key`` for ``response`` (``("analysis", response, key)`` when overridden)."""
        override = self.override(response)
        if override is not None and getattr(override, key) is not None:
            return ("analysis", response, key)
        return ("analysis", key)


def _default_estimators() -> EstimatorsSection:
    return EstimatorsSection(taguchi=TaguchiSection(), montecarlo=MonteCarloSection(), analytic=AnalyticSection())


class StudyConfig(_Section):
    """A whole study file, validated. Build one from a parsed TOML mapping with :meth:`from_mapping`."""

    schema_version: int
    study: StudySection
    robot: RobotSection
    poses: Annotated[tuple[PoseSection, ...], Field(max_length=10_000)] = ()
    pose_sets: Annotated[tuple[PoseSetSection, ...], Field(min_length=1, max_length=100)] | None = None
    workspace: WorkspaceSection | None = None
    run: RunSection | None = None
    factors: Annotated[tuple[FactorSection, ...], Field(min_length=1, max_length=200)]
    design: DesignSection = DesignSection()
    responses: ResponsesSection = ResponsesSection()
    estimators: EstimatorsSection = Field(default_factory=_default_estimators)
    analysis: AnalysisSection = AnalysisSection()
    optimize: OptimizeSection | None = None
    iso9283: Iso9283Section | None = None
    spec: SpecSection | None = None

    @field_validator("schema_version")
    @classmethod
    def _schema_version(cls, value: int) -> int:
        if value != SCHEMA_VERSION:
            raise ValueError(f"got {value!r}; this robotol reads schema_version = {SCHEMA_VERSION}")
        return value

    @classmethod
    def from_mapping(cls, mapping: dict[str, Any]) -> StudyConfig:
        """Validate a parsed TOML (or JSON) mapping; raises :class:`pydantic.ValidationError`."""
        return cls.model_validate(as_immutable(mapping))

    def to_mapping(self) -> dict[str, Any]:
        """The config as plain JSON-compatible data (lists, dicts); ``from_mapping`` reads it back."""
        return self.model_dump(mode="json", exclude_none=True)


def as_immutable(value: Any, *, path: tuple[str, ...] = ()) -> Any:
    """Turn lists into tuples recursively (the models are strict and frozen), except inside ``robot.inline``.

    The inline robot table is handed to the robot reader as it was parsed.
    """
    if path == ("robot", "inline"):
        return value
    if isinstance(value, dict):
        return {key: as_immutable(item, path=(*path, str(key))) for key, item in value.items()}
    if isinstance(value, list | tuple):
        return tuple(as_immutable(item, path=(*path, "[]")) for item in value)
    if isinstance(value, float) and math.isnan(value):
        return value
    return value
