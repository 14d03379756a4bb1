"""Exceptions raised on bad input; each carries a one-line message naming the bad value and what is allowed."""

from __future__ import annotations


class RobotolError(ValueError):
    """Base class of every error robotol raises for bad input."""


class UnknownNameError(RobotolError):
    """A name (robot, array, option) that is not among the valid choices."""


class RobotFileError(RobotolError):
    """A robot description (TOML file or inline table) that is malformed.

    ``key_path`` (the offending key, 0-based indices) and ``reason`` (the message after the key) are set when the
    problem is at a key, so that a caller can locate it inside a larger file; otherwise they are None.
    """

    key_path: tuple[str | int, ...] | None = None
    reason: str | None = None


class KinematicsError(RobotolError):
    """Joint values or parameters that do not fit the robot."""


class UnreachablePoseError(KinematicsError):
    """A Cartesian target that inverse kinematics cannot reach."""


class DesignError(RobotolError):
    """An experimental design that cannot be built: no array fits, bad factor, bad column assignment."""


class DataFileError(RobotolError):
    """A measured-data file (CSV) with bad content."""


class StudyFileError(RobotolError):
    """A study file that is malformed or inconsistent."""


class InfeasibleTargetError(RobotolError):
    """An optimisation target that no allowed tolerance set meets."""


class OutputError(RobotolError):
    """An output location that cannot be written safely (for example an existing non-empty directory)."""
