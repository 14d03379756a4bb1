"""Cross-field checks of a study that need no robot: choices that exclude each other, names that must exist.

Each check raises :class:`robotol.study.config.problems.StudyProblem` at the key path of the offending value; checks
that need the robot or the arrays are in :mod:`robotol.study.resolve`.

Public names: ``check_config``, ``factor_names``, ``parameter_kind``, ``FULL_FACTORIAL``, ``AUTO``,
``RESPONSES_OF_MEASURE``, ``MAX_ANGLE_TOLERANCE_DEG``.
"""

from __future__ import annotations

from collections.abc import Sequence
from itertools import pairwise

from robotol.analysis.terms import interaction_readings
from robotol.kinematics.robot import parameter_is_angle
from robotol.study.config.problems import StudyProblem, format_value
from robotol.study.config.schema import RESPONSE_NAMES, AnalysisOverrideSection, AnalysisSection, StudyConfig

FULL_FACTORIAL = "full-factorial"
RESPONSES_OF_MEASURE = {"position": ("position",), "orientation": ("orientation",), "both": RESPONSE_NAMES}
AUTO = "auto"
ANGLE_KINDS = ("theta", "alpha")
MAX_ANGLE_TOLERANCE_DEG = 180.0
"""An angle tolerance beyond half a turn means nothing (the deviation wraps around)."""


def parameter_kind(parameter: str) -> str:
    """``"theta3"`` -> ``"theta"``, ``"elbow.yaw_deg"`` -> ``"yaw_deg"`` (the schema has checked the pattern)."""
    if "." in parameter:
        return parameter.rpartition(".")[2]
    return parameter.rstrip("0123456789")


def factor_names(config: StudyConfig) -> tuple[str, ...]:
    """The display name of every factor (its ``name``, default its ``parameter``)."""
    return tuple(factor.name or factor.parameter for factor in config.factors)


def check_config(config: StudyConfig) -> None:
    """Run every robot-independent cross-field check; raises :class:`StudyProblem` at the first failure."""
    _check_robot(config)
    _check_poses(config)
    _check_factors(config)
    _check_design(config)
    _check_estimators(config)
    _check_analysis(config)


def _check_robot(config: StudyConfig) -> None:
    robot = config.robot
    given = [key for key in ("builtin", "file", "inline", "urdf") if getattr(robot, key) is not None]
    if len(given) != 1:
        detail = "none is given" if not given else f"got {', '.join(given)}"
        raise StudyProblem(("robot",), f"give exactly one of builtin, file, inline or urdf; {detail}")
    if robot.urdf is None:
        for key in ("base_link", "tip_link", "tool", "length_unit"):
            if getattr(robot, key) is not None:
                raise StudyProblem(("robot", key), f"applies to a URDF robot (urdf = ...) only; got {given[0]}")


def _check_poses(config: StudyConfig) -> None:
    seen: dict[str, int] = {}
    for index, pose in enumerate(config.poses):
        path = ("poses", index)
        has_joints = pose.joints_deg is not None
        has_target = pose.position is not None
        if has_joints == has_target:
            detail = "both are given" if has_joints else "neither is given"
            raise StudyProblem(path, f"give exactly one of joints_deg or position (a Cartesian target); {detail}")
        if pose.joints_deg is not None:
            for key in ("rpy_deg", "rotation", "initial_deg"):
                if getattr(pose, key) is not None:
                    raise StudyProblem((*path, key), "applies to a Cartesian target (position) only, not to joints_deg")
            if len(pose.joints_deg) == 0:
                raise StudyProblem((*path, "joints_deg"), "is empty; give one value per joint")
        elif pose.rpy_deg is not None and pose.rotation is not None:
            raise StudyProblem((*path, "rotation"), "give the target orientation once: rpy_deg or rotation, not both")
        if pose.name is not None:
            if pose.name in seen:
                raise StudyProblem(
                    (*path, "name"), f"got {format_value(pose.name)}; already the name of pose {seen[pose.name] + 1}"
                )
            seen[pose.name] = index


def _check_factors(config: StudyConfig) -> None:
    parameters: dict[str, int] = {}
    names: dict[str, int] = {}
    for index, factor in enumerate(config.factors):
        path = ("factors", index)
        is_angle = parameter_is_angle(factor.parameter)
        if factor.parameter in parameters:
            raise StudyProblem(
                (*path, "parameter"),
                f"got {format_value(factor.parameter)}; duplicate factor: "
                f"already factor {parameters[factor.parameter] + 1}",
            )
        parameters[factor.parameter] = index
        if (factor.tolerances_deg is None) == (factor.tolerances is None):
            detail = "both are given" if factor.tolerances_deg is not None else "neither is given"
            wanted = "tolerances_deg (degrees)" if is_angle else "tolerances (the robot's length unit)"
            raise StudyProblem(path, f"give {wanted} for {factor.parameter}; {detail}")
        if is_angle and factor.tolerances is not None:
            raise StudyProblem(
                (*path, "tolerances"),
                f"{factor.parameter} is an angle: give its tolerances in degrees as tolerances_deg",
            )
        if not is_angle and factor.tolerances_deg is not None:
            raise StudyProblem(
                (*path, "tolerances_deg"),
                f"{factor.parameter} is a length: give its tolerances in the robot's length unit as tolerances",
            )
        if is_angle and factor.unit is not None:
            raise StudyProblem((*path, "unit"), f"{factor.parameter} is an angle; tolerances_deg are in degrees")
        key = "tolerances_deg" if is_angle else "tolerances"
        values = factor.tolerances_deg if is_angle else factor.tolerances
        assert values is not None, "the checks above leave exactly the key that fits the parameter"
        if len(values) < 2:
            raise StudyProblem(
                (*path, key), f"got {format_value(values)}; a factor needs at least two candidate tolerances"
            )
        if len(set(values)) != len(values):
            raise StudyProblem((*path, key), f"got {format_value(values)}; the candidate tolerances must differ")
        # Level 1 is the tightest and the last level the loosest: reference_case = "loosest", the all-loose set of
        # the tightening choices and the paper's case numbers all read the levels in that order.
        if any(later <= earlier for earlier, later in pairwise(values)):
            raise StudyProblem(
                (*path, key),
                f"got {format_value(values)}; tolerances must be listed tightest first (increasing: level 1 is the "
                "tightest, the last level the loosest)",
            )
        if is_angle:
            for position, value in enumerate(values):
                if value > MAX_ANGLE_TOLERANCE_DEG:
                    raise StudyProblem(
                        (*path, key, position),
                        f"got {format_value(value)}; an angle tolerance is at most {MAX_ANGLE_TOLERANCE_DEG:g} deg",
                    )
        name = factor.name or factor.parameter
        clash = names.get(name)
        if clash is not None:
            raise StudyProblem(
                (*path, "name" if factor.name else "parameter"),
                f"got {format_value(name)}; already the name of factor {clash + 1}",
            )
        names[name] = index
    # A display name must not read as an interaction of other factors: a pooled term written "theta1xtheta2" could
    # then mean two things, and so could the report's term names (the ANOVA itself works on typed terms).
    all_names = factor_names(config)
    for index, name in enumerate(all_names):
        others = [other for position, other in enumerate(all_names) if position != index]
        readings = interaction_readings(name, others)
        if readings:
            key = "name" if config.factors[index].name else "parameter"
            raise StudyProblem(
                ("factors", index, key),
                f"got {format_value(name)}; it reads as the interaction {' x '.join(readings[0])} of other factors; "
                "choose a name that is not other factors' names joined with 'x'",
            )
    # A display name must not be another factor's parameter: "theta1" would then mean two factors.
    for index, factor in enumerate(config.factors):
        if factor.name and factor.name != factor.parameter and factor.name in parameters:
            raise StudyProblem(
                ("factors", index, "name"),
                f"got {format_value(factor.name)}; that is the parameter of factor {parameters[factor.name] + 1}",
            )


def _check_pairs(pairs: Sequence[tuple[str, str]], path: tuple[str, ...], names: Sequence[str]) -> None:
    seen: set[frozenset[str]] = set()
    for index, pair in enumerate(pairs):
        for position, name in enumerate(pair):
            if name not in names:
                raise StudyProblem(
                    (*path, index, position), f"got {format_value(name)}; not a factor (factors: {', '.join(names)})"
                )
        if pair[0] == pair[1]:
            raise StudyProblem((*path, index), f"got {format_value(list(pair))}; an interaction needs two factors")
        key = frozenset(pair)
        if key in seen:
            raise StudyProblem((*path, index), f"got {format_value(list(pair))}; this interaction is listed twice")
        seen.add(key)


def _check_columns(columns: Sequence[int] | None, path: tuple[str, ...], factors: int) -> None:
    if columns is None:
        return
    if len(columns) != len(set(columns)):
        raise StudyProblem(path, f"got {format_value(columns)}; columns must be distinct")
    if len(columns) != factors:
        raise StudyProblem(path, f"got {len(columns)} columns {format_value(columns)}; give one per factor ({factors})")


def _check_design(config: StudyConfig) -> None:
    names = factor_names(config)
    inner = config.design.inner
    if inner.array in (FULL_FACTORIAL, AUTO) and inner.columns is not None:
        raise StudyProblem(
            ("design", "inner", "columns"), f"columns apply to a named orthogonal array, not {inner.array!r}"
        )
    if inner.array != AUTO and inner.search_limit is not None:
        raise StudyProblem(
            ("design", "inner", "search_limit"), f'applies to array = "auto" (the array search), not {inner.array!r}'
        )
    _check_columns(inner.columns, ("design", "inner", "columns"), len(names))
    _check_pairs(inner.interactions, ("design", "inner", "interactions"), names)
    outer = config.design.outer
    if outer.array == AUTO and outer.columns is not None:
        raise StudyProblem(("design", "outer", "columns"), 'columns need a named outer array, not array = "auto"')
    _check_columns(outer.columns, ("design", "outer", "columns"), len(names))


def _check_estimators(config: StudyConfig) -> None:
    if not config.estimators.enabled():
        raise StudyProblem(
            ("estimators",),
            "runs no estimator; add at least one of [estimators.taguchi], [estimators.montecarlo], "
            "[estimators.analytic]",
        )


def _check_analysis(config: StudyConfig) -> None:
    analysis = config.analysis
    names = factor_names(config)
    enabled = config.estimators.enabled()
    measured = RESPONSES_OF_MEASURE[config.responses.measure]
    tables: list[tuple[tuple[str, ...], AnalysisSection | AnalysisOverrideSection]] = [(("analysis",), analysis)]
    for response in RESPONSE_NAMES:
        override = analysis.override(response)
        if override is None:
            continue
        if response not in measured:
            raise StudyProblem(
                ("analysis", response),
                f"analyses the {response} response, which [responses] measure = "
                f"{format_value(config.responses.measure)} does not study (studied: {', '.join(measured)})",
            )
        tables.append((("analysis", response), override))
    for path, table in tables:
        if table.estimator is not None and table.estimator not in enabled:
            raise StudyProblem(
                (*path, "estimator"),
                f"got {format_value(table.estimator)}; not run by [estimators] (run: {', '.join(enabled)})",
            )
        if table.interactions is not None:
            _check_pairs(table.interactions, (*path, "interactions"), names)
