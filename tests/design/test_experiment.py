"""The crossed inner x outer experiment: deviation sets."""

import numpy as np
import pytest

from robotol.design import crossed_experiment, full_factorial_design, noise_plan, tolerance_factor
from robotol.errors import DesignError, UnknownNameError
from robotol.kinematics import load_robot


def test_deviation_sets_put_plus_minus_tolerance_on_the_factors_only():
    robot = load_robot("planar2")
    factors = [tolerance_factor("a1", [0.015, 0.03]), tolerance_factor("theta2", [0.15, 0.3], degrees=True)]
    inner = full_factorial_design(factors)
    experiment = crossed_experiment(robot, inner, noise_plan(2, array="L4", columns=[0, 1]))
    # The flat parameter vector: the (2, 4) DH table, then the twelve base and tool parameters.
    flat = experiment.deviation_sets()
    assert flat.shape == (4, 4, 2 * 4 + 12) and np.all(flat[..., 8:] == 0.0)
    deviations = flat[..., :8].reshape(4, 4, 2, 4)
    assert experiment.runs == 16 and experiment.outer_runs == 4
    # Case 4 (both loose), run 1 (both at nominal - tol): a1 -= 0.03, theta2 -= 0.3 deg, all else zero.
    expected = np.zeros((2, 4))
    expected[0, 2] = -0.03
    expected[1, 0] = -np.radians(0.3)
    np.testing.assert_allclose(deviations[3, 0], expected)
    mask = np.ones((2, 4), dtype=bool)
    mask[0, 2] = mask[1, 0] = False
    assert np.all(deviations[..., mask] == 0.0)
    np.testing.assert_allclose(np.abs(deviations[:, :, 0, 2]), inner.tolerances[:, [0]] * np.ones((1, 4)))
    np.testing.assert_array_equal(experiment.deviation_sets(slice(1, 2)), flat[1:2])


def test_automatic_noise_and_mismatches():
    robot = load_robot("rhino")
    inner = full_factorial_design([tolerance_factor(f"theta{i}", [0.05, 0.1], degrees=True) for i in range(1, 6)])
    assert crossed_experiment(robot, inner).noise.array.name == "L8(2^7)"
    assert crossed_experiment(robot, inner, noise_plan(5, array="L16", columns=[0, 1, 3, 7, 14])).runs == 512
    with pytest.raises(DesignError, match="5 parameters"):
        crossed_experiment(robot, inner, noise_plan(4))
    planar = load_robot("planar2")
    with pytest.raises(UnknownNameError, match=r"links 1\.\.2"):
        crossed_experiment(planar, inner)
