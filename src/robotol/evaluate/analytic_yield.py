"""The first-order yield at one pose: P(|e| <= limit) for a Gaussian error vector e = J delta.

To first order the error vector at a pose is ``e = J delta`` (J: 3 x F, the response Jacobian of the toleranced
parameters), so with Gaussian deviations of covariance Sigma, e is Gaussian with covariance ``S = J Sigma J^T``
(3 x 3) and ``y^2 = |e|^2 = sum_i lambda_i z_i^2``, a weighted sum of three independent chi-square(1) variables
with weights the eigenvalues lambda_i of S. Its exact distribution is an integral over the directions of the
unit sphere: with e = sqrt(S) z and z = r omega (r^2 chi-square(3), omega uniform on the sphere),

    P(y > limit) = E_omega[ Q3(limit^2 / g(omega)) ],   g(omega) = sum_i lambda_i omega_i^2,

Q3 the chi-square(3) survival function, ``erfc(sqrt(x/2)) + sqrt(2x/pi) exp(-x/2)``. This is the same quantity
Imhof's method computes from the characteristic function. For a fixed azimuth the inner integral over the polar
angle is that of the spectrum (a, b, b), which has a closed form (erfc, exp and Dawson's function D), so one smooth
integral over the azimuth is left, evaluated by a fixed Gauss-Legendre rule (4 panels of 12 nodes whose
breakpoints follow limit / sqrt(lambda_2)) for many poses at once. Against adaptive 2-D quadrature of the sphere
integral it agrees to about 1e-12 over random spectra (tests); the out-of-spec probability is computed directly
(not as 1 - yield), so it keeps its relative accuracy at ppm levels.

Deviations that are not Gaussian (uniform, truncated normal) enter with their covariance only: their first-order
error is then approximately Gaussian (a sum of several deviations), which the docs compare with Monte Carlo.

Public names
------------
``quadratic_form_out_of_spec(covariance, limit) -> ndarray``, ``quadratic_form_yield(covariance, limit)``,
``analytic_yield(robot, cases, poses, limit, *, distribution="normal", k=1.0, correlation=None,
response="position", orientation_metric="rpy") -> AnalyticYield``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import special

from robotol.design.factors import ToleranceCases, parameter_flat_indices
from robotol.design.inner import InnerDesign
from robotol.errors import RobotolError
from robotol.evaluate.analytic import (
    check_correlation,
    deviation_covariances,
    deviation_variances,
    response_jacobian,
)
from robotol.evaluate.distributions import check_distribution
from robotol.evaluate.poses import NominalPoses
from robotol.evaluate.responses import check_response, response_unit

_NODES, _WEIGHTS = np.polynomial.legendre.leggauss(12)


def _panel_rule(breaks: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Gauss-Legendre nodes and weights (..., panels x 12) on consecutive intervals ``breaks`` (..., panels + 1)."""
    low, high = breaks[..., :-1, np.newaxis], breaks[..., 1:, np.newaxis]
    nodes = low + (high - low) * (_NODES + 1.0) / 2.0
    weights = (high - low) * _WEIGHTS / 2.0
    shape = (*breaks.shape[:-1], -1)
    return nodes.reshape(shape), weights.reshape(shape)


def _dawson_ratio(z: np.ndarray) -> np.ndarray:
    """D(z) / z, D the Dawson function: 1 at z = 0, 0 at z = inf."""
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = special.dawsn(z) / z
    return np.where(z < 1e-6, 1.0 - 2.0 * z * z / 3.0, np.where(np.isinf(z), 0.0, ratio))


def quadratic_form_out_of_spec(covariance: np.ndarray, limit: float | np.ndarray) -> np.ndarray:
    """P(|e| > limit) for e ~ N(0, covariance).

    Parameters
    ----------
    covariance : ndarray (..., 3, 3)
        Symmetric positive semi-definite.
    limit : float or ndarray broadcastable to (...)
        Positive.

    Returns
    -------
    ndarray (...)
    """
    covariance = np.asarray(covariance, dtype=float)
    if covariance.shape[-2:] != (3, 3):
        raise RobotolError(f"covariance must have shape (..., 3, 3); got {covariance.shape}")
    limit = np.broadcast_to(np.asarray(limit, dtype=float), covariance.shape[:-2])
    if np.any(~np.isfinite(limit)) or np.any(limit <= 0.0):
        raise RobotolError("the limit of an analytic yield must be finite and > 0")
    eigenvalues = np.clip(np.linalg.eigvalsh(covariance), 0.0, None)[..., ::-1]  # descending
    largest, middle, smallest = eigenvalues[..., 0], eigenvalues[..., 1], eigenvalues[..., 2]
    positive = largest > 0.0
    with np.errstate(divide="ignore", invalid="ignore"):
        s = np.where(positive, limit / np.sqrt(2.0 * np.where(positive, largest, 1.0)), np.inf)
        azimuth_scale = np.where(middle > 0, limit / np.sqrt(middle), np.inf)
    # At a fixed azimuth phi the spectrum (a, b, b), b = middle cos^2 phi + smallest sin^2 phi, has the closed form
    # P(y > limit) = erfc(s) + 2/sqrt(pi) s exp(-s^2) D(z)/z with s^2 = limit^2 / (2a), z^2 = s^2 (a/b - 1); only
    # D(z)/z depends on phi. The panels follow where b turns it over (near pi/2 when limit << sqrt(middle)).
    half_pi = math.pi / 2.0
    fractions = np.array([4.0, 1.0, 0.25])
    breaks = np.concatenate(
        [
            np.zeros((*middle.shape, 1)),
            half_pi - np.minimum(azimuth_scale[..., np.newaxis] * fractions, half_pi),
            np.full((*middle.shape, 1), half_pi),
        ],
        axis=-1,
    )
    phi, weights = _panel_rule(breaks)
    spread = middle[..., np.newaxis] * np.cos(phi) ** 2 + smallest[..., np.newaxis] * np.sin(phi) ** 2
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.maximum(largest[..., np.newaxis] / spread - 1.0, 0.0)
        z = np.where(spread > 0.0, s[..., np.newaxis] * np.sqrt(ratio), np.inf)
    average = np.sum(weights * _dawson_ratio(z), axis=-1) / half_pi
    with np.errstate(invalid="ignore", over="ignore"):
        out = special.erfc(s) + 2.0 / math.sqrt(math.pi) * s * np.exp(-s * s) * average
    # A zero covariance leaves no error at all (s infinite: erfc 0, s exp(-s^2) 0 or NaN).
    return np.clip(np.where(positive, np.nan_to_num(out, nan=0.0), 0.0), 0.0, 1.0)


def quadratic_form_yield(covariance: np.ndarray, limit: float | np.ndarray) -> np.ndarray:
    """P(|e| <= limit) for e ~ N(0, covariance (..., 3, 3)); see :func:`quadratic_form_out_of_spec`."""
    return 1.0 - quadratic_form_out_of_spec(covariance, limit)


@dataclass(frozen=True, eq=False)
class AnalyticYield:
    """First-order yield of each case at each pose.

    Attributes
    ----------
    limit : float
        Upper limit, in ``unit``.
    unit : str
    response : str
    yield_pose : ndarray (cases, P)
        P(y <= limit) at each pose.
    out_of_spec : ndarray (cases, P)
        P(y > limit), computed directly (accurate at ppm levels).
    covariance : ndarray (cases, P, 3, 3)
        J Sigma J^T, unit^2.
    """

    limit: float
    unit: str
    response: str
    yield_pose: np.ndarray
    out_of_spec: np.ndarray
    covariance: np.ndarray

    @property
    def worst_pose_yield(self) -> np.ndarray:
        """(cases,) the lowest per-pose yield."""
        return np.min(self.yield_pose, axis=1)


def error_covariances(
    robot,
    cases: InnerDesign | ToleranceCases,
    poses: NominalPoses,
    *,
    distribution: str = "normal",
    k: float = 1.0,
    correlation: np.ndarray | None = None,
    response: str = "position",
    orientation_metric: str = "rpy",
) -> np.ndarray:
    """First-order covariance J Sigma J^T (cases, P, 3, 3) of the error vector of each case at each pose."""
    response, metric = check_response(response, orientation_metric)
    distribution, k = check_distribution(distribution, k)
    tolerances = np.asarray(cases.tolerances)
    matrix = check_correlation(correlation, tolerances.shape[1])
    indices = parameter_flat_indices(robot, cases.parameters)
    jacobian = response_jacobian(robot, poses, response, metric)[..., indices]  # (P, 3, F)
    covariance = deviation_covariances(deviation_variances(tolerances, distribution, k), matrix)
    return np.einsum("pif,cfg,pjg->cpij", jacobian, covariance, jacobian)


def analytic_yield(
    robot,
    cases: InnerDesign | ToleranceCases,
    poses: NominalPoses,
    limit: float,
    *,
    distribution: str = "normal",
    k: float = 1.0,
    correlation: np.ndarray | None = None,
    response: str = "position",
    orientation_metric: str = "rpy",
) -> AnalyticYield:
    """First-order yield P(y <= limit) of every case at every pose (one Jacobian per pose).

    Parameters
    ----------
    robot, cases, poses, distribution, k, correlation, response, orientation_metric
        As in :func:`robotol.evaluate.analytic.analytic_estimate`.
    limit : float
        Upper limit on the error, the response's unit (length unit or degrees).
    """
    covariance = error_covariances(
        robot,
        cases,
        poses,
        distribution=distribution,
        k=k,
        correlation=correlation,
        response=response,
        orientation_metric=orientation_metric,
    )
    out = quadratic_form_out_of_spec(covariance, float(limit))
    return AnalyticYield(
        limit=float(limit),
        unit=response_unit(robot, response),
        response=response,
        yield_pose=1.0 - out,
        out_of_spec=out,
        covariance=covariance,
    )
