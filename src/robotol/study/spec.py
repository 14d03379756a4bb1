"""The study's ``[spec]`` resolved against its robot and poses: each limit in the response's unit, with its poses.

Position limits are converted from their unit to the robot's length unit; orientation limits are degrees (the
unit of the orientation error). A unit that does not fit the response, a pose name the study does not have, a
limit on a response the study does not measure, or a spec without the Monte Carlo estimator (the population the
yield is counted on) is a located one-line error.

Public names: ``METRES_PER_UNIT``, ``ResponseLimit``, ``resolve_spec(study, robot, poses, responses, estimators)``,
``length_conversion(from_unit, to_unit)``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from robotol.evaluate.poses import NominalPoses
from robotol.options import LENGTH_UNITS, METRES_PER_UNIT, RESPONSES
from robotol.study.config.loader import StudyFile
from robotol.study.config.problems import format_value


def length_conversion(from_unit: str, to_unit: str) -> float:
    """The factor that turns a length in ``from_unit`` into ``to_unit``."""
    return METRES_PER_UNIT[from_unit] / METRES_PER_UNIT[to_unit]


@dataclass(frozen=True, eq=False)
class ResponseLimit:
    """One response's spec.

    Attributes
    ----------
    response : {"position", "orientation"}
    limit : float
        The upper limit in the response's unit (the robot's length unit, or degrees).
    unit : str
        The spec's unit (reports show limits and quantiles in it).
    maximum : float
        The limit as written, in ``unit``.
    per_response_unit : float
        ``unit`` per response unit: a value in the response unit times this is in ``unit``.
    spec_poses : ndarray (P,) bool
        The poses where the limit applies.
    pose_names : tuple of str
        Their names, in pose order.
    """

    response: str
    limit: float
    unit: str
    maximum: float
    per_response_unit: float
    spec_poses: np.ndarray
    pose_names: tuple[str, ...]


def resolve_spec(
    study: StudyFile, robot, poses: NominalPoses, responses: tuple[str, ...], estimators: tuple[str, ...]
) -> tuple[ResponseLimit, ...]:
    """The limits of ``[spec]`` (empty without one), in the order of ``responses``; raises ``StudyFileError``."""
    section = study.config.spec
    if section is None:
        return ()
    if "montecarlo" not in estimators:
        raise study.error(("spec",), "a [spec] needs the Monte Carlo estimator: add [estimators.montecarlo]")
    limits = []
    for response in RESPONSES:
        entry = getattr(section, response)
        if entry is None:
            continue
        if response not in responses:
            raise study.error(
                ("spec", response),
                f"the study does not measure {response} (responses.measure = "
                f"{format_value(study.config.responses.measure)}); remove this limit or measure it",
            )
        unit = entry.unit
        if response == "position":
            unit = robot.length_unit if unit is None else unit
            if unit not in LENGTH_UNITS:
                raise study.error(
                    ("spec", response, "unit"),
                    f"got {format_value(unit)}; a position limit takes a length unit: {', '.join(LENGTH_UNITS)}",
                )
            per_response_unit = length_conversion(robot.length_unit, unit)
        else:
            unit = "deg" if unit is None else unit
            if unit != "deg":
                raise study.error(
                    ("spec", response, "unit"), f'got {format_value(unit)}; an orientation limit is in "deg"'
                )
            per_response_unit = 1.0
        mask = np.ones(poses.count, dtype=bool)
        if entry.poses is not None:
            unknown = [name for name in entry.poses if name not in poses.names]
            if unknown:
                raise study.error(
                    ("spec", response, "poses"),
                    f"no pose named {format_value(unknown[0])}; the poses: {', '.join(poses.names)}",
                )
            mask = np.array([name in entry.poses for name in poses.names])
        limits.append(
            ResponseLimit(
                response=response,
                limit=float(entry.max) / per_response_unit,
                unit=unit,
                maximum=float(entry.max),
                per_response_unit=per_response_unit,
                spec_poses=mask,
                pose_names=tuple(name for name, used in zip(poses.names, mask, strict=True) if used),
            )
        )
    return tuple(limits)
