"""The quadratic mean-square model equals the analytic estimator, and the brute-force optimum on planar2."""

import itertools
import math

import numpy as np
import pytest

from robotol.design.factors import ToleranceCases, tolerance_cases
from robotol.errors import KinematicsError
from robotol.evaluate.analytic import analytic_estimate
from robotol.evaluate.poses import joint_poses
from robotol.evaluate.sn import sn_from_mean_square
from robotol.kinematics import load_robot, robot_from_mapping
from robotol.optimize.allocation import allocate
from robotol.optimize.costs import FactorCost, ReciprocalCost
from robotol.optimize.model import Target
from robotol.optimize.propagation import mean_square_model


@pytest.mark.parametrize(
    ("robot_name", "parameters", "joints_deg", "response", "metric", "distribution", "k"),
    [
        ("planar2", ("a1", "a2", "theta1", "theta2"), [[0, 0], [30, 60], [-45, 120]], "position", "rpy", "normal", 1.0),
        (
            "rhino",
            ("theta1", "theta2", "theta3", "theta4", "theta5"),
            [[22.881, 70.35, 100.075, -228.676, 126.276]],
            "orientation",
            "rpy",
            "uniform",
            1.0,
        ),
        (
            "puma560",
            ("theta2", "a2", "d3", "alpha3", "theta5"),
            [[10, -30, 20, 40, 50, 60], [0, 45, -90, 0, 30, 0]],
            "orientation",
            "geodesic",
            "truncated-normal",
            2.0,
        ),
        ("puma560", ("theta1", "a2", "a3", "d4"), [[10, -30, 20, 40, 50, 60]], "position", "rpy", "normal", 3.0),
    ],
)
def test_quadratic_model_equals_the_analytic_estimator(
    robot_name, parameters, joints_deg, response, metric, distribution, k
):
    robot = load_robot(robot_name)
    poses = joint_poses(robot, joints_deg, degrees=True)
    rng = np.random.default_rng(4)
    cases = ToleranceCases(parameters, rng.uniform(1e-4, 1e-2, size=(6, len(parameters))))
    estimate = analytic_estimate(
        robot, cases, poses, distribution=distribution, k=k, response=response, orientation_metric=metric
    )
    model = mean_square_model(
        robot, poses, parameters, response=response, orientation_metric=metric, distribution=distribution, k=k
    )
    np.testing.assert_allclose(model.mean_square(cases.tolerances), estimate.mean_square, rtol=1e-10)
    assert model.unit == estimate.unit


def test_allocation_equals_brute_force_on_planar2_with_three_grades():
    # The paper's arm at two poses, 3 grades per factor: the allocation must be the cheapest combination whose S/N,
    # evaluated directly for each combination by the analytic estimator, meets 22 dB at both poses.
    robot = load_robot("planar2")
    poses = joint_poses(robot, [[0.0, 0.0], [30.0, 90.0]], degrees=True)
    parameters = ("a1", "a2", "theta1", "theta2")
    user_grades = {
        "a1": [0.01, 0.02, 0.03],
        "a2": [0.01, 0.02, 0.04],
        "theta1": [0.1, 0.2, 0.3],
        "theta2": [0.1, 0.2, 0.3],
    }
    scale = {"a1": 1.0, "a2": 1.0, "theta1": math.pi / 180, "theta2": math.pi / 180}
    b = {"a1": 0.031, "a2": 0.017, "theta1": 0.53, "theta2": 0.29}  # cost per user unit, distinct to avoid ties
    costs = [
        FactorCost(
            name,
            ReciprocalCost(1.0, b[name]).with_unit_scale(scale[name]),
            [g * scale[name] for g in user_grades[name]],
        )
        for name in parameters
    ]
    target = Target("min_sn_db", 22.0, "worst")
    model = mean_square_model(robot, poses, parameters)
    result = allocate(model, costs, target, method="exhaustive")

    combinations = list(itertools.product(*(user_grades[name] for name in parameters)))
    sn = sn_from_mean_square(
        analytic_estimate(robot, tolerance_cases(parameters, combinations, degrees=True), poses).mean_square
    )
    best = None
    for combination, pose_sn in zip(combinations, sn, strict=True):
        if min(pose_sn) >= 22.0:
            value = sum(1.0 + b[name] / grade for name, grade in zip(parameters, combination, strict=True))
            if best is None or value < best[0]:
                best = (value, combination)
    assert best is not None and result.feasible
    assert result.cost == pytest.approx(best[0], rel=1e-12)
    user = [value / scale[name] for name, value in zip(parameters, result.tolerances, strict=True)]
    np.testing.assert_allclose(user, best[1], rtol=1e-12)
    assert result.evaluated == 81


def test_continuous_planar2_meets_the_target_and_is_no_worse_than_a_fine_grid():
    robot = load_robot("planar2")
    poses = joint_poses(robot, [[0.0, 0.0], [30.0, 90.0]], degrees=True)
    parameters = ("a1", "a2", "theta1", "theta2")
    deg = math.pi / 180
    lower = np.array([0.005, 0.005, 0.05 * deg, 0.05 * deg])
    upper = np.array([0.05, 0.05, 0.5 * deg, 0.5 * deg])
    b = np.array([0.031, 0.017, 0.53 * deg, 0.29 * deg])

    def costs(grid_points):
        return [
            FactorCost(
                name, ReciprocalCost(1.0, b[i]), np.geomspace(lower[i], upper[i], grid_points), (lower[i], upper[i])
            )
            for i, name in enumerate(parameters)
        ]

    model = mean_square_model(robot, poses, parameters)
    target = Target("min_sn_db", 23.0, "worst")
    continuous = allocate(model, costs(2), target, method="continuous")
    grid = allocate(model, costs(16), target, method="exhaustive")
    assert continuous.feasible and grid.feasible
    assert np.max(model.mean_square(continuous.tolerances)) <= target.max_mean_square
    assert continuous.cost <= grid.cost
    assert np.all(continuous.tolerances >= lower) and np.all(continuous.tolerances <= upper)


def test_rpy_singularity_is_a_clear_error():
    # Link 1 twists by 90 deg about x, joint 2 at 90 deg turns the end x axis onto the base z axis: pitch -90 deg.
    robot = robot_from_mapping(
        {
            "name": "pitch-up",
            "convention": "standard",
            "length_unit": "m",
            "links": [
                {"joint": "revolute", "d": 0.0, "a": 1.0, "alpha_deg": 90.0},
                {"joint": "revolute", "d": 0.0, "a": 1.0, "alpha_deg": 0.0},
            ],
        },
        origin="test",
    )
    poses = joint_poses(robot, [[0.0, 90.0]], degrees=True)
    with pytest.raises(KinematicsError, match="singular"):
        mean_square_model(robot, poses, ("theta1",), response="orientation", orientation_metric="rpy")
    geodesic = mean_square_model(robot, poses, ("theta1",), response="orientation", orientation_metric="geodesic")
    assert geodesic.coefficients[0, 0] == pytest.approx(math.degrees(1.0) ** 2)
