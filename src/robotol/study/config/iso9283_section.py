"""The ``[iso9283]`` section of a study file: the ISO 9283 test cube, per-cycle joint noise and datasheet limits.

Example (angles in degrees where the key says ``_deg``; lengths in the robot's length unit unless ``unit``)::

    [iso9283]
    robots = 1000                     # simulated units (population size)
    cycles = 30                       # visits of each pose per unit (ISO 9283: 30)
    seed = 0
    levels = [2, 2, 1]                # optional: the tolerance level of each [[factors]] entry (default: loosest)
    distribution = "normal"           # optional: default the Monte Carlo estimator's, else normal
    k = 3.0                           # optional: sigma = tolerance / k (default as distribution)
    quantiles = [0.5, 0.9, 0.95, 0.99]

    [iso9283.cube]                    # either a cube ...
    centre = [0.5, 0.0, 0.2]
    edge = 0.15
    rpy_deg = [0.0, 0.0, 0.0]         # the cube's axes (default: the world's)
    tool_rpy_deg = [0.0, 180.0, 0.0]  # tool orientation at every pose (default: positions only)
    # ... or the largest world-aligned cube centred in a box that the robot reaches:
    # box_low = [0.3, -0.3, -0.1]
    # box_high = [0.7, 0.3, 0.5]

    [[iso9283.noise]]                 # per-cycle joint noise, one entry per group of joints
    joints = [1, 2, 3]
    sigma_deg = 0.001                 # or half_width_deg, step_deg (revolute); sigma, half_width, step (prismatic)

    [iso9283.limits]                  # datasheet limits
    unit = "mm"                       # default: the robot's length unit
    ap = 0.5
    rp = 0.05

The checks against the robot and the factors (joint numbers, revolute or prismatic keys, levels) are here too
(:func:`check_iso9283`); solving the cube's poses is left to the run (:mod:`robotol.study.iso9283`).

Public names: ``Iso9283Section``, ``CubeSection``, ``NoiseSection``, ``LimitsSection``, ``NOISE_KEYS``,
``METRES_PER_UNIT``, ``limit_in_robot_unit``, ``iso9283_section(study)``,
``iso9283_noise(study, robot, section)``, ``iso9283_levels(study, section, factors)``,
``check_iso9283(study, robot, factors)`` (what ``robotol validate`` checks).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Annotated

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, model_validator

from robotol.errors import StudyFileError
from robotol.evaluate.iso9283 import DEFAULT_CYCLES, DEFAULT_QUANTILES, MAX_CYCLES, MAX_ROBOTS, JointNoise
from robotol.options import METRES_PER_UNIT as METRES_PER_UNIT
from robotol.options import Distribution, LengthUnit

if TYPE_CHECKING:
    from robotol.design.factors import ToleranceFactor
    from robotol.kinematics import Robot
    from robotol.study.config.loader import StudyFile

_STRICT = ConfigDict(extra="forbid", frozen=True, strict=True)
FiniteFloat = Annotated[float, Field(allow_inf_nan=False)]
PositiveFloat = Annotated[float, Field(gt=0.0, allow_inf_nan=False)]
Row3 = tuple[FiniteFloat, FiniteFloat, FiniteFloat]

NOISE_KEYS = {
    "sigma_deg": ("normal", True),
    "half_width_deg": ("uniform", True),
    "step_deg": ("quantisation", True),
    "sigma": ("normal", False),
    "half_width": ("uniform", False),
    "step": ("quantisation", False),
}
"""Each noise key: its kind and whether it is an angle (revolute joints) or a length (prismatic joints)."""


class CubeSection(BaseModel):
    """``[iso9283.cube]``: ``centre`` and ``edge`` (with optional ``rpy_deg``), or ``box_low`` and ``box_high``."""

    model_config = _STRICT

    centre: Row3 | None = None
    edge: PositiveFloat | None = None
    rpy_deg: Row3 | None = None
    box_low: Row3 | None = None
    box_high: Row3 | None = None
    tool_rpy_deg: Row3 | None = None

    @model_validator(mode="after")
    def _one_form(self):
        cube = self.centre is not None or self.edge is not None
        box = self.box_low is not None or self.box_high is not None
        if cube == box:
            raise ValueError("give either centre and edge, or box_low and box_high")
        if cube and (self.centre is None or self.edge is None):
            raise ValueError("a cube needs both centre and edge")
        if box:
            if self.box_low is None or self.box_high is None:
                raise ValueError("a box needs both box_low and box_high")
            if self.rpy_deg is not None:
                raise ValueError("rpy_deg is for a given cube; the largest cube in a box is aligned with the world")
            if any(high <= low for low, high in zip(self.box_low, self.box_high, strict=True)):
                raise ValueError(
                    f"box_low {list(self.box_low)} must be below box_high {list(self.box_high)} on every axis"
                )
        return self


class NoiseSection(BaseModel):
    """``[[iso9283.noise]]``: ``joints`` (1-based) and exactly one of the :data:`NOISE_KEYS`."""

    model_config = _STRICT

    joints: Annotated[tuple[Annotated[int, Field(ge=1, le=100)], ...], Field(min_length=1)]
    sigma_deg: PositiveFloat | None = None
    half_width_deg: PositiveFloat | None = None
    step_deg: PositiveFloat | None = None
    sigma: PositiveFloat | None = None
    half_width: PositiveFloat | None = None
    step: PositiveFloat | None = None

    @model_validator(mode="after")
    def _one_value(self):
        given = [key for key in NOISE_KEYS if getattr(self, key) is not None]
        if len(given) != 1:
            raise ValueError(f"give exactly one of {', '.join(NOISE_KEYS)}; got {len(given)}")
        if len(set(self.joints)) != len(self.joints):
            raise ValueError(f"joints {list(self.joints)} lists a joint twice")
        return self

    @property
    def key(self) -> str:
        """The value's key (``"sigma_deg"``, ...)."""
        return next(key for key in NOISE_KEYS if getattr(self, key) is not None)


class LimitsSection(BaseModel):
    """``[iso9283.limits]``: datasheet limits ``ap`` and ``rp`` (> 0) in ``unit`` (default the robot's)."""

    model_config = _STRICT

    unit: LengthUnit | None = None
    ap: PositiveFloat | None = None
    rp: PositiveFloat | None = None

    @model_validator(mode="after")
    def _some_limit(self):
        if self.ap is None and self.rp is None:
            raise ValueError("give ap, rp or both")
        return self


def _check_quantiles(values: tuple[float, ...]) -> None:
    if any(not 0.0 < value < 1.0 for value in values):
        raise ValueError(f"quantiles {list(values)} must be in (0, 1)")


class Iso9283Section(BaseModel):
    """``[iso9283]``: an ISO 9283 pose accuracy and repeatability prediction (see the module docstring)."""

    model_config = _STRICT

    robots: Annotated[int, Field(ge=1, le=MAX_ROBOTS)] = 1000
    cycles: Annotated[int, Field(ge=2, le=MAX_CYCLES)] = DEFAULT_CYCLES
    seed: Annotated[int, Field(ge=0, lt=2**63)] = 0
    levels: tuple[Annotated[int, Field(ge=1)], ...] | None = None
    distribution: Distribution | None = None
    k: Annotated[float, Field(gt=0.0, le=100.0, allow_inf_nan=False)] | None = None
    quantiles: Annotated[tuple[FiniteFloat, ...], Field(min_length=1, max_length=20)] = DEFAULT_QUANTILES
    cube: CubeSection
    noise: tuple[NoiseSection, ...] = ()
    limits: LimitsSection | None = None

    @model_validator(mode="after")
    def _check(self):
        _check_quantiles(self.quantiles)
        return self


def limit_in_robot_unit(value: float | None, unit: str | None, robot_unit: str) -> float | None:
    """A limit given in ``unit`` (default the robot's) in the robot's length unit."""
    if value is None:
        return None
    if unit is None or unit == robot_unit:
        return float(value)
    converted = float(value) * METRES_PER_UNIT[unit] / METRES_PER_UNIT[robot_unit]
    return converted if math.isfinite(converted) else math.inf


def iso9283_section(study: StudyFile) -> Iso9283Section:
    """The study's ``[iso9283]`` section; a one-line error for a study without one."""
    section = getattr(study.config, "iso9283", None)
    if section is None:
        raise StudyFileError(f"{study.origin}: the study has no [iso9283] section (see docs/iso9283.md)")
    return section


def iso9283_noise(study: StudyFile, robot: Robot, section: Iso9283Section) -> JointNoise | None:
    """The per-cycle joint noise of ``[[iso9283.noise]]`` (internal units), checked against the robot."""
    if not section.noise:
        return None
    kinds = ["none"] * robot.n_joints
    values = np.zeros(robot.n_joints)
    owner: dict[int, int] = {}
    for index, entry in enumerate(section.noise):
        key = entry.key
        kind, is_angle = NOISE_KEYS[key]
        for joint in entry.joints:
            path = ("iso9283", "noise", index, "joints")
            if joint > robot.n_joints:
                raise study.error(path, f"robot {robot.name!r} has joints 1..{robot.n_joints}; got joint {joint}")
            if joint in owner:
                raise study.error(path, f"joint {joint} already has noise in iso9283.noise[{owner[joint] + 1}]")
            prismatic = bool(robot.prismatic[joint - 1])
            if prismatic == is_angle:
                kind_text = "prismatic" if prismatic else "revolute"
                wanted = [name for name, (_, angle) in NOISE_KEYS.items() if angle != prismatic]
                raise study.error(
                    ("iso9283", "noise", index, key),
                    f"joint {joint} is {kind_text}: its noise takes one of {', '.join(wanted)}",
                )
            owner[joint] = index
            value = float(getattr(entry, key))
            kinds[joint - 1] = kind
            values[joint - 1] = math.radians(value) if is_angle else value
    return JointNoise(tuple(kinds), values)


def iso9283_levels(study: StudyFile, section: Iso9283Section, factors: tuple[ToleranceFactor, ...]) -> tuple[int, ...]:
    """The 1-based tolerance level of each factor (default: each factor's loosest)."""
    if section.levels is None:
        return tuple(factor.levels for factor in factors)
    if len(section.levels) != len(factors):
        raise study.error(
            ("iso9283", "levels"), f"give one level per factor ({len(factors)}); got {len(section.levels)}"
        )
    for index, (level, factor) in enumerate(zip(section.levels, factors, strict=True)):
        if level > factor.levels:
            raise study.error(
                ("iso9283", "levels", index), f"factor {factor.name!r} has levels 1..{factor.levels}; got {level}"
            )
    return tuple(section.levels)


def check_iso9283(study: StudyFile, robot: Robot, factors: tuple[ToleranceFactor, ...]) -> None:
    """Check ``[iso9283]`` against the robot and the factors (no inverse kinematics); a no-op without it."""
    if getattr(study.config, "iso9283", None) is None:
        return
    section = iso9283_section(study)
    iso9283_noise(study, robot, section)
    iso9283_levels(study, section, factors)
