"""The coefficients of the first-order mean-square model, from the parameter Jacobian at each pose.

For independent zero-mean deviations ``delta_i = m_i t_i`` (``m_i`` a unit-free multiplier with
``E[m_i^2] = second_moment(distribution, k)``), the first-order error is ``J_p delta`` and

    E[|J_p delta|^2] = sum_i second_moment * |J_p[:, i]|^2 * t_i^2

(the cross terms vanish because the deviations are independent with zero mean). A column below 1e-12 of the
largest at its pose is round-off and taken for zero. ``J_p`` is the position Jacobian
(length unit per parameter unit), or for orientation the Jacobian of the roll-pitch-yaw angles (``"rpy"``) or of
the small rotation vector (``"geodesic"``: the rotation angle is its norm), converted to degrees. This is the
quantity the analytic estimator computes; here it is kept as coefficients so that a whole grid of tolerance
sets costs one matrix product.

Public names: ``mean_square_model``.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from robotol.design.factors import parameter_flat_indices
from robotol.errors import KinematicsError
from robotol.evaluate.analytic import response_jacobian
from robotol.evaluate.distributions import second_moment
from robotol.evaluate.poses import NominalPoses
from robotol.evaluate.responses import check_response, response_unit
from robotol.optimize.model import MeanSquareModel

_ROUND_OFF = 1e-12  # relative size of a Jacobian column that is taken for zero


def mean_square_model(
    robot,
    poses: NominalPoses,
    parameters: Sequence[str],
    *,
    response: str = "position",
    orientation_metric: str = "rpy",
    distribution: str = "normal",
    k: float = 1.0,
) -> MeanSquareModel:
    """The quadratic first-order model ``E[y_p^2] = coefficients[p] @ t**2`` of the F ``parameters``.

    Parameters
    ----------
    robot : Robot
    poses : NominalPoses
        P nominal poses.
    parameters : sequence of str
        Toleranced parameters (``theta1``, ``a2``, ...).
    response : {"position", "orientation"}
    orientation_metric : {"rpy", "geodesic"}
    distribution : {"normal", "uniform", "truncated-normal"}
        The deviations' distribution, with ``sigma = t / k`` for the normal forms.
    k : float

    Raises
    ------
    KinematicsError
        When the roll-pitch-yaw angles are singular (pitch +-90 deg) at a pose.
    """
    response, metric = check_response(response, orientation_metric)
    names = tuple(parameters)
    columns = parameter_flat_indices(robot, names)
    rows = response_jacobian(robot, poses, response, metric)[..., columns].reshape(poses.count, 3, len(names))
    singular = ~np.all(np.isfinite(rows), axis=(1, 2))
    if response == "orientation" and metric == "rpy":
        # cos(pitch) of R = Rz(phi) Ry(Gamma) Rx(psi); at +-90 deg pitch the angle rates are undefined (they come
        # out huge rather than infinite in floating point, so test the pose, not the Jacobian).
        rotation = np.asarray(poses.rotation)
        singular |= np.hypot(rotation[:, 0, 0], rotation[:, 1, 0]) < 1e-9
    if np.any(singular):
        bad = int(np.flatnonzero(singular)[0])
        raise KinematicsError(
            f"pose {poses.names[bad]!r}: the roll-pitch-yaw angles are singular there (pitch at +-90 deg); "
            "use the geodesic orientation metric"
        )
    squares = np.sum(rows * rows, axis=1)
    # A parameter that cannot move the response (the Rhino's theta5 for the tool point on its axis) leaves a
    # round-off column of 1e-16 relative size; call it zero, so that its tolerance can be widened without limit.
    squares[squares <= _ROUND_OFF**2 * squares.max(axis=1, keepdims=True)] = 0.0
    coefficients = second_moment(distribution, k) * squares
    return MeanSquareModel(
        parameters=names, coefficients=coefficients, response=response, unit=response_unit(robot, response)
    )
