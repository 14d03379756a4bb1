"""URDF robots: a safe reader of the kinematic subset of a URDF file and the serial chain between two links.

The XML is parsed by ``defusedxml`` with DTDs forbidden (so no entity expansion and no external entities), the file
is read with a size bound, and no path inside it (meshes, included files) is opened. ``.xacro`` files are refused:
expand them first. Every joint of the file is checked (type, numbers, links), whether or not it is on the chain.

On the chain from ``base_link`` to ``tip_link``, fixed joints are merged into the placement of the next moving joint
(those after the last moving joint into the tool); revolute, continuous and prismatic joints become the robot's
joints; floating, planar and mimic joints are refused with the joint's name. Lengths are metres in the file and are
converted to ``length_unit``.
"""

from __future__ import annotations

import math
import os
import xml.etree.ElementTree as ElementTree
from dataclasses import dataclass
from pathlib import Path

import defusedxml
import defusedxml.ElementTree as SafeElementTree
import numpy as np

from robotol.errors import KinematicsError, RobotFileError
from robotol.files import read_bounded
from robotol.kinematics.placement import rotations_from_rpy, rpy_from_rotation
from robotol.kinematics.robot import Robot
from robotol.options import METRES_PER_UNIT

MAX_URDF_BYTES = 16 * 2**20
"""Largest URDF file read, bytes (the largest published arm descriptions are a few hundred kB)."""

URDF_JOINT_TYPES = ("revolute", "continuous", "prismatic", "fixed", "floating", "planar")
CHAIN_JOINT_TYPES = ("revolute", "continuous", "prismatic", "fixed")
CONTINUOUS_LIMITS = (-math.pi, math.pi)
"""Joint range given to a continuous joint: one full turn, every configuration."""

_XACRO_NAMESPACE = "{http://wiki.ros.org/xacro}"


@dataclass(frozen=True)
class UrdfJoint:
    """One joint of a URDF file, as written (lengths in metres, angles in radians).

    Attributes
    ----------
    name, joint_type, parent, child : str
    origin : numpy.ndarray, shape (4, 4)
        The joint frame relative to the parent link frame.
    xyz, rpy : tuple of float
        The origin as written.
    axis : numpy.ndarray, shape (3,)
        Unit joint axis in the joint frame.
    limits : tuple of float or None
        ``(lower, upper)`` of a revolute or prismatic joint.
    mimic : str or None
        The joint this one mimics.
    """

    name: str
    joint_type: str
    parent: str
    child: str
    origin: np.ndarray
    xyz: tuple[float, float, float]
    rpy: tuple[float, float, float]
    axis: np.ndarray
    limits: tuple[float, float] | None
    mimic: str | None


@dataclass(frozen=True)
class UrdfTree:
    """The kinematic tree of a URDF file: its links and joints, checked to form one tree.

    Attributes
    ----------
    name : str
        The robot's name attribute.
    links : tuple of str
        Link names in file order.
    joints : dict of str to UrdfJoint
        By joint name, in file order.
    origin : str
        The file, for messages.
    """

    name: str
    links: tuple[str, ...]
    joints: dict[str, UrdfJoint]
    origin: str

    @property
    def root(self) -> str:
        """The one link that is no joint's child."""
        children = {joint.child for joint in self.joints.values()}
        return next(link for link in self.links if link not in children)

    @property
    def leaves(self) -> tuple[str, ...]:
        """Links that are no joint's parent, in file order."""
        parents = {joint.parent for joint in self.joints.values()}
        return tuple(link for link in self.links if link not in parents)

    def chain(self, base_link: str | None = None, tip_link: str | None = None) -> tuple[UrdfJoint, ...]:
        """The joints from ``base_link`` (default: the root) to ``tip_link`` (default: the single leaf)."""
        base = self.root if base_link is None else base_link
        if base not in self.links:
            raise RobotFileError(f"{self.origin}: base_link {base!r} is not a link of the file")
        if tip_link is None:
            leaves = self.leaves
            if len(leaves) != 1:
                raise RobotFileError(
                    f"{self.origin}: the tree has {len(leaves)} leaf links ({', '.join(leaves)}); choose the tip "
                    "link (tip_link / --tip)"
                )
            tip = leaves[0]
        else:
            tip = tip_link
        if tip not in self.links:
            raise RobotFileError(f"{self.origin}: tip_link {tip!r} is not a link of the file")
        by_child = {joint.child: joint for joint in self.joints.values()}
        path: list[UrdfJoint] = []
        link = tip
        while link != base:
            joint = by_child.get(link)
            if joint is None:
                raise RobotFileError(f"{self.origin}: link {base!r} is not an ancestor of link {tip!r}")
            path.append(joint)
            link = joint.parent
        return tuple(reversed(path))


def _fail(origin: str, where: str, message: str) -> RobotFileError:
    return RobotFileError(f"{origin}: {where}: {message}")


def _numbers(origin: str, where: str, text: str | None, default: tuple[float, ...]) -> tuple[float, ...]:
    if text is None:
        return default
    parts = text.split()
    try:
        values = tuple(float(part) for part in parts)
    except ValueError:
        raise _fail(origin, where, f"expected {len(default)} numbers, got {text!r}") from None
    if len(values) != len(default):
        raise _fail(origin, where, f"expected {len(default)} numbers, got {text!r}")
    if not all(math.isfinite(value) for value in values):
        raise _fail(origin, where, f"expected finite numbers, got {text!r}")
    return values


def _number(origin: str, where: str, text: str | None, default: float) -> float:
    return _numbers(origin, where, text, (default,))[0]


def _vector(
    origin: str, where: str, text: str | None, default: tuple[float, float, float]
) -> tuple[float, float, float]:
    x, y, z = _numbers(origin, where, text, default)
    return x, y, z


def _parse_joint(origin: str, element: ElementTree.Element) -> UrdfJoint:
    name = element.get("name")
    if not name:
        raise _fail(origin, "joint", "a joint has no name attribute")
    where = f"joint {name!r}"
    joint_type = element.get("type")
    if joint_type not in URDF_JOINT_TYPES:
        raise _fail(origin, where, f"unknown joint type {joint_type!r}; URDF types are {', '.join(URDF_JOINT_TYPES)}")
    ends = {}
    for role in ("parent", "child"):
        tag = element.find(role)
        link = None if tag is None else tag.get("link")
        if not link:
            raise _fail(origin, where, f"has no <{role} link=...>")
        ends[role] = link
    origin_tag = element.find("origin")
    xyz = _vector(origin, f"{where}: origin xyz", None if origin_tag is None else origin_tag.get("xyz"), (0.0,) * 3)
    rpy = _vector(origin, f"{where}: origin rpy", None if origin_tag is None else origin_tag.get("rpy"), (0.0,) * 3)
    transform = np.eye(4)
    transform[:3, :3] = rotations_from_rpy(*rpy)
    transform[:3, 3] = xyz
    axis_tag = element.find("axis")
    axis = np.array(
        _numbers(origin, f"{where}: axis xyz", None if axis_tag is None else axis_tag.get("xyz"), (1.0, 0.0, 0.0))
    )
    norm = float(np.linalg.norm(axis))
    if joint_type != "fixed" and norm < 1e-9:
        raise _fail(origin, where, "axis xyz is the zero vector")
    limits = None
    if joint_type in ("revolute", "prismatic"):
        limit_tag = element.find("limit")
        if limit_tag is None:
            raise _fail(origin, where, f"a {joint_type} joint needs a <limit lower=... upper=...>")
        lower = _number(origin, f"{where}: limit lower", limit_tag.get("lower"), 0.0)
        upper = _number(origin, f"{where}: limit upper", limit_tag.get("upper"), 0.0)
        if lower > upper:
            raise _fail(origin, where, f"limit lower {lower} exceeds upper {upper}")
        limits = (lower, upper)
    mimic_tag = element.find("mimic")
    return UrdfJoint(
        name=name,
        joint_type=joint_type,
        parent=ends["parent"],
        child=ends["child"],
        origin=transform,
        xyz=xyz,
        rpy=rpy,
        axis=axis / norm if norm > 0.0 else axis,
        limits=limits,
        mimic=None if mimic_tag is None else (mimic_tag.get("joint") or "?"),
    )


def _check_tree(origin: str, links: tuple[str, ...], joints: dict[str, UrdfJoint]) -> None:
    known = set(links)
    parent_of: dict[str, str] = {}
    for joint in joints.values():
        for role, link in (("parent", joint.parent), ("child", joint.child)):
            if link not in known:
                raise _fail(origin, f"joint {joint.name!r}", f"{role} link {link!r} is not declared")
        if joint.child in parent_of:
            raise _fail(
                origin,
                f"joint {joint.name!r}",
                f"link {joint.child!r} already has a parent joint {parent_of[joint.child]!r} (a URDF is a tree)",
            )
        parent_of[joint.child] = joint.name
    by_child = {joint.child: joint for joint in joints.values()}
    for start in links:
        seen = {start}
        link = start
        while link in by_child:
            link = by_child[link].parent
            if link in seen:
                raise _fail(origin, f"link {start!r}", "the joints form a loop (a URDF is a tree)")
            seen.add(link)
    roots = [link for link in links if link not in by_child]
    if len(roots) != 1:
        raise _fail(origin, "links", f"expected one root link, found {len(roots)} ({', '.join(roots)})")


def parse_urdf(text: bytes | str, *, origin: str) -> UrdfTree:
    """Parse URDF content into a checked :class:`UrdfTree`; ``origin`` names it in every message."""
    try:
        root = SafeElementTree.fromstring(text, forbid_dtd=True, forbid_entities=True, forbid_external=True)
    except defusedxml.DTDForbidden:
        raise RobotFileError(
            f"{origin}: the file declares a DTD, which URDF does not use (refused for safety)"
        ) from None
    except (defusedxml.EntitiesForbidden, defusedxml.ExternalReferenceForbidden):
        raise RobotFileError(f"{origin}: the file declares XML entities (refused for safety)") from None
    except ElementTree.ParseError as error:
        raise RobotFileError(f"{origin}: invalid XML: {error}") from None
    if root.tag != "robot":
        raise RobotFileError(f"{origin}: the root element is <{root.tag}>, expected <robot>")
    for element in root.iter():
        if isinstance(element.tag, str) and element.tag.startswith(_XACRO_NAMESPACE):
            raise RobotFileError(f"{origin}: contains xacro macros; expand it first (xacro FILE.xacro > FILE.urdf)")
    links: list[str] = []
    for element in root.findall("link"):
        name = element.get("name")
        if not name:
            raise _fail(origin, "link", "a link has no name attribute")
        if name in links:
            raise _fail(origin, f"link {name!r}", "is declared twice")
        links.append(name)
    if not links:
        raise RobotFileError(f"{origin}: the file has no <link>")
    joints: dict[str, UrdfJoint] = {}
    for element in root.findall("joint"):
        joint = _parse_joint(origin, element)
        if joint.name in joints:
            raise _fail(origin, f"joint {joint.name!r}", "is declared twice")
        joints[joint.name] = joint
    _check_tree(origin, tuple(links), joints)
    return UrdfTree(name=root.get("name") or "urdf", links=tuple(links), joints=joints, origin=origin)


def read_urdf(path: str | os.PathLike[str]) -> UrdfTree:
    """Read and parse a URDF file (bounded size, no DTD, no external references)."""
    path = Path(path)
    shown = str(path) if str(path).isprintable() else repr(str(path))
    if path.suffix.lower() == ".xacro" or path.name.lower().endswith(".urdf.xacro"):
        raise RobotFileError(f"{shown}: is a xacro file; expand it first (xacro {path.name} > robot.urdf)")
    try:
        content = read_bounded(path, MAX_URDF_BYTES)
    except (OSError, ValueError) as error:
        reason = error.strerror if isinstance(error, OSError) and error.strerror else str(error)
        raise RobotFileError(f"{shown}: cannot read URDF file: {reason}") from error
    if content is None:
        raise RobotFileError(f"{shown}: larger than {MAX_URDF_BYTES // 2**20} MiB, not a robot description")
    return parse_urdf(content, origin=shown)


def robot_from_urdf(
    tree: UrdfTree,
    *,
    base_link: str | None = None,
    tip_link: str | None = None,
    tool: np.ndarray | None = None,
    length_unit: str = "m",
    name: str | None = None,
) -> Robot:
    """The :class:`Robot` of the chain from ``base_link`` to ``tip_link`` of ``tree``.

    Parameters
    ----------
    tree : UrdfTree
    base_link, tip_link : str, optional
        Default the root link and the single leaf link.
    tool : numpy.ndarray, shape (4, 4), optional
        Transform after ``tip_link``, in ``length_unit``.
    length_unit : str
        Unit of the robot's lengths (the file's metres are converted).
    name : str, optional
        Default the file's robot name.
    """
    if length_unit not in METRES_PER_UNIT:
        raise RobotFileError(f"{tree.origin}: length_unit {length_unit!r} is not one of {', '.join(METRES_PER_UNIT)}")
    scale = 1.0 / METRES_PER_UNIT[length_unit]
    chain = tree.chain(base_link, tip_link)
    pending = np.eye(4)
    rows, axes, limits, joint_types, names = [], [], [], [], []
    for joint in chain:
        if joint.joint_type not in CHAIN_JOINT_TYPES:
            raise _fail(
                tree.origin,
                f"joint {joint.name!r}",
                f"a {joint.joint_type} joint is on the chain; only revolute, continuous, prismatic and fixed joints "
                "are supported",
            )
        if joint.mimic is not None:
            raise _fail(
                tree.origin,
                f"joint {joint.name!r}",
                f"mimics joint {joint.mimic!r}; mimic joints are not supported on the chain",
            )
        if joint.joint_type == "fixed":
            pending = pending @ joint.origin
            continue
        if np.array_equal(pending, np.eye(4)):
            # Kept as written, so that the error model's roll, pitch and yaw are the file's own.
            xyz, rpy = np.array(joint.xyz), np.array(joint.rpy)
        else:
            placement = pending @ joint.origin
            xyz, rpy = placement[:3, 3], rpy_from_rotation(placement[:3, :3])
        pending = np.eye(4)
        prismatic = joint.joint_type == "prismatic"
        rows.append([*(xyz * scale), *rpy, 0.0, 0.0, 0.0])
        axes.append(joint.axis)
        if joint.joint_type == "continuous":
            limits.append(CONTINUOUS_LIMITS)
        else:
            # The parser refuses a revolute or prismatic joint without <limit>, so these have limits.
            assert joint.limits is not None
            lower, upper = joint.limits
            limits.append((lower * scale, upper * scale) if prismatic else (lower, upper))
        joint_types.append("prismatic" if prismatic else "revolute")
        names.append(joint.name)
    if not rows:
        raise RobotFileError(
            f"{tree.origin}: the chain {chain[0].parent if chain else base_link!r} to its tip has no moving joint"
        )
    tail = pending.copy()
    tail[:3, 3] *= scale
    tool_transform = tail if tool is None else tail @ np.asarray(tool, dtype=float)
    first, last = chain[0].parent, chain[-1].child
    try:
        return Robot(
            name=name or tree.name,
            convention="urdf",
            joint_types=tuple(joint_types),
            dh=np.array(rows),
            joint_limits=np.array(limits),
            tool=tool_transform,
            length_unit=length_unit,
            source=f"URDF {tree.origin}, chain {first} to {last}",
            description=f"{tree.name}: {len(rows)} joints from {first} to {last}",
            axes=np.array(axes),
            joint_names=tuple(names),
        )
    except KinematicsError as error:
        raise RobotFileError(f"{tree.origin}: {error}") from error


def load_urdf(
    path: str | os.PathLike[str],
    *,
    base_link: str | None = None,
    tip_link: str | None = None,
    tool: np.ndarray | None = None,
    length_unit: str = "m",
) -> Robot:
    """Read a URDF file and return the robot of its chain (see :func:`robot_from_urdf`)."""
    return robot_from_urdf(read_urdf(path), base_link=base_link, tip_link=tip_link, tool=tool, length_unit=length_unit)
