"""Tolerance factors: parameter names, units, validation."""

import numpy as np
import pytest

from robotol.design import (
    ToleranceCases,
    ToleranceFactor,
    parameter_flat_indices,
    parse_parameter,
    tolerance_cases,
    tolerance_factor,
)
from robotol.errors import DesignError, UnknownNameError
from robotol.kinematics import load_robot


@pytest.mark.parametrize(
    ("name", "expected"),
    [("theta1", ("theta", 0)), ("d2", ("d", 1)), ("a10", ("a", 9)), ("alpha3", ("alpha", 2))],
)
def test_parse_parameter(name, expected):
    assert parse_parameter(name) == expected


@pytest.mark.parametrize("name", ["theta0", "beta1", "a", "d-1", "alpha1x", "", "Theta1"])
def test_bad_parameter_names_list_the_valid_forms(name):
    with pytest.raises(UnknownNameError, match=r"theta<i>, d<i>, a<i>, alpha<i>"):
        parse_parameter(name)


def test_radians_by_default_degrees_on_request_lengths_never_converted():
    assert tolerance_factor("theta2", [0.15, 0.3]).tolerances == (0.15, 0.3)
    assert tolerance_factor("elbow.yaw_deg", [0.01, 0.02]).tolerances == (0.01, 0.02)
    angle = tolerance_factor("theta2", [0.15, 0.3], degrees=True)
    length = tolerance_factor("a1", [0.015, 0.03], name="L1", degrees=True)
    np.testing.assert_allclose(angle.tolerances, np.radians([0.15, 0.3]))
    assert length.tolerances == (0.015, 0.03)
    np.testing.assert_allclose(angle.user_tolerances, (0.15, 0.3))
    assert length.name == "L1" and angle.name == "theta2"
    assert angle.is_angle and not length.is_angle and angle.levels == 2
    assert (angle.kind, angle.link, length.kind, length.link) == ("theta", 1, "a", 0)


def test_flat_index_follows_parameter_names_order():
    robot = load_robot("rhino")
    names = robot.parameter_names()
    for name in ("theta1", "d1", "a4", "alpha5", "theta5"):
        assert names[tolerance_factor(name, [1.0, 2.0]).flat_index(robot)] == name
    np.testing.assert_array_equal(parameter_flat_indices(robot, ["a2", "theta1"]), [6, 0])
    with pytest.raises(UnknownNameError, match=r"links 1\.\.5"):
        parameter_flat_indices(robot, ["theta6"])


@pytest.mark.parametrize("tolerances", [[0.1], [0.1, 0.0], [0.1, -1.0], [0.1, float("nan")]])
def test_bad_tolerances_are_refused(tolerances):
    with pytest.raises(DesignError):
        tolerance_factor("theta1", tolerances)


def test_factor_constructor_takes_internal_units():
    factor = ToleranceFactor("d3", (0.1, 0.2, 0.4))
    assert factor.levels == 3 and factor.user_tolerances == (0.1, 0.2, 0.4)


def test_tolerance_cases_converts_angle_columns():
    cases = tolerance_cases(["theta1", "a2"], [[0.1, 0.5], [0.2, 0.6]], degrees=True)
    np.testing.assert_allclose(cases.tolerances, [[np.radians(0.1), 0.5], [np.radians(0.2), 0.6]])
    assert cases.cases == 2 and not cases.tolerances.flags.writeable
    single = tolerance_cases(["theta1"], [0.1])
    assert single.tolerances.shape == (1, 1) and single.tolerances[0, 0] == 0.1  # radians by default
    with pytest.raises(DesignError, match="distinct"):
        ToleranceCases(("theta1", "theta1"), np.ones((1, 2)))
    with pytest.raises(DesignError, match="shape"):
        tolerance_cases(["theta1", "d1"], [[0.1, 0.2, 0.3]])
