"""Where the RPY orientation metric misleads: poses near pitch = +-90 deg, and how much it inflates the error there.

Near gimbal lock roll and yaw are ill-defined, so the root sum of squares of the RPY differences can be hundreds of
times the actual rotation. The inflation is measured, not guessed: the outer array's runs at the loosest tolerances,
RMS RPY distance over RMS geodesic angle, at every pose.

Public names: ``RPY_PITCH_MARGIN_DEG``, ``RPY_INFLATION_LIMIT``, ``RpyInflation``,
``rpy_inflation_of_poses(robot, poses, factors, noise) -> ndarray (P,)``,
``inflated_rpy_poses(names, rpy_deg, inflation) -> tuple[RpyInflation, ...]``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from robotol.design.experiment import scaled_deviations
from robotol.design.factors import ToleranceFactor, parameter_flat_indices
from robotol.design.noise import NoisePlan
from robotol.evaluate.poses import NominalPoses
from robotol.kinematics import forward_kinematics
from robotol.kinematics.metrics import rpy_inflation

RPY_PITCH_MARGIN_DEG = 5.0
"""A pose whose nominal pitch is within this many degrees of +-90 deg is reported."""

_BATCH_EVALUATIONS = 65_536
"""Forward-kinematics evaluations per batch of the check (a few MiB of working memory)."""

RPY_INFLATION_LIMIT = 1.5
"""A pose where the RPY distance overstates the rotation by this factor or more is reported, wherever its pitch."""


@dataclass(frozen=True)
class RpyInflation:
    """One pose where the RPY metric overstates the orientation error.

    Attributes
    ----------
    pose : str
    pitch_deg : float
        The nominal pitch (Gamma of Rz Ry Rx), degrees.
    margin_deg : float
        Its distance from +-90 deg, degrees.
    inflation : float
        RMS RPY distance over RMS rotation angle at the loosest tolerances (NaN: no factor rotates the hand).
    """

    pose: str
    pitch_deg: float
    margin_deg: float
    inflation: float


def rpy_inflation_of_poses(
    robot, poses: NominalPoses, factors: Sequence[ToleranceFactor], noise: NoisePlan
) -> np.ndarray:
    """The RPY metric's inflation (P,) at every pose: the noise plan's runs, every factor at its loosest tolerance."""
    parameters = tuple(factor.parameter for factor in factors)
    loosest = np.array([max(factor.tolerances) for factor in factors], dtype=float)
    deviations = scaled_deviations(robot, parameter_flat_indices(robot, parameters), loosest, noise.multipliers)
    nominal = np.asarray(poses.rotation)
    joints = np.asarray(poses.joints)
    # Poses in chunks, so that a study of many poses stays within a bounded batch (runs x chunk evaluations).
    chunk = max(1, _BATCH_EVALUATIONS // deviations.shape[0])
    ratios = []
    for start in range(0, joints.shape[0], chunk):
        stop = start + chunk
        perturbed = forward_kinematics(robot, joints[start:stop], deviations[:, np.newaxis]).rotation
        ratios.append(rpy_inflation(nominal[start:stop], perturbed))
    return np.concatenate(ratios)


def inflated_rpy_poses(
    names: Sequence[str], rpy_deg: np.ndarray, inflation: np.ndarray | None
) -> tuple[RpyInflation, ...]:
    """The poses within :data:`RPY_PITCH_MARGIN_DEG` of pitch +-90 deg or inflated by :data:`RPY_INFLATION_LIMIT`.

    ``rpy_deg`` (P, 3) are the nominal roll, pitch, yaw in degrees; ``inflation`` (P,) from
    :func:`rpy_inflation_of_poses`, or None (orientation not measured with ``"rpy"``: nothing to report).
    """
    if inflation is None:
        return ()
    pitch = np.asarray(rpy_deg, dtype=float)[:, 1]
    margin = 90.0 - np.abs(pitch)
    ratio = np.asarray(inflation, dtype=float)
    flagged = (margin <= RPY_PITCH_MARGIN_DEG) | (ratio >= RPY_INFLATION_LIMIT)
    return tuple(
        RpyInflation(
            pose=str(names[int(index)]),
            pitch_deg=float(pitch[index]),
            margin_deg=float(margin[index]),
            inflation=float(ratio[index]),
        )
        for index in np.flatnonzero(flagged)
    )
