"""Pose-error metrics: position distance, the paper's roll-pitch-yaw error, and the geodesic rotation angle."""

from __future__ import annotations

import math

import numpy as np


def position_error(p_nominal: np.ndarray, p: np.ndarray) -> np.ndarray:
    """Euclidean distance between positions, shape (...) from inputs of shape (..., 3) (broadcast)."""
    return np.linalg.norm(np.asarray(p, dtype=float) - np.asarray(p_nominal, dtype=float), axis=-1)


def rpy_angles(R: np.ndarray) -> np.ndarray:
    """Roll-pitch-yaw angles ``(phi, Gamma, psi)`` with ``R = Rz(phi) Ry(Gamma) Rx(psi)``.

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)

    Returns
    -------
    numpy.ndarray, shape (..., 3)
        Radians; phi and psi in (-pi, pi], Gamma in [-pi/2, pi/2]. At Gamma = +-pi/2 (gimbal lock) only
        phi -+ psi is defined and the split follows ``arctan2`` of the rounded entries.
    """
    R = np.asarray(R, dtype=float)
    phi = np.arctan2(R[..., 1, 0], R[..., 0, 0])
    gamma = np.arctan2(-R[..., 2, 0], np.hypot(R[..., 2, 1], R[..., 2, 2]))
    psi = np.arctan2(R[..., 2, 1], R[..., 2, 2])
    return np.stack((phi, gamma, psi), axis=-1)


def rotation_from_rpy(phi: float, gamma: float, psi: float) -> np.ndarray:
    """The rotation ``Rz(phi) Ry(Gamma) Rx(psi)`` (3, 3) of roll-pitch-yaw angles in radians (inverse of
    :func:`rpy_angles`)."""
    cz, sz = math.cos(phi), math.sin(phi)
    cy, sy = math.cos(gamma), math.sin(gamma)
    cx, sx = math.cos(psi), math.sin(psi)
    rz = np.array([[cz, -sz, 0.0], [sz, cz, 0.0], [0.0, 0.0, 1.0]])
    ry = np.array([[cy, 0.0, sy], [0.0, 1.0, 0.0], [-sy, 0.0, cy]])
    rx = np.array([[1.0, 0.0, 0.0], [0.0, cx, -sx], [0.0, sx, cx]])
    return rz @ ry @ rx


def wrap_angle(angle: np.ndarray) -> np.ndarray:
    """Wrap radians to [-pi, pi)."""
    return (np.asarray(angle) + np.pi) % (2.0 * np.pi) - np.pi


def rpy_error_deg(R_nominal: np.ndarray, R: np.ndarray) -> np.ndarray:
    """The paper's orientation error: root sum of squares of the wrapped RPY differences, in degrees.

    Inputs have shape (..., 3, 3) (broadcast); the result has shape (...).
    """
    difference = wrap_angle(rpy_angles(R) - rpy_angles(R_nominal))
    return np.degrees(np.linalg.norm(difference, axis=-1))


def rotation_angle(R_nominal: np.ndarray, R: np.ndarray) -> np.ndarray:
    """Geodesic angle (radians, in [0, pi]) of the rotation taking ``R_nominal`` to ``R``.

    With ``M = R_nominal^T R``, ``sin(theta) = ||M - M^T||_F / (2 sqrt 2)`` and ``cos(theta) = (trace M - 1) / 2``;
    their ``arctan2`` keeps full relative precision for tiny errors (arccos of the trace loses it all below about
    1e-8 rad). Inputs have shape (..., 3, 3) (broadcast); the result has shape (...).
    """
    R_nominal = np.asarray(R_nominal, dtype=float)
    R = np.asarray(R, dtype=float)
    relative = np.swapaxes(R_nominal, -1, -2) @ R
    sine = np.linalg.norm(relative - np.swapaxes(relative, -1, -2), axis=(-2, -1)) / (2.0 * np.sqrt(2.0))
    cosine = (np.trace(relative, axis1=-2, axis2=-1) - 1.0) / 2.0
    return np.arctan2(sine, cosine)


def rpy_pitch_margin_deg(R: np.ndarray) -> np.ndarray:
    """Distance (degrees, in [0, 90]) of the RPY pitch of ``R`` (..., 3, 3) from +-90 deg, where roll and yaw lose
    their meaning (gimbal lock) and :func:`rpy_error_deg` inflates a small rotation; shape (...)."""
    return 90.0 - np.degrees(np.abs(rpy_angles(R)[..., 1]))


def rpy_inflation(R_nominal: np.ndarray, R: np.ndarray) -> np.ndarray:
    """How much :func:`rpy_error_deg` overstates the rotation: RMS RPY distance over RMS geodesic angle.

    Parameters
    ----------
    R_nominal : array_like, shape (P, 3, 3)
        Nominal rotations.
    R : array_like, shape (S, P, 3, 3)
        S perturbed rotations of each nominal one (e.g. the runs of a noise array).

    Returns
    -------
    numpy.ndarray, shape (P,)
        The ratio (1 away from the singularity, for small errors; large near pitch = +-90 deg); NaN where no
        sample rotates at all.
    """
    rpy = rpy_error_deg(R_nominal, R)
    angle = np.degrees(rotation_angle(R_nominal, R))
    numerator = np.sqrt(np.mean(np.square(rpy), axis=0))
    denominator = np.sqrt(np.mean(np.square(angle), axis=0))
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(denominator > 0.0, numerator / np.where(denominator > 0.0, denominator, 1.0), np.nan)
