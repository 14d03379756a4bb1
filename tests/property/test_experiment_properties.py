"""Properties of the crossed experiment and the estimators (hypothesis)."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from robotol.design import crossed_experiment, noise_plan, tolerance_cases
from robotol.evaluate import analytic_estimate, joint_poses, montecarlo_estimate, taguchi_errors, taguchi_estimate
from robotol.evaluate.montecarlo import BLOCK_SAMPLES
from robotol.kinematics import forward_kinematics, load_robot, rotation_angle

RHINO = load_robot("rhino")
PARAMETERS = RHINO.parameter_names()
tolerance = st.floats(min_value=1e-4, max_value=0.05)


@st.composite
def experiments(draw):
    count = draw(st.integers(min_value=1, max_value=6))
    names = draw(st.permutations(PARAMETERS).map(lambda values: list(values[:count])))
    cases = draw(st.integers(min_value=1, max_value=3))
    values = np.array(draw(st.lists(tolerance, min_size=count * cases, max_size=count * cases))).reshape(cases, count)
    joints = np.array(draw(st.lists(st.floats(-3.0, 3.0), min_size=10, max_size=10))).reshape(2, 5)
    levels = draw(st.sampled_from([2, 3]))
    return (
        tolerance_cases(names, values),
        joint_poses(RHINO, joints),
        noise_plan(count, levels=levels),
    )


@settings(max_examples=25, deadline=None)
@given(experiments())
def test_deviation_sets_touch_only_the_factors_by_plus_minus_tolerance(experiment_inputs):
    cases, _, plan = experiment_inputs
    experiment = crossed_experiment(RHINO, cases, plan)
    deviations = experiment.deviation_sets().reshape(cases.cases, plan.runs, -1)
    others = np.setdiff1d(np.arange(4 * RHINO.n_joints), experiment.parameter_indices)
    assert np.all(deviations[..., others] == 0.0)
    np.testing.assert_allclose(
        deviations[..., experiment.parameter_indices], plan.multipliers[np.newaxis] * cases.tolerances[:, np.newaxis]
    )


@settings(max_examples=15, deadline=None)
@given(experiments())
def test_batched_taguchi_equals_a_loop(experiment_inputs):
    cases, poses, plan = experiment_inputs
    experiment = crossed_experiment(RHINO, cases, plan)
    errors = taguchi_errors(experiment, poses, response="orientation", orientation_metric="geodesic")
    deviations = experiment.deviation_sets()
    for case in range(cases.cases):
        for run in range(plan.runs):
            for pose in range(poses.count):
                single = forward_kinematics(RHINO, poses.joints[pose], deviations[case, run])
                angle = np.degrees(rotation_angle(poses.rotation[pose], single.rotation))
                np.testing.assert_allclose(errors[case, run, pose], angle, rtol=1e-9, atol=1e-12)


@settings(max_examples=15, deadline=None)
@given(experiments())
def test_two_level_taguchi_and_normal_analytic_agree_for_small_tolerances(experiment_inputs):
    # A strength-2 two-level array makes the outer-run mean of (J delta)^2 equal sum t_f^2 |J_f|^2 exactly; the
    # S/N differ only by the second-order terms of the kinematics.
    cases, poses, _ = experiment_inputs
    small = tolerance_cases(cases.parameters, cases.tolerances * 1e-3)
    taguchi = taguchi_estimate(RHINO, small, poses, noise=noise_plan(len(cases.parameters)))
    analytic = analytic_estimate(RHINO, small, poses)
    # Compared as mean squares: a parameter that cannot move the response (theta5 for the tool point) gives 0
    # against rounding residue of the Jacobian, i.e. infinite S/N on one side only.
    np.testing.assert_allclose(taguchi.mean_square, analytic.mean_square, rtol=2e-3, atol=1e-20)


@settings(max_examples=10, deadline=None)
@given(experiments(), st.integers(min_value=1, max_value=3 * BLOCK_SAMPLES), st.integers(0, 2**32))
def test_monte_carlo_does_not_depend_on_the_chunk_length(experiment_inputs, chunk, seed):
    cases, poses, _ = experiment_inputs
    options = {"samples": 2 * BLOCK_SAMPLES + 17, "seed": seed, "response": "position"}
    reference = montecarlo_estimate(RHINO, cases, poses, **options)
    chunked = montecarlo_estimate(RHINO, cases, poses, chunk_samples=chunk, **options)
    np.testing.assert_array_equal(chunked.mean_square, reference.mean_square)
