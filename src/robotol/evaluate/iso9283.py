"""ISO 9283 pose accuracy (AP) and pose repeatability (RP) of a population of simulated robots.

Two kinds of deviation are kept apart:

- **per unit**: each simulated robot (unit) has fixed DH deviations, drawn once from the tolerances (or given);
  they make the accuracy AP;
- **per cycle**: joint noise (servo noise, backlash, encoder resolution) drawn afresh, independently, every time
  a pose is visited; it makes the repeatability RP.

Every unit visits each pose ``cycles`` times. With ``x_j`` the attained position of cycle j, the barycentre
``x_bar`` (their mean) and the commanded position ``x_c`` (the nominal robot's pose):

- ``AP = |x_bar - x_c|``;
- ``APa, APb, APc`` = the mean of the attained angles about x, y, z minus the commanded ones, from the
  roll-pitch-yaw angles ``R = Rz(c) Ry(b) Rx(a)`` (differences wrapped to [-pi, pi));
- ``RP = l_bar + 3 S_l`` with ``l_j = |x_j - x_bar|``, ``l_bar`` their mean and ``S_l`` their sample standard
  deviation (divisor ``cycles - 1``); ``RPa, RPb, RPc = 3 S`` of the attained angles.

Per-cycle noise per joint (in the joint's unit, radians or the length unit): normal with a sigma, uniform on a
half-width, or a quantisation step q (the rounding error of an encoder, taken uniform on [-q/2, q/2] and
independent from cycle to cycle).

Randomness and reproducibility. Units are simulated in blocks of :data:`BLOCK_ROBOTS`; block b draws its unit
deviations from ``default_rng(SeedSequence(seed, spawn_key=(0, b)))`` and its per-cycle noise from
``spawn_key=(1, b)``. A chunk is a whole number of blocks, so the same seed gives bit-identical results whatever
the memory budget, and the first units of a larger population are those of a smaller one.

Public names
------------
``NOISE_KINDS``, ``JointNoise`` (frozen), ``joint_noise(robot, per_joint)``, ``BLOCK_ROBOTS``, ``MAX_CYCLES``,
``MAX_ROBOTS``, ``robots_per_evaluation(cycles, poses, n_joints, memory_bytes)``,
``Iso9283Units`` (per unit and pose), ``iso9283_units(robot, poses, unit_deviations, ...)``,
``iso9283_population(robot, poses, parameters, tolerances, ...)``, ``Iso9283Statistics``,
``population_statistics(units, ap_limit=None, rp_limit=None, quantiles=...)``.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from robotol.design.experiment import scaled_deviations
from robotol.design.factors import parameter_flat_indices
from robotol.display import Displayed, frame_from_columns, freeze_arrays
from robotol.errors import RobotolError
from robotol.evaluate.budget import DEFAULT_MEMORY_BYTES, bytes_per_evaluation, check_memory
from robotol.evaluate.distributions import check_distribution, standard_multipliers
from robotol.evaluate.poses import NominalPoses
from robotol.kinematics import forward_kinematics, rpy_angles, wrap_angle
from robotol.options import JOINT_NOISE_KINDS

NOISE_KINDS = JOINT_NOISE_KINDS
BLOCK_ROBOTS = 64
"""Units per random-number block; the unit of chunking."""
DEFAULT_CYCLES = 30
MAX_CYCLES = 1000
"""Most visits per pose: one unit's visits are evaluated at once (the barycentre and S_l need them all), so this
bounds the working memory of the smallest evaluation (about 11 MB for a six-joint arm at five poses)."""
MAX_ROBOTS = 1_000_000
"""Largest population: every unit's figures are kept (about 440 bytes per unit at five poses) for the quantiles."""
DEFAULT_QUANTILES = (0.5, 0.9, 0.95, 0.99)


@dataclass(frozen=True, eq=False)
class JointNoise:
    """Per-cycle joint noise.

    Attributes
    ----------
    kinds : tuple of str
        Per joint: ``"none"``, ``"normal"`` (value = sigma), ``"uniform"`` (value = half-width) or
        ``"quantisation"`` (value = step).
    values : numpy.ndarray, shape (n,)
        Per joint, radians (revolute) or the length unit (prismatic); 0 where the kind is ``"none"``.
    """

    kinds: tuple[str, ...]
    values: np.ndarray

    def __post_init__(self) -> None:
        kinds = tuple(self.kinds)
        values = np.array(self.values, dtype=float).reshape(-1)
        if len(kinds) != values.size:
            raise RobotolError(f"joint noise: {len(kinds)} kinds for {values.size} values")
        for joint, (kind, value) in enumerate(zip(kinds, values, strict=True), start=1):
            if kind not in NOISE_KINDS:
                raise RobotolError(f"joint {joint}: unknown noise kind {kind!r}; valid: {', '.join(NOISE_KINDS)}")
            if not math.isfinite(value) or value < 0.0 or (kind != "none" and value == 0.0):
                raise RobotolError(f"joint {joint}: the {kind} noise value must be finite and > 0; got {value!r}")
            if kind == "none" and value != 0.0:
                raise RobotolError(f"joint {joint}: no noise takes the value 0; got {value!r}")
        values.flags.writeable = False
        object.__setattr__(self, "kinds", kinds)
        object.__setattr__(self, "values", values)

    @property
    def standard_deviation(self) -> np.ndarray:
        """Per joint standard deviation (n,): sigma, half-width / sqrt 3, step / sqrt 12, or 0."""
        scale = {"none": 0.0, "normal": 1.0, "uniform": 1.0 / math.sqrt(3.0), "quantisation": 1.0 / math.sqrt(12.0)}
        return self.values * np.array([scale[kind] for kind in self.kinds])

    def draw(self, rng: np.random.Generator, shape: tuple[int, ...]) -> np.ndarray:
        """Noise of shape ``(*shape, n)``: every element independent."""
        kinds = np.array(self.kinds)
        result = np.zeros((*shape, len(self.kinds)))
        normal = kinds == "normal"
        if normal.any():
            result[..., normal] = rng.standard_normal((*shape, int(normal.sum()))) * self.values[normal]
        # A quantisation step q leaves a rounding error uniform on [-q/2, q/2]: a uniform of half-width q/2.
        half_width = np.where(kinds == "quantisation", 0.5 * self.values, self.values)
        uniform = (kinds == "uniform") | (kinds == "quantisation")
        if uniform.any():
            result[..., uniform] = (2.0 * rng.random((*shape, int(uniform.sum()))) - 1.0) * half_width[uniform]
        return result


def joint_noise(robot, per_joint: Mapping[int, tuple[str, float]]) -> JointNoise:
    """Joint noise from ``{joint (1-based): (kind, value)}``; joints not named have none.

    Values are in the joint's internal unit (radians for revolute joints, the length unit for prismatic ones).
    """
    kinds = ["none"] * robot.n_joints
    values = np.zeros(robot.n_joints)
    for joint, (kind, value) in per_joint.items():
        if not isinstance(joint, int) or not 1 <= joint <= robot.n_joints:
            raise RobotolError(f"robot {robot.name!r} has joints 1..{robot.n_joints}; got joint {joint!r}")
        kinds[joint - 1] = kind
        values[joint - 1] = value
    return JointNoise(tuple(kinds), values)


@dataclass(frozen=True, eq=False, repr=False)
class Iso9283Units(Displayed):
    """ISO 9283 figures of every unit at every pose.

    Attributes
    ----------
    pose_names : tuple of str
        P names.
    cycles : int
        Visits of each pose per unit.
    ap : numpy.ndarray, shape (R, P)
        Position accuracy, length unit.
    orientation_accuracy : numpy.ndarray, shape (R, P, 3)
        APa, APb, APc (signed, radians).
    rp : numpy.ndarray, shape (R, P)
        Position repeatability, length unit.
    orientation_repeatability : numpy.ndarray, shape (R, P, 3)
        RPa, RPb, RPc = 3 S of the angles about x, y, z (radians).
    barycentre : numpy.ndarray, shape (R, P, 3)
        Mean attained position.
    evaluations : int
        Forward-kinematics evaluations (R x cycles x P).
    """

    pose_names: tuple[str, ...]
    cycles: int
    ap: np.ndarray
    orientation_accuracy: np.ndarray
    rp: np.ndarray
    orientation_repeatability: np.ndarray
    barycentre: np.ndarray
    evaluations: int

    @property
    def robots(self) -> int:
        """Number of units R."""
        return int(self.ap.shape[0])

    def __post_init__(self) -> None:
        freeze_arrays(self)

    def _summary_lines(self) -> list[str]:
        return [
            f"Iso9283Units: {self.robots} robots x {len(self.pose_names)} poses ({', '.join(self.pose_names)}), "
            f"{self.cycles} cycles per pose, {self.evaluations} forward-kinematics evaluations",
            f"  AP: mean {float(np.mean(self.ap)):.4g}, max {float(np.max(self.ap)):.4g}; RP: mean "
            f"{float(np.mean(self.rp)):.4g}, max {float(np.max(self.rp)):.4g} (length unit)",
            "  .ap, .rp (robots x poses); to_frame() for a table",
        ]

    def to_frame(self) -> Any:
        """One row per robot and pose: ``robot`` (0-based), ``pose``, ``ap``, ``rp`` (the robot's length unit,
        not recorded here), ``apa``, ``apb``, ``apc``, ``rpa``, ``rpb``, ``rpc`` (rad)."""
        robots, poses = self.ap.shape
        columns: dict[str, Any] = {
            "robot": np.repeat(np.arange(robots), poses),
            "pose": list(self.pose_names) * robots,
            "ap": self.ap.ravel(),
            "rp": self.rp.ravel(),
        }
        for axis, letter in enumerate("abc"):
            columns[f"ap{letter}"] = self.orientation_accuracy[:, :, axis].ravel()
        for axis, letter in enumerate("abc"):
            columns[f"rp{letter}"] = self.orientation_repeatability[:, :, axis].ravel()
        units = {f"{figure}{letter}": "rad" for figure in ("ap", "rp") for letter in "abc"}
        return frame_from_columns("Iso9283Units.to_frame", columns, units)


def _check_count(value, what: str, minimum: int, maximum: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int | np.integer) or not minimum <= value <= maximum:
        raise RobotolError(f"{what} must be an integer in {minimum}..{maximum}; got {value!r}")
    return int(value)


def _check_seed(seed) -> int:
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
        raise RobotolError(f"seed must be a non-negative integer; got {seed!r}")
    return int(seed)


def robots_per_evaluation(cycles: int, poses: int, n_joints: int, memory_bytes: int) -> int:
    """Units evaluated at once (at least one) within ``memory_bytes``."""
    # Each visit: one forward-kinematics evaluation, its noise and joints (2n), its position and angles (6), and
    # the distances and wrapped differences computed from them (about 12).
    per_unit = cycles * poses * (bytes_per_evaluation(n_joints) + 8 * (2 * n_joints + 18))
    return max(1, memory_bytes // per_unit)


def _visit_figures(robot, poses: NominalPoses, deviations: np.ndarray, noise: np.ndarray) -> tuple[np.ndarray, ...]:
    """AP, APabc, RP, RPabc, barycentre of units with ``deviations`` (r, n, 4) and joint ``noise`` (r, C, P, n)."""
    joints = poses.joints + noise
    pose = forward_kinematics(robot, joints, deviations[:, np.newaxis, np.newaxis])
    position = pose.position  # (r, C, P, 3)
    barycentre = position.mean(axis=1)
    ap = np.linalg.norm(barycentre - poses.position, axis=-1)
    distance = np.linalg.norm(position - barycentre[:, np.newaxis], axis=-1)  # (r, C, P)
    rp = distance.mean(axis=1) + 3.0 * distance.std(axis=1, ddof=1)
    # Angles about x, y, z (a, b, c) relative to the commanded ones, wrapped so a pose near +-pi does not jump.
    commanded = rpy_angles(poses.rotation)[..., ::-1]
    angles = wrap_angle(rpy_angles(pose.rotation)[..., ::-1] - commanded)  # (r, C, P, 3)
    orientation_accuracy = angles.mean(axis=1)
    orientation_repeatability = 3.0 * angles.std(axis=1, ddof=1)
    return ap, orientation_accuracy, rp, orientation_repeatability, barycentre


def _noise_block(noise: JointNoise | None, seed: int, block: int, count: int, cycles: int, poses: int, n: int):
    if noise is None:
        return np.zeros((count, cycles, poses, n))
    rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(1, block)))
    return noise.draw(rng, (BLOCK_ROBOTS, cycles, poses))[:count]


def _simulate(
    robot,
    poses: NominalPoses,
    robots: int,
    deviations_of_block: Callable[[int, int], np.ndarray],
    noise: JointNoise | None,
    cycles: int,
    seed: int,
    memory_bytes: int,
    progress: Callable[[int, int], None] | None,
) -> Iso9283Units:
    if noise is not None and len(noise.kinds) != robot.n_joints:
        raise RobotolError(f"joint noise has {len(noise.kinds)} joints; robot {robot.name!r} has {robot.n_joints}")
    count, n = poses.count, robot.n_joints
    ap = np.empty((robots, count))
    rp = np.empty((robots, count))
    orientation_accuracy = np.empty((robots, count, 3))
    orientation_repeatability = np.empty((robots, count, 3))
    barycentre = np.empty((robots, count, 3))
    # Draws come in whole blocks (the unit of reproducibility); evaluation may split a block further, unit by unit
    # if need be, which changes no bits since every unit's figures depend on its own draws alone.
    per_evaluation = robots_per_evaluation(cycles, count, n, memory_bytes)
    blocks_per_chunk = max(1, per_evaluation // BLOCK_ROBOTS)
    blocks = math.ceil(robots / BLOCK_ROBOTS)
    for first in range(0, blocks, blocks_per_chunk):
        chunk = range(first, min(first + blocks_per_chunk, blocks))
        sizes = [min(BLOCK_ROBOTS, robots - block * BLOCK_ROBOTS) for block in chunk]
        pairs = list(zip(chunk, sizes, strict=True))
        deviations = np.concatenate([deviations_of_block(block, size) for block, size in pairs])
        joint = np.concatenate([_noise_block(noise, seed, block, size, cycles, count, n) for block, size in pairs])
        offset = first * BLOCK_ROBOTS
        for start in range(0, sum(sizes), per_evaluation):
            part = slice(start, min(start + per_evaluation, sum(sizes)))
            rows = slice(offset + part.start, offset + part.stop)
            (ap[rows], orientation_accuracy[rows], rp[rows], orientation_repeatability[rows], barycentre[rows]) = (
                _visit_figures(robot, poses, deviations[part], joint[part])
            )
        if progress is not None:
            progress(offset + sum(sizes), robots)
    return Iso9283Units(
        pose_names=tuple(poses.names),
        cycles=cycles,
        ap=ap,
        orientation_accuracy=orientation_accuracy,
        rp=rp,
        orientation_repeatability=orientation_repeatability,
        barycentre=barycentre,
        evaluations=robots * cycles * count,
    )


def iso9283_units(
    robot,
    poses: NominalPoses,
    unit_deviations: np.ndarray,
    *,
    noise: JointNoise | None = None,
    cycles: int = DEFAULT_CYCLES,
    seed: int = 0,
    memory_bytes: int = DEFAULT_MEMORY_BYTES,
) -> Iso9283Units:
    """AP and RP of units with given fixed deviations.

    Parameters
    ----------
    robot : Robot
    poses : NominalPoses
        The commanded poses (their nominal positions and orientations are the commanded ones).
    unit_deviations : array_like, shape (R, n, 4)
        Each unit's fixed DH deviations (zeros: the nominal robot).
    noise : JointNoise, optional
        Per-cycle joint noise; ``None`` has none (RP = 0 up to round-off).
    cycles : int
        Visits per pose (2 .. :data:`MAX_CYCLES`; ISO 9283 uses 30).
    seed : int
        Seed of the per-cycle noise.
    memory_bytes : int
        Working-memory budget of one chunk.
    """
    deviations = np.asarray(unit_deviations, dtype=float)
    if deviations.ndim != 3 or deviations.shape[1:] != (robot.n_joints, 4) or deviations.shape[0] == 0:
        raise RobotolError(f"unit deviations must have shape (R, {robot.n_joints}, 4); got {deviations.shape}")
    cycles = _check_count(cycles, "cycles", 2, MAX_CYCLES)
    seed = _check_seed(seed)
    memory_bytes = check_memory(memory_bytes)

    def of_block(block: int, size: int) -> np.ndarray:
        return deviations[block * BLOCK_ROBOTS : block * BLOCK_ROBOTS + size]

    return _simulate(robot, poses, deviations.shape[0], of_block, noise, cycles, seed, memory_bytes, None)


def iso9283_population(
    robot,
    poses: NominalPoses,
    parameters: Sequence[str],
    tolerances: np.ndarray,
    *,
    distribution: str = "normal",
    k: float = 1.0,
    robots: int = 1000,
    noise: JointNoise | None = None,
    cycles: int = DEFAULT_CYCLES,
    seed: int = 0,
    memory_bytes: int = DEFAULT_MEMORY_BYTES,
    progress: Callable[[int, int], None] | None = None,
) -> Iso9283Units:
    """AP and RP of ``robots`` units whose fixed deviations are drawn from the tolerances.

    Parameters
    ----------
    robot : Robot
    poses : NominalPoses
    parameters : sequence of str
        The F toleranced DH parameters (``"theta2"``, ``"a3"``, ...).
    tolerances : array_like, shape (F,)
        Their tolerances, internal units (radians, length unit).
    distribution, k
        As in :func:`robotol.evaluate.montecarlo_estimate` (normal sigma = t / k, uniform, truncated normal).
    robots : int
        Population size (1 .. :data:`MAX_ROBOTS`).
    noise, cycles, seed, memory_bytes
        As in :func:`iso9283_units`.
    progress : callable, optional
        ``progress(done, total)`` in units, after each chunk.
    """
    distribution, k = check_distribution(distribution, k)
    robots = _check_count(robots, "robots", 1, MAX_ROBOTS)
    cycles = _check_count(cycles, "cycles", 2, MAX_CYCLES)
    seed = _check_seed(seed)
    memory_bytes = check_memory(memory_bytes)
    indices = parameter_flat_indices(robot, list(parameters))
    tolerances = np.asarray(tolerances, dtype=float)
    if tolerances.shape != (len(indices),) or not np.all(np.isfinite(tolerances)) or np.any(tolerances < 0.0):
        raise RobotolError(f"tolerances must be {len(indices)} finite values >= 0; got {tolerances.tolist()}")

    def of_block(block: int, size: int) -> np.ndarray:
        rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(0, block)))
        multipliers = standard_multipliers(distribution, k, rng, (BLOCK_ROBOTS, len(indices)))[:size]
        return scaled_deviations(robot, indices, tolerances, multipliers)

    return _simulate(robot, poses, robots, of_block, noise, cycles, seed, memory_bytes, progress)


@dataclass(frozen=True, eq=False, repr=False)
class Iso9283Statistics(Displayed):
    """Population statistics of :class:`Iso9283Units`.

    Attributes
    ----------
    quantile_levels : tuple of float
        Q levels in (0, 1).
    ap_mean, rp_mean : numpy.ndarray, shape (P,)
    ap_quantiles, rp_quantiles : numpy.ndarray, shape (Q, P)
    ap_max, rp_max : numpy.ndarray, shape (P,)
    orientation_accuracy_mean : numpy.ndarray, shape (P, 3)
        Mean of |APa|, |APb|, |APc| (radians).
    orientation_repeatability_mean : numpy.ndarray, shape (P, 3)
        Mean of RPa, RPb, RPc (radians).
    ap_limit, rp_limit : float or None
        Datasheet limits (length unit).
    ap_within, rp_within : numpy.ndarray (P,) or None
        Fraction of units within the limit at each pose.
    ap_within_all, rp_within_all, both_within_all : float or None
        Fraction of units within the limit(s) at every pose.
    """

    quantile_levels: tuple[float, ...]
    ap_mean: np.ndarray
    ap_quantiles: np.ndarray
    ap_max: np.ndarray
    rp_mean: np.ndarray
    rp_quantiles: np.ndarray
    rp_max: np.ndarray
    orientation_accuracy_mean: np.ndarray
    orientation_repeatability_mean: np.ndarray
    ap_limit: float | None
    rp_limit: float | None
    ap_within: np.ndarray | None
    rp_within: np.ndarray | None
    ap_within_all: float | None
    rp_within_all: float | None
    both_within_all: float | None

    def __post_init__(self) -> None:
        freeze_arrays(self)

    def _summary_lines(self) -> list[str]:
        lines = [f"Iso9283Statistics: {self.ap_mean.shape[0]} poses"]
        lines.append(
            f"  AP mean {float(np.max(self.ap_mean)):.4g} at the worst pose, max {float(np.max(self.ap_max)):.4g}; "
            f"RP mean {float(np.max(self.rp_mean)):.4g} at the worst pose, max {float(np.max(self.rp_max)):.4g}"
        )
        return [*lines, *self.limit_lines()]

    def limit_lines(self, unit: str = "") -> list[str]:
        """The fractions of the robots within each limit at every pose, one indented line each (``unit``: the
        limits' unit, named after them)."""
        lines = []
        shown = f" {unit}" if unit else ""
        for name, limit, within in (
            ("AP", self.ap_limit, self.ap_within_all),
            ("RP", self.rp_limit, self.rp_within_all),
        ):
            if limit is not None and within is not None:
                lines.append(f"  {100 * within:.1f} % of robots meet {name} <= {limit:g}{shown} at every pose")
        if self.both_within_all is not None:
            lines.append(f"  {100 * self.both_within_all:.1f} % meet both")
        return lines

    def frame_columns(self) -> dict[str, Any]:
        """The columns of :meth:`to_frame` after ``pose_index``, by name (shared with the study result's frame)."""
        columns: dict[str, Any] = {"ap_mean": self.ap_mean}
        for index, level in enumerate(self.quantile_levels):
            columns[f"ap_q{level:g}"] = self.ap_quantiles[index]
        columns["ap_max"] = self.ap_max
        columns["rp_mean"] = self.rp_mean
        for index, level in enumerate(self.quantile_levels):
            columns[f"rp_q{level:g}"] = self.rp_quantiles[index]
        columns["rp_max"] = self.rp_max
        if self.ap_within is not None:
            columns["ap_within"] = self.ap_within
        if self.rp_within is not None:
            columns["rp_within"] = self.rp_within
        return columns

    def to_frame(self) -> Any:
        """One row per pose: ``pose_index`` (0-based), ``ap_mean``, ``ap_q<level>`` per quantile level,
        ``ap_max``, the same for ``rp``, all in the robot's length unit (not recorded here), and with limits
        ``ap_within``, ``rp_within`` (fractions of the robots within the limit at that pose)."""
        columns = {"pose_index": np.arange(self.ap_mean.shape[0]), **self.frame_columns()}
        units: dict[str, str] = {name: "fraction" for name in ("ap_within", "rp_within") if name in columns}
        return frame_from_columns("Iso9283Statistics.to_frame", columns, units)


def _check_limit(value, what: str) -> float | None:
    if value is None:
        return None
    limit = float(value)
    if not math.isfinite(limit) or limit <= 0.0:
        raise RobotolError(f"the {what} limit must be a finite length > 0; got {value!r}")
    return limit


def population_statistics(
    units: Iso9283Units,
    *,
    ap_limit: float | None = None,
    rp_limit: float | None = None,
    quantiles: Sequence[float] = DEFAULT_QUANTILES,
) -> Iso9283Statistics:
    """Mean, quantiles, maximum and the fractions of units within datasheet limits (at each and every pose)."""
    ap_limit = _check_limit(ap_limit, "AP")
    rp_limit = _check_limit(rp_limit, "RP")
    levels = tuple(float(level) for level in quantiles)
    if not levels or any(not 0.0 < level < 1.0 for level in levels):
        raise RobotolError(f"quantile levels must be in (0, 1); got {list(quantiles)}")
    ap_ok = None if ap_limit is None else units.ap <= ap_limit
    rp_ok = None if rp_limit is None else units.rp <= rp_limit
    both = None
    if ap_ok is not None and rp_ok is not None:
        both = float(np.mean(np.all(ap_ok & rp_ok, axis=1)))
    return Iso9283Statistics(
        quantile_levels=levels,
        ap_mean=units.ap.mean(axis=0),
        ap_quantiles=np.quantile(units.ap, levels, axis=0),
        ap_max=units.ap.max(axis=0),
        rp_mean=units.rp.mean(axis=0),
        rp_quantiles=np.quantile(units.rp, levels, axis=0),
        rp_max=units.rp.max(axis=0),
        orientation_accuracy_mean=np.abs(units.orientation_accuracy).mean(axis=0),
        orientation_repeatability_mean=units.orientation_repeatability.mean(axis=0),
        ap_limit=ap_limit,
        rp_limit=rp_limit,
        ap_within=None if ap_ok is None else ap_ok.mean(axis=0),
        rp_within=None if rp_ok is None else rp_ok.mean(axis=0),
        ap_within_all=None if ap_ok is None else float(np.mean(np.all(ap_ok, axis=1))),
        rp_within_all=None if rp_ok is None else float(np.mean(np.all(rp_ok, axis=1))),
        both_within_all=both,
    )
