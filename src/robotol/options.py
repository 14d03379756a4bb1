"""Option vocabularies and defaults, defined once for the study files, the Python API and the command line.

A base module (no numpy, no stage): ``robotol SUB --help`` lists these choices without paying for the stages'
imports, and every stage, the study schema (pydantic) and the CLI take them from here, so each vocabulary is
written once. Each vocabulary is a ``Literal`` type with the tuple of its values beside it (``get_args`` of the
type, in the order the messages list them); :func:`checked_choice` is the one check at the boundary of the Python
API, and its error lists the valid choices.

Public names: the types ``SNKind``, ``Estimator``, ``Response``, ``Measure``, ``OrientationMetric``, ``Distribution``,
``PoseAggregate``, ``TargetAggregate``, ``TargetKind``, ``YieldReading``, ``AllocationMethod``, ``ImprovementMeasure``,
``OutputFormat``, ``PoseSetMethod``, ``LengthUnit``, ``JointNoiseKind``, ``MeasuredData``, ``Convention``,
``LimitAction``, ``SignificanceMethod`` (how an ANOVA judges significance) and their value tuples (``SN_KINDS``,
``ESTIMATORS``, ...); ``METRES_PER_UNIT``; ``checked_choice``; ``DEFAULT_SEARCH_LIMIT`` (placements tried per array when
choosing or placing on an orthogonal array).
"""

from __future__ import annotations

from typing import Literal, TypeVar, get_args

from robotol.errors import UnknownNameError

SNKind = Literal["smaller", "larger", "nominal", "nominal-variance"]
"""S/N kinds: smaller-, larger-the-better, nominal-the-best, nominal-the-best of the variance."""
SN_KINDS: tuple[str, ...] = get_args(SNKind)

Estimator = Literal["taguchi", "montecarlo", "analytic"]
"""The three estimators of the per-case, per-pose mean square, in the order studies list them."""
ESTIMATORS: tuple[str, ...] = get_args(Estimator)

Response = Literal["position", "orientation"]
"""The error measured at the end effector."""
RESPONSES: tuple[str, ...] = get_args(Response)

Measure = Literal["position", "orientation", "both"]
"""What a study's ``[measure] response`` asks for: one response or both."""
MEASURES: tuple[str, ...] = get_args(Measure)

OrientationMetric = Literal["rpy", "geodesic"]
"""How an orientation error is measured: roll-pitch-yaw differences, or the geodesic angle."""
ORIENTATION_METRICS: tuple[str, ...] = get_args(OrientationMetric)

Distribution = Literal["normal", "uniform", "truncated-normal"]
"""Distributions of a parameter's deviation within its tolerance."""
DISTRIBUTIONS: tuple[str, ...] = get_args(Distribution)

PoseAggregate = Literal["mean", "worst", "pooled"]
"""How per-pose S/N become one per case: their mean, the lowest, or the S/N of the pooled mean square."""
POSE_AGGREGATES: tuple[str, ...] = get_args(PoseAggregate)

TargetAggregate = Literal["worst", "pooled"]
"""How an accuracy target reads the poses: every pose must meet it, or the mean square pooled over them."""
TARGET_AGGREGATES: tuple[str, ...] = get_args(TargetAggregate)

TargetKind = Literal["min_sn_db", "max_rms_error"]
"""An accuracy target: an S/N floor in dB, or an RMS error ceiling."""
TARGET_KINDS: tuple[str, ...] = get_args(TargetKind)

YieldReading = Literal["worst-pose", "every-pose"]
"""Where a yield target is judged: at the worst spec pose, or at every spec pose at once."""
YIELD_READINGS: tuple[str, ...] = get_args(YieldReading)

AllocationMethod = Literal["auto", "exhaustive", "continuous"]
"""How the cost-optimal allocation searches."""
ALLOCATION_METHODS: tuple[str, ...] = get_args(AllocationMethod)

ImprovementMeasure = Literal["rms", "db_ratio"]
"""How an improvement is stated: the RMS-error reduction, or the paper's ratio of dB values."""
IMPROVEMENT_MEASURES: tuple[str, ...] = get_args(ImprovementMeasure)

OutputFormat = Literal["text", "json"]
"""The ``--format`` of commands that print a result."""
OUTPUT_FORMATS: tuple[str, ...] = get_args(OutputFormat)

PoseSetMethod = Literal["grid", "sobol", "latin-hypercube", "csv"]
"""How a pose set is generated."""
POSE_SET_METHODS: tuple[str, ...] = get_args(PoseSetMethod)

LengthUnit = Literal["m", "cm", "mm", "in", "ft"]
"""Length units a robot or a report may declare."""
LENGTH_UNITS: tuple[str, ...] = get_args(LengthUnit)
METRES_PER_UNIT: dict[str, float] = {"m": 1.0, "cm": 0.01, "mm": 0.001, "in": 0.0254, "ft": 0.3048}

JointNoiseKind = Literal["none", "normal", "uniform", "quantisation"]
"""Per-cycle joint noise of an ISO 9283 repeatability prediction."""
JOINT_NOISE_KINDS: tuple[str, ...] = get_args(JointNoiseKind)

MeasuredData = Literal["sn", "raw"]
"""What the ANOVA of measured data analyses: the per-run S/N, or the raw responses."""
MEASURED_DATA: tuple[str, ...] = get_args(MeasuredData)

Convention = Literal["standard", "modified", "urdf"]
"""How a robot's links are described: standard or modified (Craig) Denavit-Hartenberg, or a URDF chain."""
CONVENTIONS: tuple[str, ...] = get_args(Convention)

LimitAction = Literal["error", "continue"]
"""What an array search that hit its limit does: raise, or move on to larger arrays."""
LIMIT_ACTIONS: tuple[str, ...] = get_args(LimitAction)

DEFAULT_SEARCH_LIMIT = 25_000

_Choice = TypeVar("_Choice", bound=str)


def checked_choice(kind: str, value: _Choice, choices: tuple[str, ...]) -> _Choice:
    """``value`` when it is one of ``choices``; otherwise ``UnknownNameError`` naming ``kind`` and the choices.

    Parameters
    ----------
    kind : str
        What the value is, for the message (``"aggregate"``, ``"distribution"``, ...).
    value : str
        The value given.
    choices : tuple of str
        The valid values, e.g. ``POSE_AGGREGATES``.
    """
    if not isinstance(value, str) or value not in choices:
        raise UnknownNameError(f"unknown {kind} {value!r}; valid: {', '.join(choices)}")
    return value


SignificanceMethod = Literal["f_test", "lenth", "none"]
"""How an ANOVA judges which terms are significant: the F test against the error mean square, Lenth's pseudo
standard error of the effects (no usable error: a saturated design or an error that is zero to rounding), or not at
all (no usable error and Lenth's method does not apply)."""
SIGNIFICANCE_METHODS: tuple[str, ...] = get_args(SignificanceMethod)
