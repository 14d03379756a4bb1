"""The first-order mean-square model that allocation optimises, and the accuracy target.

With independent, zero-mean deviations the first-order (Jacobian) propagation of ``robotol.evaluate.analytic_estimate``
gives, at each pose p, a mean square error that is a quadratic form in the tolerances with no cross terms::

    E[y_p^2] = sum_i coefficients[p, i] * t_i^2

``coefficients[p, i] = m * |J_p[:, i]|^2`` where ``J_p`` is the parameter Jacobian of the response at pose p (for
orientation: of the roll-pitch-yaw angles, converted to degrees) and ``m = E[delta^2] / t^2`` the unit-free second
moment of the deviation distribution (``1 / k^2`` for a normal with ``sigma = t / k``, ``1 / 3`` for a uniform on
+-t, ...). The coefficients are computed once; a whole grid of tolerance sets is then one matrix product.

Aggregates over poses: ``"worst"`` is the largest mean square over poses (every pose must meet the target);
``"pooled"`` is the mean square pooled over poses, ``mean_p E[y_p^2]`` (the RMS error over all the poses: the
study's ``[analysis] aggregate = "pooled"``, not its ``"mean"`` of the per-pose S/N).
S/N values are smaller-the-better, ``-10 log10(mean square)`` dB of the error in ``unit``.

Public names: ``MeanSquareModel``, ``Target``; ``AGGREGATES``, ``RESPONSES``, ``TARGET_KINDS`` (from
``robotol.options``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from robotol.errors import RobotolError
from robotol.evaluate.aggregate import aggregate_mean_square
from robotol.evaluate.sn import sn_from_mean_square
from robotol.options import RESPONSES as RESPONSES
from robotol.options import TARGET_AGGREGATES as AGGREGATES
from robotol.options import TARGET_KINDS as TARGET_KINDS
from robotol.options import TargetAggregate, TargetKind, checked_choice


@dataclass(frozen=True)
class MeanSquareModel:
    """Mean square error per pose as a quadratic form in the tolerances.

    Attributes
    ----------
    parameters : tuple of str
        The F toleranced parameters, in column order.
    coefficients : np.ndarray (P, F)
        ``E[y_p^2] = coefficients[p] @ t**2`` with ``t`` in API units (radians / length unit); finite, >= 0.
    response : {"position", "orientation"}
    unit : str
        Unit of the error ``y`` (the robot's length unit, or ``"deg"``).
    """

    parameters: tuple[str, ...]
    coefficients: np.ndarray
    response: str
    unit: str

    def __post_init__(self) -> None:
        checked_choice("response", self.response, RESPONSES)
        coefficients = np.array(self.coefficients, dtype=float)
        if coefficients.ndim != 2 or coefficients.shape[1] != len(self.parameters) or coefficients.shape[0] < 1:
            raise RobotolError(
                f"mean-square coefficients must have shape (poses, {len(self.parameters)}); got {coefficients.shape}"
            )
        if not np.all(np.isfinite(coefficients)) or np.any(coefficients < 0.0):
            raise RobotolError("mean-square coefficients must be finite and >= 0")
        coefficients.setflags(write=False)
        object.__setattr__(self, "parameters", tuple(self.parameters))
        object.__setattr__(self, "coefficients", coefficients)

    @property
    def poses(self) -> int:
        """Number of poses P."""
        return int(self.coefficients.shape[0])

    def mean_square(self, tolerances: np.ndarray) -> np.ndarray:
        """Mean square error per pose, shape (..., P), of tolerance sets ``tolerances`` (..., F), API units."""
        values = np.asarray(tolerances, dtype=float)
        return (values * values) @ self.coefficients.T

    def rows(self, aggregate: str) -> np.ndarray:
        """The constraint rows (R, F): one per pose for ``"worst"``, their mean (1 row) for ``"pooled"``."""
        if checked_choice("aggregate", aggregate, AGGREGATES) == "worst":
            return self.coefficients
        return self.coefficients.mean(axis=0, keepdims=True)

    def aggregate_mean_square(self, tolerances: np.ndarray, aggregate: TargetAggregate) -> np.ndarray:
        """Aggregate mean square (...) over poses: the largest (``"worst"``) or the pooled mean (``"pooled"``)."""
        return aggregate_mean_square(self.mean_square(tolerances), aggregate)


@dataclass(frozen=True)
class Target:
    """An accuracy goal on the aggregate over poses.

    Attributes
    ----------
    kind : {"min_sn_db", "max_rms_error"}
        An S/N floor in dB, or an RMS error ceiling in the response unit.
    value : float
        The floor (dB, finite) or the ceiling (> 0, finite).
    aggregate : {"worst", "pooled"}
        Every pose must meet it (``"worst"``), or the mean square pooled over the poses (``"pooled"``).
    """

    kind: TargetKind
    value: float
    aggregate: TargetAggregate = "worst"

    def __post_init__(self) -> None:
        checked_choice("target", self.kind, TARGET_KINDS)
        checked_choice("aggregate", self.aggregate, AGGREGATES)
        value = float(self.value)
        if not math.isfinite(value) or (self.kind == "max_rms_error" and value <= 0.0):
            raise RobotolError(
                f"target {self.kind} = {self.value!r} must be finite"
                + (" and > 0" if self.kind == "max_rms_error" else "")
            )
        object.__setattr__(self, "value", value)

    @property
    def max_mean_square(self) -> float:
        """The largest acceptable aggregate mean square."""
        if self.kind == "max_rms_error":
            return self.value * self.value
        return 10.0 ** (-self.value / 10.0)

    @property
    def sn_db(self) -> float:
        """The target as an S/N floor, dB."""
        return float(sn_from_mean_square(self.max_mean_square))

    @property
    def rms_error(self) -> float:
        """The target as an RMS error ceiling, response unit."""
        return math.sqrt(self.max_mean_square)
