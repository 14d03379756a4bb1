"""Table 4: the correct orientation S/N, and the as-published recomputation (anomaly 4 of docs/paper.md)."""

from pathlib import Path

import numpy as np
import pytest

from robotol.design import full_factorial_design, tolerance_factor
from robotol.evaluate import joint_poses, montecarlo_estimate, taguchi_estimate
from robotol.kinematics import load_robot
from robotol.paper.noise import paper_noise_plan
from robotol.paper.table4 import as_published_sn, table4_as_published

TABLE4 = Path(__file__).resolve().parents[1] / "data" / "experiment" / "table4_rhino_orientation.csv"


@pytest.fixture(scope="module")
def rhino():
    """(robot, inner design, poses, noise plan) of the paper's Section 4.2."""
    robot = load_robot("rhino")
    factors = [tolerance_factor(f"theta{index}", [0.05, 0.10], degrees=True) for index in range(1, 6)]
    poses = joint_poses(robot, (22.881, 70.350, 100.075, -228.676, 126.276), degrees=True)
    return robot, full_factorial_design(factors), poses, paper_noise_plan("rhino")


@pytest.fixture(scope="module")
def table4():
    """The printed Table 4 columns, by header name."""
    lines = [line for line in TABLE4.read_text(encoding="utf-8").splitlines() if not line.startswith("#")]
    rows = np.array([[float(value) for value in line.split(",")] for line in lines[1:]])
    return {key: rows[:, index] for index, key in enumerate(lines[0].split(","))}


def test_as_published_function_reproduces_printed_table4(rhino, table4):
    robot, inner, poses, noise = rhino
    recomputed = table4_as_published(robot, inner, poses, noise)[:, 0]
    np.testing.assert_allclose(recomputed, table4["taguchi_sn"], atol=0.001)
    # The Monte Carlo column is reproduced the same way, to within its sampling noise.
    sampled = montecarlo_estimate(robot, inner, poses, samples=10_000, seed=0, response="orientation")
    np.testing.assert_allclose(
        as_published_sn(np.radians(sampled.mean_error))[:, 0], table4["monte_carlo_sn"], atol=0.05
    )


def test_correct_table4_falls_by_six_db_when_every_tolerance_doubles(rhino, table4):
    robot, inner, poses, noise = rhino
    correct = taguchi_estimate(robot, inner, poses, noise=noise, response="orientation", orientation_metric="rpy")
    sn = correct.sn[:, 0]
    assert sn[0] - sn[31] == np.float64(sn[0] - sn[31])
    np.testing.assert_allclose(sn[0] - sn[31], 20 * np.log10(2), atol=0.01)
    assert table4["taguchi_sn"][0] - table4["taguchi_sn"][31] > 16.9  # the printed column falls 16.99 dB
    # Per case, from e^2 in degrees: cases 1 and 2 differ (theta5 matters for orientation), unlike the printed
    # column's monotone fall every case is not lower than the one before.
    assert not np.all(np.diff(sn) < 0)
    assert correct.unit == "deg"


def test_as_published_sn_is_a_running_sum():
    mean_error = np.array([0.1, 0.2, 0.3])
    np.testing.assert_allclose(as_published_sn(mean_error), -10 * np.log10([0.1, 0.3, 0.6]))
