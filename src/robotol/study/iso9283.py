"""Running a study's ``[iso9283]`` section: the test cube, its poses, the unit population and its statistics.

The per-unit deviations come from the study's factors at one tolerance level each (``levels``, default the
loosest), drawn as the Monte Carlo estimator draws them; the per-cycle joint noise from ``[[iso9283.noise]]``.

Public names: ``Iso9283Plan`` (frozen), ``Iso9283StudyResult`` (frozen), ``iso9283_plan(resolved) -> Iso9283Plan``,
``run_iso9283(path_or_config, *, progress=None) -> Iso9283StudyResult``.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from robotol._version import __version__
from robotol.design.iso_cube import CubePoses, TestCube, largest_reachable_cube, solve_cube_poses
from robotol.display import Displayed, frame_from_columns, freeze_arrays
from robotol.errors import RobotolError, StudyFileError
from robotol.evaluate.iso9283 import (
    Iso9283Statistics,
    Iso9283Units,
    JointNoise,
    iso9283_population,
    population_statistics,
)
from robotol.evaluate.poses import joint_poses
from robotol.kinematics import Robot
from robotol.study.config.iso9283_section import (
    Iso9283Section,
    iso9283_levels,
    iso9283_noise,
    iso9283_section,
    limit_in_robot_unit,
)
from robotol.study.config.loader import StudyFile
from robotol.study.config.schema import StudyConfig
from robotol.study.distribution import deviation_distribution
from robotol.study.pipeline import load_study
from robotol.study.resolve import ResolvedStudy, rpy_rotation


@dataclass(frozen=True, eq=False)
class Iso9283Plan:
    """An ``[iso9283]`` section resolved: cube, poses, deviations, noise and limits (robot's length unit)."""

    resolved: ResolvedStudy
    section: Iso9283Section
    cube: CubePoses
    cube_from_box: bool
    levels: tuple[int, ...]
    tolerances: np.ndarray
    distribution: str
    k: float
    noise: JointNoise | None
    ap_limit: float | None
    rp_limit: float | None
    display_unit: str

    def __post_init__(self) -> None:
        freeze_arrays(self)


def _cube(study: StudyFile, robot: Robot, section: Iso9283Section) -> tuple[CubePoses, bool]:
    cube_section = section.cube
    tool = None if cube_section.tool_rpy_deg is None else rpy_rotation(cube_section.tool_rpy_deg)
    try:
        if cube_section.box_low is not None:
            cube = largest_reachable_cube(robot, cube_section.box_low, cube_section.box_high, tool)
        else:
            orientation = np.eye(3) if cube_section.rpy_deg is None else rpy_rotation(cube_section.rpy_deg)
            centre, edge = cube_section.centre, cube_section.edge
            assert centre is not None and edge is not None, "the section holds a box or a centre and an edge"
            cube = TestCube(np.asarray(centre, dtype=float), edge, orientation)
    except StudyFileError:
        raise
    except RobotolError as error:
        raise study.error(("iso9283", "cube"), str(error)) from None
    poses = solve_cube_poses(robot, cube, tool)
    if not poses.reachable:
        raise study.error(("iso9283", "cube"), f"none of the five poses is reachable; {poses.unreachable[0]}")
    return poses, cube_section.box_low is not None


def iso9283_plan(resolved: ResolvedStudy) -> Iso9283Plan:
    """Resolve ``[iso9283]`` of a resolved study: the cube and its poses by inverse kinematics, and the rest."""
    study, robot = resolved.study, resolved.robot
    section = iso9283_section(study)
    noise = iso9283_noise(study, robot, section)
    levels = iso9283_levels(study, section, resolved.factors)
    tolerances = np.array(
        [factor.tolerances[level - 1] for factor, level in zip(resolved.factors, levels, strict=True)], dtype=float
    )
    cube, from_box = _cube(study, robot, section)
    deviations = deviation_distribution(study.config, section)
    limits = section.limits
    unit = limits.unit if limits is not None and limits.unit is not None else robot.length_unit
    ap_limit = None if limits is None else limit_in_robot_unit(limits.ap, limits.unit, robot.length_unit)
    rp_limit = None if limits is None else limit_in_robot_unit(limits.rp, limits.unit, robot.length_unit)
    return Iso9283Plan(
        resolved=resolved,
        section=section,
        cube=cube,
        cube_from_box=from_box,
        levels=levels,
        tolerances=tolerances,
        distribution=deviations.distribution,
        k=deviations.k,
        noise=noise,
        ap_limit=ap_limit,
        rp_limit=rp_limit,
        display_unit=unit,
    )


@dataclass(frozen=True, eq=False, repr=False)
class Iso9283StudyResult(Displayed):
    """The ISO 9283 prediction of a study.

    Attributes
    ----------
    plan : Iso9283Plan
        What was simulated (robot, cube, poses, tolerances, noise, limits).
    pose_names : tuple of str
        The poses evaluated (the reachable ones of P1..P5).
    units : Iso9283Units
        AP, RP and the orientation figures of every unit at every evaluated pose (robot's length unit, radians).
    statistics : Iso9283Statistics
        Their population statistics and the fractions within the limits.
    robotol_version : str
    """

    plan: Iso9283Plan
    pose_names: tuple[str, ...]
    units: Iso9283Units
    statistics: Iso9283Statistics
    robotol_version: str

    @property
    def robot(self) -> Robot:
        """The study's robot."""
        return self.plan.resolved.robot

    @property
    def config(self) -> StudyConfig:
        """The study's validated configuration."""
        return self.plan.resolved.study.config

    def _summary_lines(self) -> list[str]:
        robot = self.robot
        statistics = self.statistics
        lines = [
            f"Iso9283StudyResult {self.config.study.name!r}: robot {robot.name} ({robot.length_unit}), "
            f"{self.units.robots} robots x {len(self.pose_names)} poses ({', '.join(self.pose_names)}), "
            f"{self.units.cycles} cycles",
            *statistics.limit_lines(robot.length_unit),
        ]
        worst = int(np.argmax(statistics.ap_mean))
        lines.append(
            f"  worst pose {self.pose_names[worst]}: AP mean {statistics.ap_mean[worst]:.4g}, RP mean "
            f"{statistics.rp_mean[worst]:.4g} {robot.length_unit}"
        )
        lines.append("  .statistics, .units (per robot); to_frame() per pose; robotol.report for the report")
        return lines

    def to_frame(self) -> Any:
        """One row per evaluated pose: ``pose`` (name), then :meth:`Iso9283Statistics.to_frame`'s columns (AP, RP
        mean, quantiles and maximum in the robot's length unit; ``ap_within``, ``rp_within`` fractions)."""
        columns = {"pose": self.pose_names, **self.statistics.frame_columns()}
        unit = self.robot.length_unit
        units = {name: unit for name in columns if name.startswith(("ap_", "rp_")) and "within" not in name}
        units.update({name: "fraction" for name in ("ap_within", "rp_within") if name in columns})
        return frame_from_columns("Iso9283StudyResult.to_frame", columns, units)


def run_iso9283(
    path_or_config: str | os.PathLike[str] | StudyConfig | StudyFile | ResolvedStudy,
    *,
    progress: Callable[[int, int], None] | None = None,
) -> Iso9283StudyResult:
    """Run the ``[iso9283]`` section of a study.

    Parameters
    ----------
    path_or_config : path, StudyConfig, StudyFile or ResolvedStudy
    progress : callable, optional
        ``progress(done, total)`` in simulated units.

    Raises
    ------
    StudyFileError
        A study without ``[iso9283]``, a problem of the section, or a cube none of whose poses is reachable.
    """
    resolved = path_or_config if isinstance(path_or_config, ResolvedStudy) else load_study(path_or_config)
    plan = iso9283_plan(resolved)
    robot, section, cube = resolved.robot, plan.section, plan.cube
    reached = cube.reachable
    names = tuple(cube.names[index] for index in reached)
    poses = joint_poses(robot, np.stack([solution for solution in cube.joints if solution is not None]), names=names)
    units = iso9283_population(
        robot,
        poses,
        [factor.parameter for factor in resolved.factors],
        plan.tolerances,
        distribution=plan.distribution,
        k=plan.k,
        robots=section.robots,
        noise=plan.noise,
        cycles=section.cycles,
        seed=section.seed,
        progress=progress,
    )
    statistics = population_statistics(
        units, ap_limit=plan.ap_limit, rp_limit=plan.rp_limit, quantiles=section.quantiles
    )
    return Iso9283StudyResult(
        plan=plan, pose_names=names, units=units, statistics=statistics, robotol_version=__version__
    )
