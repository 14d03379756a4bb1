"""Resolving a validated study against its robot and arrays: every object the pipeline needs, checked up front.

Resolution loads the robot, solves Cartesian targets by inverse kinematics, builds the tolerance factors, the
inner design and the outer noise plan, and dry-runs the analysis structure (ANOVA terms, pooling, reference case),
so that ``robotol validate`` finds every problem a run would meet before any heavy work. Each failure is a
one-line :class:`robotol.errors.StudyFileError` at the key that caused it.

Public names: ``ResolvedStudy`` (frozen), ``resolve_study(study) -> ResolvedStudy``, ``rpy_rotation``,
``inner_placement(study, inner) -> Placement``.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from robotol.analysis import anova_model, loosest_case
from robotol.analysis.identifiability import Identifiability, identifiability
from robotol.design.assignment import DEFAULT_SEARCH_LIMIT, SearchLimitError, choose_array
from robotol.design.catalogue import get_array
from robotol.design.factors import ToleranceFactor, parameter_flat_indices, tolerance_factor
from robotol.design.inner import InnerDesign, inner_design
from robotol.design.noise import NoisePlan, noise_plan
from robotol.design.resolution import Placement, PlacementMethod, describe_placement, place_factors
from robotol.errors import RobotFileError, RobotolError, StudyFileError
from robotol.evaluate.poses import NominalPoses, joint_poses
from robotol.kinematics import Robot, load_robot, load_urdf, robot_from_mapping
from robotol.kinematics.inverse import inverse_kinematics, length_scale
from robotol.kinematics.metrics import rotation_from_rpy, rpy_angles
from robotol.study.config.checks import AUTO, FULL_FACTORIAL, RESPONSES_OF_MEASURE, factor_names, parameter_kind
from robotol.study.config.iso9283_section import check_iso9283
from robotol.study.config.loader import StudyFile
from robotol.study.config.problems import format_value
from robotol.study.config.schema import AnalysisSection, ReferenceCase
from robotol.study.pose_sets import ResolvedPoseSet, resolve_pose_sets
from robotol.study.rpy_check import rpy_inflation_of_poses
from robotol.study.spec import ResponseLimit, resolve_spec

MIN_RELATIVE_TOLERANCE = 1e-12
"""Smallest tolerance relative to the arm's size (a length tolerance over the reach bound, an angle tolerance in
radians): about 4500 float64 steps, so the pose errors keep three significant digits through the round-off."""
INLINE_ORIGIN = "robot.inline"


@dataclass(frozen=True)
class AnalysisPlan:
    """How one response is analysed: ``[analysis]`` merged with ``[analysis.<response>]``, resolved.

    Attributes
    ----------
    response : {"position", "orientation"}
    settings : AnalysisSection
        The merged keys (no per-response tables of its own).
    estimator : str
        The estimator whose S/N this response's headline analysis uses.
    reference_case : int
        0-based reference case of the improvements.
    interactions : tuple of tuple of str
        ANOVA interactions: those the inner design keeps free, then the response's ``interactions``.
    """

    response: str
    settings: AnalysisSection
    estimator: str
    reference_case: int
    interactions: tuple[tuple[str, str], ...]


@dataclass(frozen=True, eq=False)
class ResolvedStudy:
    """A study with its robot, poses, factors and designs built and checked.

    Attributes
    ----------
    study : StudyFile
        The validated study (config, origin, text, hash).
    robot : Robot
    poses : NominalPoses
        P nominal poses (joints in radians / length unit), with their names.
    pose_sources : tuple of str
        ``"joints"`` or ``"target"`` per pose (a target was solved by inverse kinematics).
    factors : tuple of ToleranceFactor
        The F factors, in file order; ``name`` is the display name.
    inner : InnerDesign
        The tolerance cases (cases, F).
    noise : NoisePlan
        The outer array of the Taguchi estimator.
    responses : tuple of str
        ``"position"`` and/or ``"orientation"``.
    estimators : tuple of str
        Estimators to run, in the order taguchi, montecarlo, analytic.
    analysis_estimator : str
        The estimator whose S/N the analysis uses (top-level ``[analysis]``).
    reference_case : int
        0-based index of the reference case of the improvements (top-level ``[analysis]``).
    interactions : tuple of tuple of str
        ANOVA interactions as pairs of factor names (top-level ``[analysis]``).
    analysis_plans : tuple of AnalysisPlan
        One per response, in the order of ``responses``: the settings each response is analysed with.
    inner_placement : Placement or None
        The inner design's alias structure and repeated runs (:func:`inner_placement`).
    rpy_inflation : ndarray (P,) or None
        When orientation is measured with ``"rpy"``: how much that metric overstates the rotation at each pose
        (:func:`robotol.study.rpy_check.rpy_inflation_of_poses`); None otherwise.
    spec_limits : tuple of ResponseLimit
        The ``[spec]`` limits, one per response with a limit (:mod:`robotol.study.spec`); empty without one.
    pose_sets : tuple of ResolvedPoseSet
        The ``[[pose_sets]]``, generated; their poses follow the ``[[poses]]`` in ``poses``, set by set.
    workspace_case : int or None
        0-based case of ``[workspace] case`` (``None``: each response's reference case).
    identifiability : Identifiability or None
        Factors with no first-order effect, or redundant, over the study's poses and responses.
    """

    study: StudyFile
    robot: Robot
    poses: NominalPoses
    pose_sources: tuple[str, ...]
    factors: tuple[ToleranceFactor, ...]
    inner: InnerDesign
    noise: NoisePlan
    responses: tuple[str, ...]
    estimators: tuple[str, ...]
    analysis_estimator: str
    reference_case: int
    interactions: tuple[tuple[str, str], ...]
    analysis_plans: tuple[AnalysisPlan, ...] = ()
    inner_placement: Placement | None = None
    rpy_inflation: np.ndarray | None = None
    spec_limits: tuple[ResponseLimit, ...] = ()
    pose_sets: tuple[ResolvedPoseSet, ...] = ()
    workspace_case: int | None = None
    identifiability: Identifiability | None = None

    @property
    def factor_names(self) -> tuple[str, ...]:
        """Display names of the factors."""
        return tuple(factor.name for factor in self.factors)

    @property
    def nominal_rpy_deg(self) -> np.ndarray:
        """Nominal roll, pitch, yaw (phi, Gamma, psi of Rz Ry Rx) of the poses, degrees, (P, 3)."""
        return np.degrees(rpy_angles(np.asarray(self.poses.rotation)))

    def spec_limit(self, response: str) -> ResponseLimit | None:
        """The ``[spec]`` limit of ``response``, or ``None``."""
        return next((item for item in self.spec_limits if item.response == response), None)

    @property
    def factor_labels(self) -> dict[str, str]:
        """Per factor parameter, its display name, with the parameter in parentheses when they differ."""
        return factor_labels(self.factors)

    def analysis_plan(self, response: str) -> AnalysisPlan:
        """The :class:`AnalysisPlan` of ``response``; raises :class:`RobotolError` listing the studied responses."""
        for plan in self.analysis_plans:
            if plan.response == response:
                return plan
        raise RobotolError(f"response {response!r} is not studied; studied: {', '.join(self.responses)}")


def rpy_rotation(rpy_deg: tuple[float, float, float]) -> np.ndarray:
    """The rotation ``Rz(phi) Ry(Gamma) Rx(psi)`` (3, 3) of roll-pitch-yaw angles in degrees (the paper's RPY)."""
    return rotation_from_rpy(*(math.radians(value) for value in rpy_deg))


def resolve_study(study: StudyFile) -> ResolvedStudy:
    """Build and check everything the pipeline needs; raises a located :class:`StudyFileError` on any problem."""
    config = study.config
    robot = _robot(study)
    poses, sources, pose_sets = _poses(study, robot)
    factors = _factors(study, robot)
    inner = _inner(study, factors)
    noise = _noise(study, len(factors))
    estimators = config.estimators.enabled()
    analysis_estimator = config.analysis.estimator or estimators[0]
    responses = RESPONSES_OF_MEASURE[config.responses.measure]
    plans = tuple(_analysis_plan(study, inner, response, analysis_estimator) for response in responses)
    reference = _reference_case(study, inner, ("analysis", "reference_case"), config.analysis.reference_case)
    interactions = _anova_interactions(config, config.analysis)
    _check_optimize(study, factors)
    check_iso9283(study, robot, factors)
    spec_limits = resolve_spec(study, robot, poses, responses, estimators)
    workspace_case = _workspace(study, robot, inner)
    return ResolvedStudy(
        study=study,
        robot=robot,
        poses=poses,
        pose_sources=sources,
        factors=factors,
        inner=inner,
        noise=noise,
        responses=responses,
        estimators=estimators,
        analysis_estimator=analysis_estimator,
        reference_case=reference,
        interactions=interactions,
        analysis_plans=plans,
        inner_placement=inner_placement(study, inner),
        rpy_inflation=(
            rpy_inflation_of_poses(robot, poses, factors, noise)
            if "orientation" in responses and config.responses.orientation_metric == "rpy"
            else None
        ),
        spec_limits=spec_limits,
        pose_sets=pose_sets,
        workspace_case=workspace_case,
        identifiability=identifiability(robot, [factor.parameter for factor in factors], poses, responses),
    )


def factor_labels(factors) -> dict[str, str]:
    """Per factor parameter, its display name, with the parameter in parentheses when they differ."""
    return {
        factor.parameter: factor.name if factor.name == factor.parameter else f"{factor.name} ({factor.parameter})"
        for factor in factors
    }


def _analysis_plan(study: StudyFile, inner: InnerDesign, response: str, default_estimator: str) -> AnalysisPlan:
    analysis = study.config.analysis
    settings = analysis.for_response(response)
    reference = _reference_case(study, inner, analysis.source_of(response, "reference_case"), settings.reference_case)
    interactions = _anova_interactions(study.config, settings)
    _check_analysis_model(study, inner, interactions, response)
    return AnalysisPlan(
        response=response,
        settings=settings,
        estimator=settings.estimator or default_estimator,
        reference_case=reference,
        interactions=interactions,
    )


def _anova_interactions(config, settings: AnalysisSection) -> tuple[tuple[str, str], ...]:
    """The interactions the ANOVA fits: those the inner design keeps free, then any more from the analysis."""
    pairs: list[tuple[str, str]] = []
    for first, second in (*config.design.inner.interactions, *settings.interactions):
        if (first, second) not in pairs and (second, first) not in pairs:
            pairs.append((first, second))
    return tuple(pairs)


def _robot(study: StudyFile) -> Robot:
    section = study.config.robot
    key = next(key for key in ("builtin", "file", "urdf", "inline") if getattr(section, key) is not None)
    try:
        if section.builtin is not None:
            if "/" in section.builtin or "\\" in section.builtin or section.builtin.endswith(".toml"):
                raise study.error(("robot", "builtin"), f"got {format_value(section.builtin)}; use file = for a path")
            robot = load_robot(section.builtin)
        elif section.file is not None:
            path = Path(section.file)
            if not path.is_absolute():
                path = study.base_directory / path
            robot = load_robot(path)
        elif section.urdf is not None:
            robot = _urdf_robot(study, section)
        else:
            assert section.inline is not None, "the robot section holds exactly one of its four keys"
            robot = robot_from_mapping(section.inline, origin=INLINE_ORIGIN)
    except StudyFileError:
        raise
    except RobotolError as error:
        if (
            key == "inline"
            and isinstance(error, RobotFileError)
            and error.key_path is not None
            and error.reason is not None
        ):
            # Located at the inline key itself (file line and robot.inline.links[2].a), as the study's own keys are.
            raise study.error(("robot", "inline", *error.key_path), error.reason) from None
        # The located error names the file and robot.inline once; the robot reader's own origin would repeat them.
        message = str(error).removeprefix(f"{INLINE_ORIGIN}: ")
        raise study.error(("robot", key), message) from None
    return robot


def _urdf_robot(study: StudyFile, section) -> Robot:
    path = Path(section.urdf)
    if not path.is_absolute():
        path = study.base_directory / path
    tool = None
    if section.tool is not None:
        tool = np.eye(4)
        tool[:3, :3] = rotation_from_rpy(*np.radians(section.tool.rpy_deg))
        tool[:3, 3] = section.tool.xyz
    return load_urdf(
        path, base_link=section.base_link, tip_link=section.tip_link, tool=tool, length_unit=section.length_unit or "m"
    )


def _joint_values(
    study: StudyFile, robot: Robot, path: tuple[str | int, ...], values_deg: tuple[float, ...]
) -> np.ndarray:
    """Joint values (n,) in radians / length unit from a pose's degrees; one value per joint or a located error."""
    if len(values_deg) != robot.n_joints:
        raise study.error(path, f"has {len(values_deg)} values; robot {robot.name!r} has {robot.n_joints} joints")
    return robot.joints_from_degrees(values_deg)


def _check_joint_limits(
    study: StudyFile,
    robot: Robot,
    path: tuple[str | int, ...],
    pose_name: str,
    values_deg: tuple[float, ...],
    values: np.ndarray,
) -> None:
    """Refuse a nominal joint value outside the robot's joint limits (the estimators would study a pose the arm
    cannot take)."""
    outside = robot.joints_outside_limits(values)
    if outside.size == 0:
        return
    index = int(outside[0])
    low, high = robot.joint_limits[index]
    unit = robot.length_unit if robot.prismatic[index] else "deg"
    if not robot.prismatic[index]:
        low, high = math.degrees(low), math.degrees(high)
    raise study.error(
        (*path, index),
        f"pose {pose_name!r}, joint {index + 1}: got {format_value(values_deg[index])} {unit}, outside the joint "
        f"limits [{low:.10g}, {high:.10g}] {unit} of robot {robot.name!r}",
    )


def _poses(study: StudyFile, robot: Robot) -> tuple[NominalPoses, tuple[str, ...], tuple[ResolvedPoseSet, ...]]:
    joints = []
    sources = []
    names = []
    for index, pose in enumerate(study.config.poses):
        path = ("poses", index)
        name = pose.name or f"pose{index + 1}"
        names.append(name)
        if pose.joints_deg is not None:
            values = _joint_values(study, robot, (*path, "joints_deg"), pose.joints_deg)
            _check_joint_limits(study, robot, (*path, "joints_deg"), name, pose.joints_deg, values)
            joints.append(values)
            sources.append("joints")
            continue
        initial = None
        if pose.initial_deg is not None:
            initial = _joint_values(study, robot, (*path, "initial_deg"), pose.initial_deg)
        rotation = None
        if pose.rpy_deg is not None:
            rotation = rpy_rotation(pose.rpy_deg)
        elif pose.rotation is not None:
            rotation = np.array(pose.rotation, dtype=float)
        try:
            solution = inverse_kinematics(robot, np.array(pose.position), rotation, initial=initial)
        except RobotolError as error:
            what = "position" if rotation is None else "position and orientation"
            raise study.error((*path, "position"), f"target ({what}) of pose {name!r}: {error}") from None
        joints.append(np.asarray(solution, dtype=float))
        sources.append("target")
    pose_sets = resolve_pose_sets(study, robot, tuple(names))
    for pose_set in pose_sets:
        joints.extend(pose_set.joints)
        names.extend(pose_set.names)
        sources.extend(["joints" if pose_set.space == "joint" else "target"] * pose_set.count)
    if not joints:
        raise study.error(("poses",), "the study has no poses: give [[poses]] entries, [[pose_sets]], or both")
    try:
        poses = joint_poses(robot, np.stack(joints), names=names)
    except RobotolError as error:
        raise study.error(("poses",), str(error)) from None
    return poses, tuple(sources), pose_sets


def _check_length_tolerances(
    study: StudyFile, robot: Robot, path: tuple[str | int, ...], tolerances: tuple[float, ...]
) -> None:
    """A length tolerance must be smaller than the arm's reach bound: a deviation the size of the whole arm is no
    tolerance, and near the float range the position errors and their squares overflow."""
    reach = length_scale(robot)
    for position, value in enumerate(tolerances):
        if value >= reach:
            raise study.error(
                (*path, position),
                f"got {format_value(value)}; a length tolerance must be smaller than the reach bound of robot "
                f"{robot.name!r}, {reach:.6g} {robot.length_unit} (the sum of its |d|, |a|, prismatic ranges and "
                "base and tool offsets)",
            )


def _check_representable_tolerances(
    study: StudyFile, robot: Robot, path: tuple[str | int, ...], tolerances: tuple[float, ...], *, is_angle: bool
) -> None:
    """A tolerance must be large enough for its pose errors to be represented: the estimators perturb positions of
    the arm's size, and a deviation below about 1e-16 of it vanishes in round-off (far below, its square underflows
    to zero), so the S/N would come out infinite at the end of the run."""
    reach = length_scale(robot)
    if is_angle:
        bound, unit, what = math.degrees(MIN_RELATIVE_TOLERANCE), "deg", "an angle tolerance"
    else:
        bound, unit, what = MIN_RELATIVE_TOLERANCE * reach, robot.length_unit, "a length tolerance"
    for position, value in enumerate(tolerances):
        if value < bound:
            scale = (
                f"{MIN_RELATIVE_TOLERANCE:g} rad"
                if is_angle
                else f"{MIN_RELATIVE_TOLERANCE:g} of the reach bound {reach:.6g} {robot.length_unit}"
            )
            raise study.error(
                (*path, position),
                f"got {format_value(value)}; {what} must be at least {bound:.3g} {unit} ({scale}) for robot "
                f"{robot.name!r}: smaller deviations vanish in the round-off of the computed poses",
            )


def _factors(study: StudyFile, robot: Robot) -> tuple[ToleranceFactor, ...]:
    factors = []
    valid = robot.parameter_names()
    for index, section in enumerate(study.config.factors):
        path = ("factors", index)
        if "." in section.parameter:
            # A URDF joint's or a frame's parameter: the robot's own names decide.
            try:
                parameter_flat_indices(robot, [section.parameter])
            except RobotolError as error:
                raise study.error((*path, "parameter"), str(error)) from None
        elif robot.convention == "urdf":
            raise study.error(
                (*path, "parameter"),
                f"got {format_value(section.parameter)}; robot {robot.name!r} is a URDF chain: its parameters are "
                f"named after its joints ({', '.join(robot.joint_names)}), e.g. {robot.parameter_names()[6]}",
            )
        elif int(section.parameter[len(parameter_kind(section.parameter)) :]) > robot.n_joints:
            raise study.error(
                (*path, "parameter"),
                f"got {format_value(section.parameter)}; robot {robot.name!r} has links 1..{robot.n_joints} "
                f"(parameters {valid[0]} .. {valid[-1]})",
            )
        if section.unit is not None and section.unit != robot.length_unit:
            raise study.error(
                (*path, "unit"),
                f"got {format_value(section.unit)}; robot {robot.name!r} is in {robot.length_unit!r}, and tolerances "
                "are not converted: give them in that unit",
            )
        values = section.tolerances_deg if section.tolerances_deg is not None else section.tolerances
        assert values is not None, "check_config requires exactly one of tolerances and tolerances_deg"
        if section.tolerances is not None:
            _check_length_tolerances(study, robot, (*path, "tolerances"), section.tolerances)
        key = "tolerances" if section.tolerances is not None else "tolerances_deg"
        _check_representable_tolerances(study, robot, (*path, key), values, is_angle=key == "tolerances_deg")
        try:
            factors.append(
                tolerance_factor(section.parameter, values, name=section.name or section.parameter, degrees=True)
            )
        except RobotolError as error:
            raise study.error(path, str(error)) from None
    return tuple(factors)


def _inner(study: StudyFile, factors: tuple[ToleranceFactor, ...]) -> InnerDesign:
    section = study.config.design.inner
    path = ("design", "inner")
    if section.array == AUTO:
        return _inner_auto(study, factors)
    try:
        if section.array == FULL_FACTORIAL:
            return inner_design(factors)
        array = get_array(section.array)
    except RobotolError as error:
        raise study.error((*path, "array"), f'{error} (or "{FULL_FACTORIAL}")') from None
    if array.columns < len(factors):
        raise study.error(
            (*path, "array"),
            f"got {format_value(section.array)}; {array.name} has {array.columns} columns but the study has "
            f"{len(factors)} factors: choose a larger array",
        )
    columns = None if section.columns is None else [column - 1 for column in section.columns]
    if columns is not None:
        for position, column in enumerate(columns):
            if column >= array.columns:
                raise study.error(
                    (*path, "columns", position),
                    f"got {column + 1}; {array.name} has columns 1..{array.columns}",
                )
    else:
        # The named array itself (not only when it is the smallest that fits): requested interactions clear, then
        # the fewest main-effect/2fi and 2fi/2fi aliasings (robotol.design.resolution). The first columns 1, 2, 3,
        # ... would repeat runs and alias main effects with interactions (7 factors on L16 columns 1-7).
        try:
            placement = place_factors(
                array,
                [factor.levels for factor in factors],
                _interaction_pairs(study, factors),
                names=[factor.name for factor in factors],
            )
        except RobotolError as error:
            key = (*path, "interactions") if section.interactions else (*path, "array")
            raise study.error(key, f"{error} (or give design.inner.columns)") from None
        columns = list(placement.columns)
    try:
        return inner_design(factors, array=array, columns=columns)
    except RobotolError as error:
        raise study.error((*path, "columns" if columns is not None else "array"), str(error)) from None


def _interaction_pairs(study: StudyFile, factors: tuple[ToleranceFactor, ...]) -> list[tuple[int, int]]:
    names = [factor.name for factor in factors]
    return [(names.index(first), names.index(second)) for first, second in study.config.design.inner.interactions]


def inner_placement(study: StudyFile, inner: InnerDesign) -> Placement:
    """The alias structure and repeated runs of the study's inner design, with how its columns were chosen.

    A full factorial has no aliases and no repeated runs by construction: describing them would cost time and
    memory growing with 4^F (minutes and gigabytes at 18 factors) to find nothing, so it is not described.
    The catalogue's orthogonal arrays (at most 81 runs) keep the description small.
    """
    section = study.config.design.inner
    if section.array == FULL_FACTORIAL:
        pairs = tuple(_interaction_pairs(study, inner.factors))
        return Placement(
            array=inner.array,
            columns=tuple(int(column) for column in inner.columns),
            interactions=pairs,
            interaction_columns=tuple(() for _ in pairs),
            aliases=(),
            main_effect_aliasings=0,
            interaction_aliasings=0,
            resolution=None,
            resolution_exact=True,
            duplicate_runs=0,
            method="full-factorial",
        )
    placement = describe_placement(
        inner.array, inner.columns, _interaction_pairs(study, inner.factors), names=inner.factor_names
    )
    method: PlacementMethod
    if section.array == AUTO:
        method = "smallest"
    elif section.columns is not None:
        method = "given"
    else:
        interactions = _interaction_pairs(study, inner.factors)
        method = place_factors(inner.array, [factor.levels for factor in inner.factors], interactions).method
    return dataclasses.replace(placement, method=method)


def _assignment(study: StudyFile, factors: tuple[ToleranceFactor, ...]):
    pairs = _interaction_pairs(study, factors)
    limit = study.config.design.inner.search_limit or DEFAULT_SEARCH_LIMIT
    try:
        return choose_array([factor.levels for factor in factors], pairs, search_limit=limit)
    except SearchLimitError as error:
        raise study.error(
            ("design", "inner", "array"),
            f"{error.problem}; raise it with the key search_limit in [design.inner] (now {error.limit}, e.g. "
            f"search_limit = {error.limit * 10}), as robotol arrays choose --search-limit does",
        ) from None
    except RobotolError as error:
        raise study.error(("design", "inner", "array"), str(error)) from None


def _inner_auto(study: StudyFile, factors: tuple[ToleranceFactor, ...]) -> InnerDesign:
    """The smallest catalogue array that holds the factors and keeps the requested interactions estimable."""
    assignment = _assignment(study, factors)
    unusual = [placement for placement in assignment.factors if placement.kind != "column"]
    if unusual:
        raise study.error(
            ("design", "inner", "array"),
            f"the smallest fitting array {assignment.array.name} needs a {unusual[0].kind} column for factor "
            f"{factors[unusual[0].factor].name!r}, which study files do not support; name an array and its columns",
        )
    columns = [placement.columns[0] for placement in assignment.factors]
    try:
        return inner_design(factors, array=assignment.array, columns=columns)
    except RobotolError as error:
        raise study.error(("design", "inner", "array"), str(error)) from None


def _noise(study: StudyFile, count: int) -> NoisePlan:
    section = study.config.design.outer
    path = ("design", "outer")
    if section.array == "auto":
        try:
            return noise_plan(count, levels=section.levels)
        except RobotolError as error:
            raise study.error((*path, "array"), str(error)) from None
    try:
        array = get_array(section.array)
    except RobotolError as error:
        raise study.error((*path, "array"), f'{error} (or "auto")') from None
    columns = None if section.columns is None else [column - 1 for column in section.columns]
    if columns is not None:
        for position, column in enumerate(columns):
            if column >= array.columns:
                raise study.error(
                    (*path, "columns", position), f"got {column + 1}; {array.name} has columns 1..{array.columns}"
                )
    try:
        return noise_plan(count, array=array, columns=columns, levels=section.levels)
    except RobotolError as error:
        raise study.error((*path, "columns" if columns is not None else "array"), str(error)) from None


def _reference_case(study: StudyFile, inner: InnerDesign, path: tuple[str, ...], value: ReferenceCase) -> int:
    """0-based reference case: a given case number, or the loosest case (``path`` is the key that set it).

    The loosest case has every factor at its last (loosest) tolerance; an orthogonal array may have no such
    case, and then it is the first case with the most factors at their loosest tolerance.
    """
    if value == "loosest":
        try:
            return loosest_case(inner.levels)
        except RobotolError:
            loosest = np.asarray(inner.levels) == np.array([factor.levels - 1 for factor in inner.factors])
            return int(np.argmax(loosest.sum(axis=1)))
    if value > inner.cases:
        raise study.error(path, f"got {value}; the inner design has cases 1..{inner.cases}")
    return value - 1


def _check_analysis_model(
    study: StudyFile, inner: InnerDesign, interactions: tuple[tuple[str, str], ...], response: str
) -> None:
    """Build the ANOVA model of ``response`` from the design alone, so aliased or unknown pooled terms fail at load."""
    analysis = study.config.analysis
    settings = analysis.for_response(response)
    names = factor_names(study.config)
    design_pairs = [list(pair) for pair in study.config.design.inner.interactions]
    full_factorial = study.config.design.inner.array == FULL_FACTORIAL
    # A full factorial fits every main effect and two-factor interaction: only the pooling can fail there, and
    # each model of a large one costs time.
    if not full_factorial:
        _check_fits(study, inner, names, design_pairs, settings, response)
    if not settings.pool:
        return
    pool_path = analysis.source_of(response, "pool")
    model = [list(pair) for pair in interactions]
    try:
        anova_model(inner.levels, names, model, pool=list(settings.pool))
    except RobotolError as combined:
        # Name the one term that cannot be pooled, if one alone cannot; else the combination.
        for index, term in enumerate(settings.pool):
            try:
                anova_model(inner.levels, names, model, pool=[term])
            except RobotolError as error:
                raise study.error((*pool_path, index), str(error)) from None
        # Each term can be pooled on its own and yet not all together (pooling every term leaves nothing to test).
        raise study.error(pool_path, f"got {format_value(list(settings.pool))}; {combined}") from None


def _check_fits(
    study: StudyFile,
    inner: InnerDesign,
    names: Sequence[str],
    design_pairs: list[list[str]],
    settings: AnalysisSection,
    response: str,
) -> None:
    """The design's and the analysis' interactions can be fitted on ``inner``; else a located error."""
    analysis = study.config.analysis
    try:
        anova_model(inner.levels, names, design_pairs)
    except RobotolError as error:
        key = ("design", "inner", "columns") if design_pairs else ("design", "inner")
        hint = ' (give design.inner.columns that keep the interactions free, or array = "auto")'
        hint = hint if design_pairs else ""
        raise study.error(key, f"the ANOVA cannot be fitted on this inner design: {error}{hint}") from None
    # The analysis' own interactions one at a time, so that one the design aliases is named by its own key:
    # they do not change the design, so the fix is to move it to design.inner.interactions.
    fitted = list(design_pairs)
    interactions_path = analysis.source_of(response, "interactions")
    for index, pair in enumerate(settings.interactions):
        if list(pair) in fitted or list(reversed(pair)) in fitted:
            continue
        fitted.append(list(pair))
        try:
            anova_model(inner.levels, names, fitted)
        except RobotolError as error:
            raise study.error(
                (*interactions_path, index),
                f"got {format_value(list(pair))}; the ANOVA cannot fit it on this inner design: {error}; "
                "[analysis] interactions do not change the design: list it in design.inner.interactions, "
                "whose columns are kept free of the main effects",
            ) from None


def _workspace(study: StudyFile, robot: Robot, inner: InnerDesign) -> int | None:
    """The 0-based ``[workspace] case`` (``None`` when not given); the map joints must be joints of the robot."""
    section = study.config.workspace
    if section is None:
        return None
    if not study.config.pose_sets:
        raise study.error(("workspace",), "summarises the poses of [[pose_sets]], and the study has none")
    if section.map_joints is not None:
        for position, joint in enumerate(section.map_joints):
            if joint > robot.n_joints:
                raise study.error(
                    ("workspace", "map_joints", position),
                    f"got {joint}; robot {robot.name!r} has joints 1..{robot.n_joints}",
                )
        if section.map_joints[0] == section.map_joints[1]:
            raise study.error(("workspace", "map_joints"), "give two different joints")
    if section.case is None:
        return None
    return _reference_case(study, inner, ("workspace", "case"), section.case)


def _check_optimize(study: StudyFile, factors: tuple[ToleranceFactor, ...]) -> None:
    section = study.config.optimize
    if section is None:
        return
    try:
        section.factor_costs(factors, origin=study.origin)
    except StudyFileError:
        raise
    except RobotolError as error:
        raise study.error(("optimize",), str(error)) from None
