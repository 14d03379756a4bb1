"""The Taguchi estimator against the paper's Tables 1 and 3, closed forms, and its evaluation counts."""

import numpy as np
import pytest

from robotol.design import crossed_experiment, noise_plan, tolerance_cases
from robotol.errors import UnknownNameError
from robotol.evaluate import joint_poses, taguchi_errors, taguchi_estimate
from robotol.kinematics import forward_kinematics


def test_table1_taguchi_column_to_printed_decimals(planar, table1):
    robot, inner, poses, noise = planar
    estimate = taguchi_estimate(robot, inner, poses, noise=noise)
    computed = estimate.sn[:, 0]
    printed = table1["taguchi_sn"]
    exact = np.ones(16, dtype=bool)
    exact[[7, 11, 12]] = False  # cases 8 and 12: rounding boundary; case 13: misprint (docs/paper.md, anomaly 1)
    np.testing.assert_array_equal(np.round(computed[exact], 2), printed[exact])
    np.testing.assert_allclose(computed[[7, 11]], printed[[7, 11]], atol=0.01)
    assert abs(computed[12] - 23.51) < 0.005  # the printed 23.32 is wrong; the paper's own MC column says 23.49
    assert estimate.evaluations == 16 * 8
    assert estimate.unit == "cm" and estimate.response == "position" and estimate.orientation_metric is None


def test_table3_taguchi_column_within_a_hundredth_db(rhino, table3):
    robot, inner, poses, noise = rhino
    estimate = taguchi_estimate(robot, inner, poses, noise=noise)
    np.testing.assert_allclose(estimate.sn[:, 0], table3["taguchi_sn"], atol=0.01)
    assert estimate.evaluations == 512  # the paper's 32 x 16
    assert estimate.noise_array == "L16(2^15)" and estimate.noise_columns == (0, 1, 3, 7, 14)


def test_errors_match_a_loop_of_single_forward_kinematics_calls(rhino):
    robot, inner, poses, noise = rhino
    experiment = crossed_experiment(robot, inner, noise)
    errors = taguchi_errors(experiment, poses)
    deviations = experiment.deviation_sets()
    for case, run in [(0, 0), (5, 9), (31, 15)]:
        pose = forward_kinematics(robot, poses.joints[0], deviations[case, run])
        assert errors[case, run, 0] == pytest.approx(np.linalg.norm(pose.position - poses.position[0]), rel=1e-12)


def test_chunking_does_not_change_the_result(rhino):
    robot, inner, poses, noise = rhino
    experiment = crossed_experiment(robot, inner, noise)
    whole = taguchi_errors(experiment, poses, response="orientation")
    tiny = taguchi_errors(experiment, poses, response="orientation", memory_bytes=2**20)
    np.testing.assert_array_equal(whole, tiny)


def test_planar_closed_form_for_one_joint_tolerance():
    # Only theta1 toleranced: the tip moves on a circle of radius L1 + L2 = 18, chord 2 * 18 * sin(t / 2).
    from robotol.kinematics import load_robot

    robot = load_robot("planar2")
    cases = tolerance_cases(["theta1"], [[0.3], [1.0]], degrees=True)
    poses = joint_poses(robot, [[0.0, 0.0], [0.0, 90.0]], degrees=True, names=["straight", "bent"])
    estimate = taguchi_estimate(robot, cases, poses, noise=noise_plan(1, array="L4", columns=[0]))
    radius = np.array([18.0, np.hypot(10.0, 8.0)])
    chord = 2.0 * radius[np.newaxis, :] * np.sin(np.radians([[0.3], [1.0]]) / 2.0)
    np.testing.assert_allclose(estimate.mean_square, chord**2, rtol=1e-12)
    np.testing.assert_allclose(estimate.sn_worst, estimate.sn[:, 0])  # the straight arm is the worse pose
    np.testing.assert_allclose(estimate.sn_mean, estimate.sn.mean(axis=1))
    assert estimate.evaluations == 2 * 4 * 2
    assert estimate.pose_names == ("straight", "bent")


def test_three_level_noise_has_a_lower_mean_square(planar):
    robot, inner, poses, _ = planar
    two = taguchi_estimate(robot, inner, poses, noise=noise_plan(4, levels=2))
    three = taguchi_estimate(robot, inner, poses, noise=noise_plan(4, levels=3))
    # The zero level carries no deviation: E[m^2] over (-1, 0, 1) is 2/3, so about 1.76 dB higher S/N.
    np.testing.assert_allclose(three.sn[:, 0] - two.sn[:, 0], 10 * np.log10(1.5), atol=0.02)
    assert three.noise_levels == 3 and three.outer_runs == 9


def test_orientation_metrics_agree_for_small_errors(rhino):
    robot, inner, poses, noise = rhino
    rpy = taguchi_estimate(robot, inner, poses, noise=noise, response="orientation")
    geodesic = taguchi_estimate(robot, inner, poses, noise=noise, response="orientation", orientation_metric="geodesic")
    assert rpy.unit == "deg" and rpy.orientation_metric == "rpy" and geodesic.orientation_metric == "geodesic"
    # The RPY error is not the rotation angle (the RPY chart is not isometric), but both are degrees-sized.
    assert np.all(np.abs(rpy.sn - geodesic.sn) < 10.0)
    assert not np.allclose(rpy.sn, geodesic.sn)


def test_bad_options_name_the_valid_choices(planar):
    robot, inner, poses, noise = planar
    with pytest.raises(UnknownNameError, match="position, orientation"):
        taguchi_estimate(robot, inner, poses, noise=noise, response="pose")
    with pytest.raises(UnknownNameError, match="rpy, geodesic"):
        taguchi_estimate(robot, inner, poses, noise=noise, response="orientation", orientation_metric="euler")
