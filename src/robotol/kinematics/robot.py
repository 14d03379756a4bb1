"""The robot model: a frozen serial arm described by a Denavit-Hartenberg table or a URDF joint chain.

Conventions
-----------
Standard DH (``convention="standard"``): link i is ``A_i = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i)``.

Modified DH (Craig, ``convention="modified"``): link i is ``A_i = Rx(alpha_{i-1}) Tx(a_{i-1}) Rz(theta_i) Tz(d_i)``;
row i of the table stores ``(theta_i, d_i, a_{i-1}, alpha_{i-1})``.

URDF chain (``convention="urdf"``): joint i is ``T_i = Trans(x, y, z) Rz(yaw) Ry(pitch) Rx(roll) M_i`` with the
joint's origin relative to its parent link (fixed joints before it merged in) and ``M_i`` the motion about (revolute)
or along (prismatic) the unit axis ``axes[i]`` by ``q_i + offset_i``; row i of the table stores ``(x, y, z, roll,
pitch, yaw, offset, axis_a, axis_b)``, the last two tilting the axis (zero nominally, see
:func:`robotol.kinematics.placement.tilted_axes`).

For a revolute DH joint the joint variable adds to ``theta``; for a prismatic one to ``d``; for a URDF joint to
``offset``. The full pose is ``base @ A_1 @ ... @ A_n @ tool``.

Every robot also has twelve frame parameters, ``base.*`` and ``tool.*`` (x, y, z, roll, pitch, yaw): a deviation of
the base acts in the world frame (``Delta @ base``), one of the tool in the tool frame (``tool @ Delta``), with
``Delta = Trans(x, y, z) Rz(yaw) Ry(pitch) Rx(roll)``. The flat parameter vector is the table row by row, then base,
then tool (:meth:`Robot.parameter_names`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike

from robotol.errors import KinematicsError
from robotol.options import CONVENTIONS as CONVENTIONS
from robotol.options import Convention as Convention

PARAMETER_KINDS = ("theta", "d", "a", "alpha")
"""Names of the four DH parameters of a link, in the column order of :attr:`Robot.dh`."""

URDF_KINDS = ("x", "y", "z", "roll", "pitch", "yaw", "offset", "axis_a", "axis_b")
"""Columns of a URDF robot's table: the joint origin, the zero offset, and the two axis tilts."""

FRAME_KINDS = ("x", "y", "z", "roll", "pitch", "yaw")
"""The six parameters of a base or tool frame deviation."""

FRAMES = ("base", "tool")

JOINT_TYPES = ("revolute", "prismatic")

_ANGLE_KINDS = frozenset({"theta", "alpha", "roll", "pitch", "yaw", "axis_a", "axis_b"})


def _kind_label(kind: str, angle: bool) -> str:
    return f"{kind}_deg" if angle else kind


def parameter_is_angle(name: str) -> bool:
    """True when the parameter ``name`` (a :meth:`Robot.parameter_names` entry) is an angle.

    DH angles are ``theta<i>`` and ``alpha<i>``; every other angle name ends in ``_deg`` (its user unit).
    """
    return name.endswith("_deg") or (name.startswith(("theta", "alpha")) and "." not in name)


def _read_only(values: object, shape: tuple[int, ...], what: str) -> np.ndarray:
    array = np.array(values, dtype=float, copy=True)
    if array.shape != shape:
        raise KinematicsError(f"{what} has shape {array.shape}, expected {shape}")
    if not np.all(np.isfinite(array)):
        raise KinematicsError(f"{what} contains non-finite values")
    array.flags.writeable = False
    return array


@dataclass(frozen=True, eq=False)
class Robot:
    """A serial manipulator.

    Attributes
    ----------
    name : str
        Short identifier (for example ``"puma560"``).
    convention : {"standard", "modified"}
        DH convention of :attr:`dh` (see the module docstring).
    joint_types : tuple of str
        ``"revolute"`` or ``"prismatic"`` per joint, length n.
    dh : numpy.ndarray, shape (n, k)
        The parameter table, columns :attr:`parameter_kinds`: per DH link ``(theta_offset, d, a, alpha)``, per URDF
        joint ``(x, y, z, roll, pitch, yaw, offset, axis_a, axis_b)``; angles in radians, lengths in
        :attr:`length_unit`. Read-only.
    joint_limits : numpy.ndarray, shape (n, 2)
        Lower and upper joint limit (radians for revolute joints, length unit for prismatic). Read-only.
    base, tool : numpy.ndarray, shape (4, 4)
        Homogeneous transforms before the first and after the last link. Read-only.
    length_unit : str
        Unit of every length (d, a, positions).
    source : str
        Provenance of the parameters.
    description : str
        Free text.
    axes : numpy.ndarray, shape (n, 3), or None
        Unit joint axes in each joint's frame (URDF robots only). Read-only.
    joint_names : tuple of str
        The URDF joint names (URDF robots only; they name the parameters).
    """

    name: str
    convention: Convention
    joint_types: tuple[str, ...]
    dh: np.ndarray
    joint_limits: np.ndarray
    base: np.ndarray = field(default_factory=lambda: np.eye(4))
    tool: np.ndarray = field(default_factory=lambda: np.eye(4))
    length_unit: str = "m"
    source: str = ""
    description: str = ""
    axes: np.ndarray | None = None
    joint_names: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        if self.convention not in CONVENTIONS:
            raise KinematicsError(f"robot {self.name!r}: convention {self.convention!r} is not one of {CONVENTIONS}")
        joint_types = tuple(self.joint_types)
        for joint_type in joint_types:
            if joint_type not in JOINT_TYPES:
                raise KinematicsError(f"robot {self.name!r}: joint type {joint_type!r} is not one of {JOINT_TYPES}")
        n = len(joint_types)
        if n == 0:
            raise KinematicsError(f"robot {self.name!r}: has no joints")
        object.__setattr__(self, "joint_types", joint_types)
        kinds = URDF_KINDS if self.convention == "urdf" else PARAMETER_KINDS
        object.__setattr__(self, "dh", _read_only(self.dh, (n, len(kinds)), f"robot {self.name!r}: dh"))
        self._check_urdf_fields(n)
        limits = _read_only(self.joint_limits, (n, 2), f"robot {self.name!r}: joint_limits")
        if np.any(limits[:, 0] > limits[:, 1]):
            raise KinematicsError(f"robot {self.name!r}: a joint's lower limit exceeds its upper limit")
        object.__setattr__(self, "joint_limits", limits)
        for which in ("base", "tool"):
            transform = _read_only(getattr(self, which), (4, 4), f"robot {self.name!r}: {which}")
            if not np.allclose(transform[3], (0.0, 0.0, 0.0, 1.0)):
                raise KinematicsError(f"robot {self.name!r}: {which} last row must be (0, 0, 0, 1)")
            if not np.allclose(transform[:3, :3] @ transform[:3, :3].T, np.eye(3), atol=1e-9):
                raise KinematicsError(f"robot {self.name!r}: {which} rotation is not orthonormal")
            object.__setattr__(self, which, transform)

    def _check_urdf_fields(self, n: int) -> None:
        if self.convention != "urdf":
            if self.axes is not None or self.joint_names:
                raise KinematicsError(f"robot {self.name!r}: axes and joint_names belong to URDF robots only")
            return
        axes = _read_only(self.axes, (n, 3), f"robot {self.name!r}: axes")
        if not np.allclose(np.linalg.norm(axes, axis=1), 1.0, rtol=0.0, atol=1e-12):
            raise KinematicsError(f"robot {self.name!r}: every joint axis must be a unit vector")
        object.__setattr__(self, "axes", axes)
        names = tuple(str(name) for name in self.joint_names)
        if len(names) != n or len(set(names)) != n:
            raise KinematicsError(f"robot {self.name!r}: needs {n} distinct joint names; got {list(names)}")
        for name in names:
            if name in FRAMES or not name.strip():
                raise KinematicsError(
                    f"robot {self.name!r}: joint name {name!r} is not usable (empty, or a frame name: base, tool)"
                )
        object.__setattr__(self, "joint_names", names)

    @property
    def parameter_kinds(self) -> tuple[str, ...]:
        """Names of the columns of :attr:`dh` (:data:`PARAMETER_KINDS` or :data:`URDF_KINDS`)."""
        return URDF_KINDS if self.convention == "urdf" else PARAMETER_KINDS

    @property
    def parameter_count(self) -> int:
        """Length of the flat parameter vector: the table's ``n * k`` entries and the twelve frame parameters."""
        return self.dh.size + len(FRAMES) * len(FRAME_KINDS)

    @property
    def joint_parameter_column(self) -> np.ndarray:
        """Column of :attr:`dh` the joint variable adds to, per joint, shape (n,) of int."""
        if self.convention == "urdf":
            return np.full(self.n_joints, URDF_KINDS.index("offset"))
        return np.where(self.prismatic, PARAMETER_KINDS.index("d"), PARAMETER_KINDS.index("theta"))

    @property
    def lengths(self) -> np.ndarray:
        """The length columns of :attr:`dh` (DH: d, a; URDF: x, y, z), shape (n, 2) or (n, 3)."""
        return self.dh[:, 0:3] if self.convention == "urdf" else self.dh[:, 1:3]

    @property
    def n_joints(self) -> int:
        """Number of joints (and links)."""
        return len(self.joint_types)

    @property
    def prismatic(self) -> np.ndarray:
        """Boolean mask, shape (n,): True where the joint is prismatic."""
        return np.array([joint_type == "prismatic" for joint_type in self.joint_types])

    def parameter_names(self) -> tuple[str, ...]:
        """Names of the flat parameter vector: ``dh.reshape(-1)`` then ``base.*`` and ``tool.*``.

        DH: ``theta1, d1, a1, alpha1, theta2, ...``; URDF: ``<joint>.x, <joint>.y, <joint>.z, <joint>.roll_deg,
        <joint>.pitch_deg, <joint>.yaw_deg, <joint>.offset_deg`` (``<joint>.offset`` for a prismatic joint),
        ``<joint>.axis_a_deg, <joint>.axis_b_deg``; then ``base.x, base.y, base.z, base.roll_deg, base.pitch_deg,
        base.yaw_deg`` and the same for ``tool``. An angle's name ends in ``_deg`` (except DH theta and alpha):
        the unit the user gives it in.
        """
        if self.convention == "urdf":
            table = tuple(
                f"{joint}.{_kind_label(kind, kind in _ANGLE_KINDS or (kind == 'offset' and joint_type == 'revolute'))}"
                for joint, joint_type in zip(self.joint_names, self.joint_types, strict=True)
                for kind in URDF_KINDS
            )
        else:
            table = tuple(f"{kind}{link + 1}" for link in range(self.n_joints) for kind in PARAMETER_KINDS)
        frames = tuple(f"{frame}.{_kind_label(kind, kind in _ANGLE_KINDS)}" for frame in FRAMES for kind in FRAME_KINDS)
        return table + frames

    def joints_from_degrees(self, values: ArrayLike) -> np.ndarray:
        """Joint values (..., n) in radians / length unit from the ``joints_deg`` convention: revolute joints in
        degrees, prismatic ones already in the length unit. Returns a new float array."""
        joints = np.array(values, dtype=float)
        revolute = ~self.prismatic
        joints[..., revolute] = np.radians(joints[..., revolute])
        return joints

    def joints_outside_limits(self, joints: np.ndarray) -> np.ndarray:
        """0-based indices of the joint values ``joints`` (n,) outside :attr:`joint_limits` (radians / length unit).

        A value within a relative 1e-12 of a limit counts as inside it.
        """
        # A rounding margin: a limit given in degrees and the same value typed by the user differ by an ulp in radians.
        margin = 1e-12 * np.maximum(1.0, np.abs(self.joint_limits))
        lower = self.joint_limits[:, 0] - margin[:, 0]
        upper = self.joint_limits[:, 1] + margin[:, 1]
        return np.flatnonzero((joints < lower) | (joints > upper))

    def check_joints(self, joints: np.ndarray) -> np.ndarray:
        """Return ``joints`` as a float array, raising :class:`KinematicsError` if its last axis is not n.

        Values that are not real numbers (text, ragged lists, complex) and NaN or infinite values are refused:
        they would otherwise surface as a numpy traceback or as a NaN pose.
        """
        try:
            array = np.asarray(joints, dtype=float)
        except (TypeError, ValueError) as error:
            raise KinematicsError(
                f"robot {self.name!r}: joint values must be real numbers, shape (..., {self.n_joints}); "
                f"got {type(joints).__name__} ({' '.join(str(error).split())})"
            ) from None
        if array.ndim == 0 or array.shape[-1] != self.n_joints:
            raise KinematicsError(
                f"robot {self.name!r} has {self.n_joints} joints; got joint values of shape {array.shape}"
            )
        if not np.isfinite(array).all():
            bad = array[~np.isfinite(array)].reshape(-1)[0]
            raise KinematicsError(f"robot {self.name!r}: joint values must be finite numbers; got {bad}")
        return array
