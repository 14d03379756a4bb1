"""The ``[optimize]`` section of a study file: cost models, the accuracy target, and how to search.

Example (tolerances in user units: degrees for angles, the robot's length unit for lengths)::

    [optimize]
    response = "position"          # "position" | "orientation"
    aggregate = "worst"            # "worst" (every pose meets the target) | "mean" (the mean square over poses)
    method = "auto"                # "auto" | "exhaustive" | "continuous"
    target = { min_sn_db = 22.0 }  # or { max_rms_error = 0.08, unit = "cm" } ("deg" for orientation)

    [optimize.costs.theta1]        # one table per factor of the study, keyed by parameter name
    model = "reciprocal"           # cost = a + b / t
    a = 1.0
    b = 0.5
    grades = [0.05, 0.1, 0.2, 0.3] # optional: discrete tolerances (default: the factor's candidate tolerances,
                                   # except that "auto" searches bounds without grades continuously)
    bounds = [0.01, 0.5]           # optional: continuous range (default: the range of the grades)

    [optimize.costs.theta2]
    model = "exponential"          # cost = a + b exp(-c t)
    a = 1.0
    b = 4.0
    c = 10.0

    [optimize.costs.a1]
    model = "table"                # discrete grades with their costs
    tolerances = [0.01, 0.02, 0.05]
    costs = [9.0, 4.0, 1.0]

    [optimize.montecarlo]          # confirmation of the optimum (distribution: the study's first-order one)
    samples = 100000
    seed = 1

    [optimize.sobol]               # variance-based sensitivity cross-check at the optimum
    samples = 4096                 # base sample count n (a power of two); cost (d + 2) n evaluations
    seed = 2

No user string is ever evaluated: a cost model is one of three named forms with numeric coefficients.
Checks against the rest of the study (every factor has exactly one cost, the unit of ``max_rms_error``) need the
robot and the factors and happen in ``to_factor_costs`` and the optimisation problem built from it.

The problem the section poses is built, and solved, by :mod:`robotol.study.optimization`.

Public names: ``OptimizeSection``, ``TargetSection``, ``ReciprocalCostEntry``, ``ExponentialCostEntry``,
``TableCostEntry``, ``CostEntry``, ``ConfirmationSection``, ``SobolSection``.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Annotated, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from robotol.errors import StudyFileError
from robotol.optimize.costs import ExponentialCost, FactorCost, GradeTable, ReciprocalCost
from robotol.options import AllocationMethod, Response, TargetAggregate, YieldReading

if TYPE_CHECKING:
    from robotol.design.factors import ToleranceFactor

# strict like the rest of the schema: no silent conversion of "1" or true to a number; lists arrive as tuples.
_STRICT = ConfigDict(extra="forbid", frozen=True, strict=True)

FiniteFloat = Annotated[float, Field(allow_inf_nan=False)]
PositiveFloat = Annotated[float, Field(gt=0.0, allow_inf_nan=False)]
NonNegativeFloat = Annotated[float, Field(ge=0.0, allow_inf_nan=False)]

MAX_COST_COEFFICIENT = 1e100
"""Largest cost coefficient ``a``, ``b`` or ``c`` (per user unit): far beyond any price or rate, and small enough
that the costs, their sum and the solver's gradients (``b c t exp(-c t)``, after the conversion of degrees to
radians) stay finite floats."""
CostCoefficient = Annotated[float, Field(gt=0.0, le=MAX_COST_COEFFICIENT, allow_inf_nan=False)]
FixedCost = Annotated[float, Field(ge=0.0, le=MAX_COST_COEFFICIENT, allow_inf_nan=False)]

MAX_ABS_SN_DB = 300.0
"""Largest magnitude of a target S/N, dB: 10^(-S/N/10) overflows a float beyond about 3000 dB, and 300 dB (an RMS
error of 1e-15 length units) is already far beyond any machining."""
MAX_ANGLE_TOLERANCE_DEG = 180.0
"""Largest tolerance of an angle, degrees: beyond half a turn a deviation no longer means anything."""
MAX_LENGTH_TOLERANCE = 1e100
"""Largest tolerance of a length: far beyond any arm, and small enough that its square and the continuous
optimiser's exp(2 log t) stay finite."""


def _check_increasing(name: str, values: Sequence[float] | None) -> None:
    if values is None:
        return
    if len(values) == 0:
        raise ValueError(f"{name} is empty; give at least one tolerance")
    if any(later <= earlier for earlier, later in itertools.pairwise(values)):
        raise ValueError(f"{name} = {list(values)} must be strictly increasing")


def _check_bounds(bounds: tuple[float, float] | None) -> None:
    if bounds is not None and not bounds[0] < bounds[1]:
        raise ValueError(f"bounds = {list(bounds)} must satisfy lower < upper")


class _ContinuousEntry(BaseModel):
    model_config = _STRICT

    grades: tuple[PositiveFloat, ...] | None = Field(
        default=None, description="discrete tolerances for exhaustive search (user units); default: the factor's"
    )
    bounds: tuple[PositiveFloat, PositiveFloat] | None = Field(
        default=None, description="[lower, upper] tolerance for continuous search (user units)"
    )

    @model_validator(mode="after")
    def _check_grades_and_bounds(self):
        _check_increasing("grades", self.grades)
        _check_bounds(self.bounds)
        return self


class ReciprocalCostEntry(_ContinuousEntry):
    """``cost = a + b / t`` with ``t`` in user units."""

    model: Literal["reciprocal"]
    a: FixedCost = 0.0
    b: CostCoefficient

    def cost_model(self, api_per_user: float) -> ReciprocalCost:
        """The model for tolerances in API units."""
        return ReciprocalCost(a=self.a, b=self.b).with_unit_scale(api_per_user)


class ExponentialCostEntry(_ContinuousEntry):
    """``cost = a + b exp(-c t)`` with ``t`` in user units."""

    model: Literal["exponential"]
    a: FixedCost = 0.0
    b: CostCoefficient
    c: CostCoefficient

    def cost_model(self, api_per_user: float) -> ExponentialCost:
        """The model for tolerances in API units."""
        return ExponentialCost(a=self.a, b=self.b, c=self.c).with_unit_scale(api_per_user)


class TableCostEntry(BaseModel):
    """Discrete grades: ``tolerances`` (user units, strictly increasing) and their ``costs`` (non-increasing)."""

    model_config = _STRICT

    model: Literal["table"]
    tolerances: tuple[PositiveFloat, ...]
    costs: tuple[FixedCost, ...]

    @model_validator(mode="after")
    def _check_table(self):
        _check_increasing("tolerances", self.tolerances)
        if len(self.costs) != len(self.tolerances):
            raise ValueError(
                f"{len(self.tolerances)} tolerances but {len(self.costs)} costs; give one cost per tolerance"
            )
        if any(later > earlier for earlier, later in itertools.pairwise(self.costs)):
            raise ValueError(f"costs = {list(self.costs)} must not increase as the tolerance loosens")
        return self

    def cost_model(self, api_per_user: float) -> GradeTable:
        """The table with its tolerances in API units."""
        table = GradeTable(tolerances=np.asarray(self.tolerances), costs=np.asarray(self.costs))
        return table.with_unit_scale(api_per_user)


CostEntry = Annotated[ReciprocalCostEntry | ExponentialCostEntry | TableCostEntry, Field(discriminator="model")]


class TargetSection(BaseModel):
    """The accuracy goal: exactly one of ``min_sn_db``, ``max_rms_error`` (with its ``unit``) or ``min_yield``.

    ``min_yield`` (in (0, 1)) is against the study's ``[spec]`` limit on the optimised response, first order per
    pose (:mod:`robotol.optimize.yield_target`); ``at`` says how: ``"worst-pose"`` (every spec pose on its own,
    the default) or ``"every-pose"`` (all spec poses at once, a Bonferroni lower bound).
    """

    model_config = _STRICT

    min_sn_db: Annotated[float, Field(ge=-MAX_ABS_SN_DB, le=MAX_ABS_SN_DB, allow_inf_nan=False)] | None = Field(
        default=None, description="smallest acceptable S/N, dB"
    )
    max_rms_error: PositiveFloat | None = Field(default=None, description="largest acceptable RMS error, in `unit`")
    unit: str | None = Field(
        default=None, description="unit of max_rms_error: the robot's length unit (position) or 'deg' (orientation)"
    )
    min_yield: Annotated[float, Field(gt=0.0, lt=1.0, allow_inf_nan=False)] | None = Field(
        default=None, description="smallest acceptable fraction of robots within the [spec] limit"
    )
    at: YieldReading | None = Field(
        default=None, description="min_yield at each spec pose on its own, or at all of them at once"
    )

    @model_validator(mode="after")
    def _exactly_one(self):
        given = [value is not None for value in (self.min_sn_db, self.max_rms_error, self.min_yield)]
        if sum(given) != 1:
            raise ValueError("give exactly one of min_sn_db (dB), max_rms_error (with unit) or min_yield")
        if self.at is not None and self.min_yield is None:
            raise ValueError("at applies to min_yield only")
        if self.min_yield is not None and self.unit is not None:
            raise ValueError("unit applies to max_rms_error only; min_yield is against the [spec] limit")
        if self.max_rms_error is not None and not self.unit:
            raise ValueError("max_rms_error needs its unit (the robot's length unit, or 'deg' for orientation)")
        if self.min_sn_db is not None and self.unit is not None:
            raise ValueError("unit applies to max_rms_error only; min_sn_db is in dB")
        return self

    @property
    def max_mean_square(self) -> float:
        """The target as the largest acceptable mean square error (response unit squared); NaN for min_yield."""
        if self.min_yield is not None:
            return math.nan
        if self.max_rms_error is not None:
            return self.max_rms_error**2
        assert self.min_sn_db is not None, "the validator requires exactly one target"
        return 10.0 ** (-self.min_sn_db / 10.0)


class ConfirmationSection(BaseModel):
    """Monte Carlo confirmation of the optimum."""

    model_config = _STRICT

    samples: int = Field(default=100_000, ge=100, le=100_000_000, description="samples per pose")
    seed: int = Field(default=0, ge=0, description="seed of the random generator")


class SobolSection(BaseModel):
    """Sobol indices of the pose error at the optimum (scipy.stats.sobol_indices)."""

    model_config = _STRICT

    enabled: bool = True
    samples: int = Field(default=4096, ge=64, le=1_048_576, description="base sample count, a power of two")
    seed: int = Field(default=0, ge=0)

    @field_validator("samples")
    @classmethod
    def _power_of_two(cls, value: int) -> int:
        if value & (value - 1):
            raise ValueError(f"samples = {value} must be a power of two (e.g. 1024, 4096, 16384)")
        return value


class OptimizeSection(BaseModel):
    """The ``[optimize]`` section of a study file."""

    model_config = _STRICT

    response: Response = "position"
    aggregate: TargetAggregate = "worst"
    method: AllocationMethod = "auto"
    target: TargetSection
    costs: dict[str, CostEntry] = Field(min_length=1, description="one cost model per factor, by parameter name")
    max_combinations: int = Field(
        default=100_000, ge=1, le=10_000_000, description="largest grid that 'auto' searches exhaustively"
    )
    starts: int = Field(default=8, ge=1, le=200, description="starting points of the continuous optimiser")
    pareto_points: int = Field(default=25, ge=2, le=500, description="targets swept for a continuous Pareto front")
    montecarlo: ConfirmationSection = Field(default_factory=ConfirmationSection)
    sobol: SobolSection = Field(default_factory=SobolSection)

    @field_validator("aggregate", mode="before")
    @classmethod
    def _renamed_aggregate(cls, value):
        # Earlier files said "mean" for the pooled mean square, which the study's [analysis] calls "pooled" (its
        # "mean" is the mean of the per-pose S/N): refuse the old name rather than guess which was meant.
        if value == "mean":
            raise ValueError(
                'got "mean"; the mean square pooled over the poses is called "pooled" (as in [analysis] aggregate); '
                'valid: "worst", "pooled"'
            )
        return value

    @model_validator(mode="after")
    def _check_units_of_target(self):
        unit = self.target.unit
        if unit is not None and self.response == "orientation" and unit != "deg":
            raise ValueError(f"target unit {unit!r}: an orientation error is in 'deg'")
        return self

    def factor_costs(self, factors: Sequence[ToleranceFactor], *, origin: str = "[optimize]") -> tuple[FactorCost, ...]:
        """:meth:`to_factor_costs` for the study's factors: angles in degrees, their candidates as default grades."""
        return self.to_factor_costs(
            [factor.parameter for factor in factors],
            {factor.parameter: (math.pi / 180.0 if factor.is_angle else 1.0) for factor in factors},
            {factor.parameter: factor.user_tolerances for factor in factors},
            origin=origin,
        )

    def to_factor_costs(
        self,
        factor_names: Sequence[str],
        api_per_user: Mapping[str, float],
        candidate_tolerances: Mapping[str, Sequence[float]],
        *,
        origin: str = "[optimize]",
    ) -> tuple[FactorCost, ...]:
        """Build the cost model of every factor, in API units, in the order of ``factor_names``.

        Parameters
        ----------
        factor_names : sequence of str
            The study's factors (parameter names); each must have exactly one cost entry.
        api_per_user : mapping name -> float
            API units per user unit of each factor (pi / 180 for an angle in degrees, 1 for a length).
        candidate_tolerances : mapping name -> sequence of float
            The factor's candidate tolerances in user units: the default grades of a continuous model.
        origin : str
            Named in error messages (the study file).
        """
        missing = [name for name in factor_names if name not in self.costs]
        unknown = [name for name in self.costs if name not in factor_names]
        if unknown:
            raise StudyFileError(
                f"{origin}: optimize.costs.{unknown[0]} is not a factor of the study; "
                f"factors: {', '.join(factor_names)}"
            )
        if missing:
            raise StudyFileError(
                f"{origin}: optimize.costs has no cost model for factor {missing[0]}; "
                f"every factor needs one ({', '.join(factor_names)})"
            )
        # With method "auto", a factor given bounds and no grades is searched continuously within its bounds; its
        # candidate tolerances become grades only when a grade table elsewhere rules a continuous search out.
        continuous_possible = not any(isinstance(self.costs[name], TableCostEntry) for name in factor_names)
        result = []
        for name in factor_names:
            entry = self.costs[name]
            scale = float(api_per_user[name])
            if not (math.isfinite(scale) and scale > 0.0):
                raise StudyFileError(f"{origin}: unit scale {scale!r} of {name} must be finite and > 0")
            _check_tolerance_range(origin, name, entry, is_angle=scale != 1.0)
            model = entry.cost_model(scale)
            if isinstance(entry, TableCostEntry):
                result.append(FactorCost(name=name, model=model))
                continue
            if entry.grades is not None:
                grades_user = list(entry.grades)
            elif self.method == "auto" and entry.bounds is not None and continuous_possible:
                grades_user = []
            else:
                grades_user = sorted(set(candidate_tolerances[name]))
            grades = [value * scale for value in grades_user]
            if entry.bounds is not None:
                bounds = (entry.bounds[0] * scale, entry.bounds[1] * scale)
            elif len(grades) >= 2:
                bounds = (min(grades), max(grades))
            else:
                bounds = None
            try:
                result.append(FactorCost(name=name, model=model, grades=np.asarray(grades, dtype=float), bounds=bounds))
            except ValueError as error:
                raise StudyFileError(f"{origin}: optimize.costs.{name}: {error}") from error
        return tuple(result)


def _check_tolerance_range(origin: str, name: str, entry, *, is_angle: bool) -> None:
    """Refuse grades, bounds or table tolerances beyond the largest meaningful (and computable) tolerance."""
    limit, unit = (MAX_ANGLE_TOLERANCE_DEG, " deg") if is_angle else (MAX_LENGTH_TOLERANCE, "")
    for key in ("grades", "bounds", "tolerances"):
        values = getattr(entry, key, None)
        if values and max(values) > limit:
            raise StudyFileError(
                f"{origin}: optimize.costs.{name}.{key}: {max(values):g}{unit} is too large; "
                f"a tolerance of {name} must be at most {limit:g}{unit}"
            )
