"""Tolerance factors: which kinematic parameter is toleranced, and its candidate tolerances.

A tolerance factor is one kinematic parameter -- a Denavit-Hartenberg parameter of one link, ``theta<i>`` (joint
value or zero offset), ``d<i>``, ``a<i>`` or ``alpha<i>`` with the 1-based link index of the paper's notation; a
URDF joint's placement, ``<joint>.x``, ``.y``, ``.z``, ``.roll_deg``, ``.pitch_deg``, ``.yaw_deg``, its zero
``.offset_deg`` (``.offset`` for a prismatic joint) or axis tilt ``.axis_a_deg``, ``.axis_b_deg``; or a frame
parameter ``base.*`` / ``tool.*`` (x, y, z, roll_deg, pitch_deg, yaw_deg) -- together with its candidate
tolerances (two or more levels, e.g. tight and loose). Parameters that are not factors stay nominal.

Units: as everywhere in the Python API, tolerances are in radians for angles (``theta``, ``alpha``, names ending in
``_deg``) and in the robot's length unit for lengths; ``degrees=True`` reads the angles in degrees instead (as study
files and the CLI give them). Lengths are never converted.

Public names
------------
``ToleranceFactor`` (frozen): ``parameter``, ``tolerances`` (internal units, level 0 first), ``name``;
properties ``kind``, ``link`` (0-based), ``is_angle``, ``levels``, ``user_tolerances``; method
``flat_index(robot)`` (index into the flat vector of ``robot.parameter_names()``).

``ToleranceCases`` (frozen): ``parameters`` (F names) and ``tolerances`` (cases, F) internal units; the object
every estimator in :mod:`robotol.evaluate` takes (an :class:`robotol.design.inner.InnerDesign` is one too).

``parse_parameter(name) -> (kind, link)``; ``tolerance_factor(parameter, tolerances, *, name=None,
degrees=False)``; ``tolerance_cases(parameters, tolerances, *, degrees=False)``; ``parameter_flat_indices(robot,
parameters) -> ndarray (F,)``; ``PARAMETER_KINDS``; ``ANGLE_KINDS``.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from robotol.errors import DesignError, UnknownNameError
from robotol.kinematics import PARAMETER_KINDS as PARAMETER_KINDS
from robotol.kinematics.robot import FRAMES, parameter_is_angle

ANGLE_KINDS: frozenset[str] = frozenset({"theta", "alpha"})
_PARAMETER_PATTERN = re.compile(r"^(theta|alpha|d|a)([1-9][0-9]*)$")
FRAME_LABELS = ("x", "y", "z", "roll_deg", "pitch_deg", "yaw_deg")
"""What follows ``base.`` or ``tool.`` in a frame parameter's name."""
JOINT_LABELS = (*FRAME_LABELS, "offset_deg", "offset", "axis_a_deg", "axis_b_deg")
"""What follows ``<joint>.`` in a URDF joint parameter's name."""
_VALID = (
    "theta<i>, d<i>, a<i>, alpha<i> with link i = 1, 2, ...; <joint>.<x|y|z|roll_deg|pitch_deg|yaw_deg|offset_deg|"
    "offset|axis_a_deg|axis_b_deg> for a URDF joint; base.<x|y|z|roll_deg|pitch_deg|yaw_deg>, tool.<...>"
)


def parse_parameter(name: str) -> tuple[str, int]:
    """Split a parameter name into its kind and 0-based link index: ``"theta2"`` gives ``("theta", 1)``.

    A dotted name (a URDF joint's or a frame's parameter) gives its label and -1: ``"elbow.yaw_deg"`` gives
    ``("yaw_deg", -1)``; which joints exist is checked against a robot by :func:`parameter_flat_indices`.

    Raises
    ------
    UnknownNameError
        If the name has none of the forms above.
    """
    text = name.strip() if isinstance(name, str) else ""
    match = _PARAMETER_PATTERN.match(text)
    if match is not None:
        return match.group(1), int(match.group(2)) - 1
    owner, _, label = text.rpartition(".")
    if owner.strip() and label in (FRAME_LABELS if owner in FRAMES else JOINT_LABELS):
        return label, -1
    raise UnknownNameError(f"unknown kinematic parameter {name!r}; valid: {_VALID}")


def _check_robot_link(name: str, link: int, robot) -> None:
    if link >= robot.n_joints:
        raise UnknownNameError(
            f"parameter {name!r} names link {link + 1} but robot {robot.name!r} has links 1..{robot.n_joints}"
        )


def _checked_tolerances(values: Sequence[float] | np.ndarray, what: str) -> np.ndarray:
    try:
        array = np.asarray(values, dtype=float)
    except (TypeError, ValueError):
        raise DesignError(f"tolerances of {what} must be a list of finite numbers > 0; got {values!r}") from None
    if array.ndim == 0:
        array = array.reshape(1)
    if not np.all(np.isfinite(array)) or np.any(array <= 0.0):
        raise DesignError(f"tolerances of {what} must be finite and > 0; got {array.tolist()}")
    return array


@dataclass(frozen=True)
class ToleranceFactor:
    """One toleranced kinematic parameter and its candidate tolerances.

    Attributes
    ----------
    parameter : str
        A name of :func:`parse_parameter`'s forms (``theta2``, ``elbow_joint.yaw_deg``, ``tool.z``).
    tolerances : tuple of float
        Candidate tolerances in internal units (radians for angles, the robot's length unit for lengths), one per
        level, level 0 first (the paper: tight first). At least two levels.
    name : str
        Display name (defaults to ``parameter``), e.g. ``"L1"`` for the planar arm's ``a1``.
    """

    parameter: str
    tolerances: tuple[float, ...]
    name: str = field(default="")

    def __post_init__(self) -> None:
        parse_parameter(self.parameter)
        values = _checked_tolerances(self.tolerances, self.parameter)
        if values.ndim != 1 or values.size < 2:
            raise DesignError(f"factor {self.parameter!r} needs at least two tolerance levels; got {values.tolist()}")
        object.__setattr__(self, "parameter", self.parameter.strip())
        object.__setattr__(self, "tolerances", tuple(float(value) for value in values))
        if not self.name:
            object.__setattr__(self, "name", self.parameter)

    @property
    def kind(self) -> str:
        """``"theta"``, ``"d"``, ``"a"``, ``"alpha"``, or the label after the dot (``"yaw_deg"``)."""
        return parse_parameter(self.parameter)[0]

    @property
    def link(self) -> int:
        """0-based DH link index (-1 for a URDF joint's or a frame's parameter)."""
        return parse_parameter(self.parameter)[1]

    @property
    def is_angle(self) -> bool:
        """True for angles (tolerances in radians internally, degrees in user units)."""
        return parameter_is_angle(self.parameter)

    @property
    def levels(self) -> int:
        """Number of candidate tolerances."""
        return len(self.tolerances)

    @property
    def user_tolerances(self) -> tuple[float, ...]:
        """The tolerances in user units (degrees for angles, the length unit for lengths)."""
        if self.is_angle:
            return tuple(float(np.degrees(value)) for value in self.tolerances)
        return self.tolerances

    def flat_index(self, robot) -> int:
        """Index of this parameter in the flat vector of ``robot.parameter_names()``."""
        return int(parameter_flat_indices(robot, [self.parameter])[0])


def _to_internal(parameter: str, values: np.ndarray) -> np.ndarray:
    parse_parameter(parameter)
    return np.radians(values) if parameter_is_angle(parameter.strip()) else values


def tolerance_factor(
    parameter: str, tolerances: Sequence[float], *, name: str | None = None, degrees: bool = False
) -> ToleranceFactor:
    """Build a :class:`ToleranceFactor`; tolerances in radians for an angle (in degrees with ``degrees=True``) and
    in the robot's length unit for a length.

    Examples
    --------
    >>> tolerance_factor("theta1", [0.15, 0.3], degrees=True).tolerances  # radians
    (0.002617993877991494, 0.005235987755982988)
    >>> tolerance_factor("a1", [0.01, 0.02], degrees=True).tolerances  # lengths are never converted
    (0.01, 0.02)
    """
    values = _checked_tolerances(tolerances, parameter)
    if values.ndim != 1:
        raise DesignError(f"factor {parameter!r}: tolerances must be a flat list of numbers; got shape {values.shape}")
    internal = _to_internal(parameter, values) if degrees else values
    return ToleranceFactor(parameter, tuple(float(value) for value in internal), name or "")


@dataclass(frozen=True)
class ToleranceCases:
    """A set of tolerance cases: each row gives one tolerance per toleranced parameter.

    Attributes
    ----------
    parameters : tuple of str
        The F toleranced parameter names (``theta<i>``, ...), distinct.
    tolerances : ndarray (cases, F)
        Tolerances in internal units (radians / length unit), all > 0. Read-only.
    """

    parameters: tuple[str, ...]
    tolerances: np.ndarray

    def __post_init__(self) -> None:
        parameters = tuple(str(name).strip() for name in self.parameters)
        for name in parameters:
            parse_parameter(name)
        if len(set(parameters)) != len(parameters):
            raise DesignError(f"toleranced parameters must be distinct; got {list(parameters)}")
        values = np.array(self.tolerances, dtype=float)
        if values.ndim == 1:
            values = values.reshape(1, -1)
        if values.ndim != 2 or values.shape[1] != len(parameters):
            raise DesignError(
                f"tolerances must have shape (cases, {len(parameters)}) for parameters {list(parameters)}; "
                f"got shape {values.shape}"
            )
        _checked_tolerances(values, "the tolerance cases")
        values.flags.writeable = False
        object.__setattr__(self, "parameters", parameters)
        object.__setattr__(self, "tolerances", values)

    @property
    def cases(self) -> int:
        """Number of tolerance cases (rows)."""
        return self.tolerances.shape[0]


def tolerance_cases(
    parameters: Sequence[str], tolerances: Sequence[Sequence[float]] | np.ndarray, *, degrees: bool = False
) -> ToleranceCases:
    """Build :class:`ToleranceCases`: angle columns in radians (in degrees with ``degrees``), lengths in the robot's
    length unit.

    Parameters
    ----------
    parameters : sequence of str, length F
    tolerances : array_like (cases, F) or (F,)
    """
    values = np.array(tolerances, dtype=float)
    if values.ndim == 1:
        values = values.reshape(1, -1)
    names = tuple(parameters)
    if values.ndim != 2 or values.shape[1] != len(names):
        raise DesignError(f"tolerances must have shape (cases, {len(names)}); got shape {values.shape}")
    if degrees:
        values = np.column_stack([_to_internal(name, values[:, index]) for index, name in enumerate(names)])
    return ToleranceCases(names, values)


def parameter_flat_indices(robot, parameters: Sequence[str]) -> np.ndarray:
    """Indices (F,) of ``parameters`` in the flat vector of ``robot.parameter_names()`` (the table row by row,
    then ``base.*`` and ``tool.*``).

    Raises
    ------
    UnknownNameError
        If a name is malformed, names a link or joint the robot does not have, or is of the other description (a
        DH name for a URDF robot, a URDF joint's for a DH robot).
    """
    names = robot.parameter_names()
    positions = {name: index for index, name in enumerate(names)}
    indices = []
    for name in parameters:
        kind, link = parse_parameter(name)
        text = name.strip()
        if text in positions:
            indices.append(positions[text])
            continue
        if link >= 0 and robot.convention != "urdf":
            _check_robot_link(name, link, robot)
        if robot.convention == "urdf":
            joints = ", ".join(robot.joint_names)
            raise UnknownNameError(
                f"parameter {name!r} is not one of robot {robot.name!r}'s: <joint>.{kind if link < 0 else 'x'} "
                f"with joint one of {joints}, or base.* / tool.*"
            )
        raise UnknownNameError(
            f"parameter {name!r} is not one of robot {robot.name!r}'s: a DH robot has theta<i>, d<i>, a<i>, "
            f"alpha<i> (i = 1..{robot.n_joints}) and base.* / tool.*"
        )
    return np.asarray(indices, dtype=np.intp)
