"""The Robot value type: validation, read-only arrays, parameter names."""

import numpy as np
import pytest

from robotol.errors import KinematicsError, RobotolError
from robotol.kinematics import PARAMETER_KINDS, Robot, load_robot


def _two_link(**changes):
    fields = dict(
        name="t",
        convention="standard",
        joint_types=("revolute", "revolute"),
        dh=np.zeros((2, 4)),
        joint_limits=np.array([[-1.0, 1.0], [-1.0, 1.0]]),
    )
    fields.update(changes)
    return Robot(**fields)


def test_parameter_names_follow_dh_reshape_order():
    robot = load_robot("rhino")
    names = robot.parameter_names()
    # The table row by row, then the twelve base and tool frame parameters.
    assert len(names) == robot.parameter_count == robot.dh.size + 12 == 32
    assert names[20:] == (
        "base.x", "base.y", "base.z", "base.roll_deg", "base.pitch_deg", "base.yaw_deg",
        "tool.x", "tool.y", "tool.z", "tool.roll_deg", "tool.pitch_deg", "tool.yaw_deg",
    )  # fmt: skip
    assert names[:8] == ("theta1", "d1", "a1", "alpha1", "theta2", "d2", "a2", "alpha2")
    assert names[4 * 3 + 2] == "a4"
    assert robot.dh.reshape(-1)[names.index("a4")] == 9.375
    assert PARAMETER_KINDS == ("theta", "d", "a", "alpha")


def test_arrays_are_read_only_copies():
    dh = np.zeros((2, 4))
    robot = _two_link(dh=dh)
    dh[0, 0] = 5.0
    assert robot.dh[0, 0] == 0.0
    with pytest.raises(ValueError):
        robot.dh[0, 0] = 1.0
    with pytest.raises(ValueError):
        robot.base[0, 0] = 2.0


def test_n_joints_and_prismatic_mask():
    robot = _two_link(joint_types=("revolute", "prismatic"))
    assert robot.n_joints == 2
    assert robot.prismatic.tolist() == [False, True]


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"convention": "craig"}, "convention 'craig' is not one of"),
        ({"joint_types": ("revolute", "spherical")}, "joint type 'spherical'"),
        ({"dh": np.zeros((3, 4))}, "dh has shape (3, 4), expected (2, 4)"),
        ({"joint_limits": np.array([[1.0, -1.0], [0, 1]])}, "lower limit exceeds"),
        ({"dh": np.full((2, 4), np.nan)}, "non-finite"),
        ({"tool": np.diag([2.0, 1, 1, 1])}, "not orthonormal"),
    ],
)
def test_invalid_robots_raise_one_line_errors(changes, message):
    with pytest.raises(KinematicsError) as caught:
        _two_link(**changes)
    assert message in str(caught.value)
    assert "\n" not in str(caught.value)
    assert isinstance(caught.value, RobotolError)


def test_check_joints_names_the_expected_count():
    with pytest.raises(KinematicsError, match="has 5 joints; got joint values of shape \\(3,\\)"):
        load_robot("rhino").check_joints([0.0, 0.0, 0.0])
