"""The analytic estimator: first-order propagation of the deviations through the parameter Jacobian.

To first order the error vector is ``e = J delta`` (J: 3 x F, the Jacobian columns of the toleranced
parameters; delta: the deviations, covariance Sigma), so ``E[y^2] = E[|e|^2] = trace(J Sigma J^T)`` --
``sum_f var_f |J_f|^2`` plus, when the deviations are correlated, the cross terms ``2 cov_fg J_f . J_g``.
``Sigma = D R D`` with ``D = diag(sqrt(second_moment * t^2))`` and R the correlation matrix (identity by default).

The Jacobian per response: position, ``parameter_jacobian(...).position`` (length unit); the paper's RPY
orientation error, ``.rpy`` converted to degrees; the geodesic angle, ``.rotation`` (the small rotation vector,
whose norm is the angle) in degrees. Cost: one parameter-Jacobian evaluation per pose, for all cases at once
(``evaluations`` = P, ``evaluation_kind`` = "parameter jacobian").

Public names
------------
``analytic_estimate(robot, cases, poses, *, distribution="normal", k=1.0, correlation=None,
response="position", orientation_metric="rpy", memory_bytes=...) -> AnalyticEstimate``;
``deviation_variances(tolerances, distribution, k) -> ndarray (cases, F)``;
``deviation_covariances(variances, correlation) -> ndarray (cases, F, F)``; ``check_correlation(correlation, F)``;
``response_jacobian(robot, poses, response, metric) -> ndarray (P, 3, N)``.
"""

from __future__ import annotations

import numpy as np

from robotol.design.factors import ToleranceCases, parameter_flat_indices
from robotol.design.inner import InnerDesign
from robotol.errors import RobotolError
from robotol.evaluate.batch import pose_range
from robotol.evaluate.budget import DEFAULT_MEMORY_BYTES, rows_within
from robotol.evaluate.distributions import check_distribution, second_moment
from robotol.evaluate.poses import NominalPoses
from robotol.evaluate.responses import check_response, response_unit
from robotol.evaluate.results import AnalyticEstimate
from robotol.evaluate.sn import sn_from_mean_square
from robotol.kinematics import parameter_jacobian


def deviation_variances(tolerances: np.ndarray, distribution: str, k: float) -> np.ndarray:
    """Second moments of the deviations, ``second_moment(distribution, k) * t^2``, same shape as ``tolerances``."""
    return second_moment(distribution, k) * np.square(np.asarray(tolerances, dtype=float))


def deviation_covariances(variances: np.ndarray, correlation: np.ndarray) -> np.ndarray:
    """Covariance matrices (cases, F, F) ``D R D`` of the deviations, D = diag(sqrt(variances (cases, F)))."""
    deviation = np.sqrt(variances)
    return deviation[:, :, np.newaxis] * correlation[np.newaxis] * deviation[:, np.newaxis, :]


def check_correlation(correlation: np.ndarray | None, factors: int) -> np.ndarray:
    """The correlation matrix (F, F) of the deviations, validated; the identity when ``None``."""
    if correlation is None:
        return np.eye(factors)
    matrix = np.array(correlation, dtype=float)
    if matrix.shape != (factors, factors):
        raise RobotolError(f"correlation must have shape ({factors}, {factors}); got {matrix.shape}")
    if not np.allclose(matrix, matrix.T) or not np.allclose(np.diag(matrix), 1.0):
        raise RobotolError("correlation must be symmetric with a unit diagonal")
    if np.min(np.linalg.eigvalsh(matrix)) < -1e-12:
        raise RobotolError("correlation must be positive semi-definite")
    return matrix


def response_jacobian(robot, poses: NominalPoses, response: str, metric: str | None) -> np.ndarray:
    """d(response error vector)/d(parameters) at each pose, (P, 3, N), columns in ``parameter_names()`` order.

    Position: the position Jacobian (length unit per parameter unit); orientation: the roll-pitch-yaw angles'
    (``metric`` "rpy") or the small rotation vector's ("geodesic"), in degrees. ``response`` and ``metric`` as
    returned by :func:`robotol.evaluate.responses.check_response`.
    """
    jacobian = parameter_jacobian(robot, poses.joints)
    if response == "position":
        return np.asarray(jacobian.position)
    if metric == "rpy":
        return np.degrees(np.asarray(jacobian.rpy))
    return np.degrees(np.asarray(jacobian.rotation))


def analytic_estimate(
    robot,
    cases: InnerDesign | ToleranceCases,
    poses: NominalPoses,
    *,
    distribution: str = "normal",
    k: float = 1.0,
    correlation: np.ndarray | None = None,
    response: str = "position",
    orientation_metric: str = "rpy",
    memory_bytes: int = DEFAULT_MEMORY_BYTES,
) -> AnalyticEstimate:
    """Per-case, per-pose S/N from first-order propagation.

    Parameters
    ----------
    robot : Robot
    cases : InnerDesign or ToleranceCases
        Tolerance cases (cases, F), internal units.
    poses : NominalPoses
    distribution : {"normal", "uniform", "truncated-normal"}
        Sets the second moment of each deviation: (t/k)^2, t^2/3, or the truncated normal's variance.
    k : float
    correlation : ndarray (F, F), optional
        Correlation matrix of the deviations (default: independent).
    response, orientation_metric
        As in :func:`robotol.evaluate.responses.response_errors`.
    memory_bytes : int
        Working-memory budget: the poses are taken in runs that fit it (:mod:`robotol.evaluate.budget`).

    Returns
    -------
    AnalyticEstimate
        ``evaluations`` = P parameter-Jacobian evaluations.
    """
    response, metric = check_response(response, orientation_metric)
    distribution, k = check_distribution(distribution, k)
    tolerances = np.asarray(cases.tolerances)
    factors = tolerances.shape[1]
    matrix = check_correlation(correlation, factors)
    indices = parameter_flat_indices(robot, cases.parameters)
    variances = deviation_variances(tolerances, distribution, k)
    covariance = deviation_covariances(variances, matrix)
    mean_square = np.empty((tolerances.shape[0], poses.count))
    # Per pose: the full Jacobian (3 x N), its toleranced columns' Gram matrix (F x F) and the cases' values.
    pose_bytes = 8 * (2 * 3 * robot.parameter_count + 2 * factors * factors + tolerances.shape[0])
    step = rows_within(memory_bytes, pose_bytes)
    for start in range(0, poses.count, step):
        part = pose_range(poses, start, min(start + step, poses.count))
        jacobian = response_jacobian(robot, part, response, metric)[..., indices]  # (P, 3, F)
        gram = np.einsum("pif,pig->pfg", jacobian, jacobian)  # J^T J per pose
        mean_square[:, start : start + part.count] = np.einsum("pfg,cfg->cp", gram, covariance)
    return AnalyticEstimate(
        method="analytic",
        response=response,
        orientation_metric=metric,
        unit=response_unit(robot, response),
        parameters=tuple(cases.parameters),
        tolerances=tolerances,
        pose_names=poses.names,
        mean_square=mean_square,
        sn=sn_from_mean_square(mean_square),
        evaluations=poses.count,
        evaluation_kind="parameter jacobian",
        distribution=distribution,
        k=k,
        variances=variances,
        correlation=matrix,
    )
