"""Cost models of one tolerance: what it costs to hold a kinematic parameter within +-t.

Three models, each a frozen dataclass with a vectorised ``cost(t)``; tolerances are in the Python API's units
(radians for angles, the robot's length unit for lengths):

- ``ReciprocalCost``: ``a + b / t`` (``a >= 0``, ``b > 0``), the classical tolerance-cost curve;
- ``ExponentialCost``: ``a + b exp(-c t)`` (``a >= 0``, ``b > 0``, ``c > 0``);
- ``GradeTable``: discrete grades, strictly increasing tolerances with non-increasing costs (a looser grade never
  costs more than a tighter one; one that did would be a typing error in the study, never a choice).

Every model is decreasing in ``t`` (tightening never saves money). ``FactorCost`` binds a model to one factor, with
the discrete tolerances it may take (``grades``) and the interval a continuous optimiser may search (``bounds``).
``with_unit_scale`` converts a model stated in user units (degrees) into API units (radians).

Public names: ``CostModel``, ``ReciprocalCost``, ``ExponentialCost``, ``GradeTable``, ``FactorCost``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Union

import numpy as np

from robotol.errors import RobotolError


def _finite(name: str, value: float, *, positive: bool = False, non_negative: bool = False) -> float:
    number = float(value)
    if not math.isfinite(number):
        raise RobotolError(f"cost model: {name} = {value!r} is not a finite number")
    if positive and number <= 0.0:
        raise RobotolError(f"cost model: {name} = {value!r} must be > 0")
    if non_negative and number < 0.0:
        raise RobotolError(f"cost model: {name} = {value!r} must be >= 0")
    return number


def _tolerance_array(name: str, values, *, allow_empty: bool = False) -> np.ndarray:
    array = np.array(values, dtype=float).reshape(-1)
    if array.size == 0 and not allow_empty:
        raise RobotolError(f"cost model: {name} is empty; give at least one tolerance")
    if not np.all(np.isfinite(array)) or np.any(array <= 0.0):
        raise RobotolError(f"cost model: {name} = {array.tolist()} must be finite and > 0")
    if np.any(np.diff(array) <= 0.0):
        raise RobotolError(f"cost model: {name} = {array.tolist()} must be strictly increasing")
    array.setflags(write=False)
    return array


def _positive_tolerances(tolerance) -> np.ndarray:
    values = np.asarray(tolerance, dtype=float)
    if np.any(~np.isfinite(values)) or np.any(values <= 0.0):
        raise RobotolError("cost model: tolerances must be finite and > 0")
    return values


@dataclass(frozen=True)
class ReciprocalCost:
    """Cost ``a + b / t``.

    Attributes
    ----------
    a : float
        Fixed cost (>= 0).
    b : float
        Scale of the reciprocal term (> 0), in cost x tolerance unit.
    """

    a: float
    b: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "a", _finite("a", self.a, non_negative=True))
        object.__setattr__(self, "b", _finite("b", self.b, positive=True))

    @property
    def kind(self) -> str:
        """The model's name in study files: ``"reciprocal"``."""
        return "reciprocal"

    @property
    def continuous(self) -> bool:
        """True: the model is defined for every positive tolerance."""
        return True

    def cost(self, tolerance: np.ndarray | float) -> np.ndarray:
        """Cost at ``tolerance`` (any shape, > 0); same shape."""
        return self.a + self.b / _positive_tolerances(tolerance)

    def log_derivative(self, tolerance: np.ndarray | float) -> np.ndarray:
        """Derivative of the cost with respect to ``log t`` (for optimisers on log-tolerances)."""
        return -self.b / _positive_tolerances(tolerance)

    def with_unit_scale(self, api_per_user: float) -> ReciprocalCost:
        """The same curve for tolerances in API units, when this one is stated for ``t_user = t_api / scale``."""
        return ReciprocalCost(a=self.a, b=self.b * float(api_per_user))


@dataclass(frozen=True)
class ExponentialCost:
    """Cost ``a + b exp(-c t)``.

    Attributes
    ----------
    a : float
        Fixed cost (>= 0), the limit for a very loose tolerance.
    b : float
        Amplitude (> 0).
    c : float
        Rate (> 0), per tolerance unit.
    """

    a: float
    b: float
    c: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "a", _finite("a", self.a, non_negative=True))
        object.__setattr__(self, "b", _finite("b", self.b, positive=True))
        object.__setattr__(self, "c", _finite("c", self.c, positive=True))

    @property
    def kind(self) -> str:
        """The model's name in study files: ``"exponential"``."""
        return "exponential"

    @property
    def continuous(self) -> bool:
        """True: the model is defined for every positive tolerance."""
        return True

    def cost(self, tolerance: np.ndarray | float) -> np.ndarray:
        """Cost at ``tolerance`` (any shape, > 0); same shape."""
        return self.a + self.b * np.exp(-self.c * _positive_tolerances(tolerance))

    def log_derivative(self, tolerance: np.ndarray | float) -> np.ndarray:
        """Derivative of the cost with respect to ``log t``."""
        values = _positive_tolerances(tolerance)
        # In logarithms: b * c alone may overflow while b c t exp(-c t) is tiny (inf * 0 would give NaN).
        return -np.exp(math.log(self.b) + math.log(self.c) + np.log(values) - self.c * values)

    def with_unit_scale(self, api_per_user: float) -> ExponentialCost:
        """The same curve for tolerances in API units (``t_user = t_api / scale``)."""
        return ExponentialCost(a=self.a, b=self.b, c=self.c / float(api_per_user))


@dataclass(frozen=True)
class GradeTable:
    """Discrete tolerance grades with their costs.

    Attributes
    ----------
    tolerances : np.ndarray (k,)
        Strictly increasing, finite, > 0 (read-only).
    costs : np.ndarray (k,)
        Finite, >= 0, non-increasing (read-only).
    """

    tolerances: np.ndarray
    costs: np.ndarray

    def __post_init__(self) -> None:
        tolerances = _tolerance_array("tolerances", self.tolerances)
        costs = np.array(self.costs, dtype=float).reshape(-1)
        if costs.shape != tolerances.shape:
            raise RobotolError(
                f"cost model: {tolerances.size} tolerances but {costs.size} costs; give one cost per tolerance"
            )
        if not np.all(np.isfinite(costs)) or np.any(costs < 0.0):
            raise RobotolError(f"cost model: costs = {costs.tolist()} must be finite and >= 0")
        if np.any(np.diff(costs) > 0.0):
            raise RobotolError(
                f"cost model: costs = {costs.tolist()} must not increase as the tolerance loosens "
                f"(tolerances {tolerances.tolist()})"
            )
        costs.setflags(write=False)
        object.__setattr__(self, "tolerances", tolerances)
        object.__setattr__(self, "costs", costs)

    @property
    def kind(self) -> str:
        """The model's name in study files: ``"table"``."""
        return "table"

    @property
    def continuous(self) -> bool:
        """False: only the listed tolerances exist."""
        return False

    def cost(self, tolerance: np.ndarray | float) -> np.ndarray:
        """Cost of listed grades (any shape); a tolerance that is not a grade raises ``RobotolError``."""
        values = np.asarray(tolerance, dtype=float)
        index = np.searchsorted(self.tolerances, values)
        index = np.clip(index, 0, self.tolerances.size - 1)
        matched = np.isclose(self.tolerances[index], values, rtol=1e-12, atol=0.0)
        if not np.all(matched):
            raise RobotolError(
                f"cost model: tolerance {values[~matched].reshape(-1)[0]!r} is not a grade of the table "
                f"{self.tolerances.tolist()}"
            )
        return self.costs[index]

    def with_unit_scale(self, api_per_user: float) -> GradeTable:
        """The same table with its tolerances in API units."""
        return GradeTable(tolerances=self.tolerances * float(api_per_user), costs=self.costs)


CostModel = Union[ReciprocalCost, ExponentialCost, GradeTable]  # noqa: UP007 (a runtime alias, read by users)


@dataclass(frozen=True)
class FactorCost:
    """The cost model of one factor, with the tolerances it may take.

    Attributes
    ----------
    name : str
        The parameter name (``"theta1"``, ``"a2"``, ...).
    model : CostModel
        Cost as a function of the tolerance in API units.
    grades : np.ndarray (k,)
        The discrete tolerances (API units, strictly increasing) an exhaustive search may choose; for a
        ``GradeTable`` these are its tolerances. May be empty for a continuous model searched only continuously.
    bounds : tuple[float, float] | None
        ``(lower, upper)`` in API units, ``0 < lower < upper``, for continuous search; ``None`` for a table.
    """

    name: str
    model: CostModel
    grades: np.ndarray = field(default_factory=lambda: np.empty(0))
    bounds: tuple[float, float] | None = None

    def __post_init__(self) -> None:
        if isinstance(self.model, GradeTable):
            grades = self.model.tolerances
            if self.bounds is not None:
                raise RobotolError(f"cost of {self.name}: a grade table has no continuous bounds")
        else:
            grades = _tolerance_array(f"grades of {self.name}", self.grades, allow_empty=True)
        object.__setattr__(self, "grades", grades)
        if self.bounds is not None:
            lower, upper = (float(value) for value in self.bounds)
            if not (math.isfinite(lower) and math.isfinite(upper) and 0.0 < lower < upper):
                raise RobotolError(
                    f"cost of {self.name}: bounds = {list(self.bounds)} must be finite with 0 < lower < upper"
                )
            object.__setattr__(self, "bounds", (lower, upper))

    @property
    def grade_costs(self) -> np.ndarray:
        """Cost of each grade, shape (k,)."""
        return np.asarray(self.model.cost(self.grades), dtype=float).reshape(-1)
