"""The Monte Carlo estimator: the paper's Monte Carlo columns, reproducibility, common random numbers, intervals."""

import numpy as np
import pytest

from robotol.design import ToleranceCases, tolerance_cases
from robotol.errors import RobotolError, UnknownNameError
from robotol.evaluate import analytic_estimate, joint_poses, montecarlo_estimate
from robotol.evaluate.montecarlo import BLOCK_SAMPLES, chunk_plan
from robotol.kinematics import load_robot

# One fixed seed. Across seeds 0..19, 12 of 20 keep every case of both tables within 0.1 dB: the 95 % interval of a
# 10,000-sample S/N is +-0.115 dB, so no seed-free bound that tight exists. The seed-free statement is the next
# test: the converged S/N is within 0.04 dB of the printed Monte Carlo columns in every case.
SEED = 0


def test_table1_monte_carlo_column_within_a_tenth_db(planar, table1):
    robot, inner, poses, _ = planar
    estimate = montecarlo_estimate(robot, inner, poses, samples=10_000, distribution="normal", k=1.0, seed=SEED)
    np.testing.assert_allclose(estimate.sn[:, 0], table1["monte_carlo_sn"], atol=0.1)
    assert estimate.evaluations == 16 * 10_000 and estimate.common_random_numbers


def test_table3_monte_carlo_column_within_a_tenth_db(rhino, table3):
    robot, inner, poses, _ = rhino
    estimate = montecarlo_estimate(robot, inner, poses, samples=10_000, seed=SEED)
    np.testing.assert_allclose(estimate.sn[:, 0], table3["monte_carlo_sn"], atol=0.1)
    assert estimate.evaluations == 320_000  # the paper's 32 x 10,000
    assert estimate.samples == 10_000 and estimate.distribution == "normal" and estimate.k == 1.0


def test_printed_monte_carlo_columns_match_the_converged_sn(planar, rhino, table1, table3):
    # Seed-free: the first-order value agrees with 1e6-sample Monte Carlo to < 0.01 dB here (test_analytic.py).
    for (robot, inner, poses, _), table in ((planar, table1), (rhino, table3)):
        converged = analytic_estimate(robot, inner, poses, distribution="normal", k=1.0).sn[:, 0]
        np.testing.assert_allclose(converged, table["monte_carlo_sn"], atol=0.04)


def test_same_seed_is_bit_identical_whatever_the_chunking(rhino):
    robot, inner, poses, _ = rhino
    cases = ToleranceCases(inner.parameters, inner.tolerances[:6])
    options = {"samples": 3 * BLOCK_SAMPLES + 123, "seed": 7, "response": "orientation"}
    for common in (True, False):
        reference = montecarlo_estimate(robot, cases, poses, common_random_numbers=common, **options)
        for chunking in ({"chunk_samples": 1}, {"chunk_samples": 2 * BLOCK_SAMPLES}, {"memory_bytes": 2**20}):
            other = montecarlo_estimate(robot, cases, poses, common_random_numbers=common, **options, **chunking)
            for field in ("mean_square", "sn", "sn_low", "mean_error", "mean_square_standard_error"):
                np.testing.assert_array_equal(getattr(other, field), getattr(reference, field))
    different = montecarlo_estimate(robot, cases, poses, **{**options, "seed": 8})
    assert not np.array_equal(different.sn, reference.sn)


def test_a_longer_run_starts_with_the_shorter_one(planar):
    robot, inner, poses, _ = planar
    cases = ToleranceCases(inner.parameters, inner.tolerances[:1])
    one = montecarlo_estimate(robot, cases, poses, samples=BLOCK_SAMPLES, seed=3)
    two = montecarlo_estimate(robot, cases, poses, samples=2 * BLOCK_SAMPLES, seed=3)
    three = montecarlo_estimate(robot, cases, poses, samples=2 * BLOCK_SAMPLES, seed=3, chunk_samples=1)
    np.testing.assert_array_equal(two.sn, three.sn)
    assert not np.array_equal(one.sn, two.sn)
    assert one.sn[0, 0] == pytest.approx(two.sn[0, 0], abs=0.3)


def test_common_random_numbers_make_case_differences_exact():
    # Doubling every tolerance of a nearly linear model lowers the S/N by 6.02 dB; with common random numbers the
    # sampling noise cancels from the difference, with independent draws it does not.
    robot = load_robot("planar2")
    poses = joint_poses(robot, [30.0, 60.0], degrees=True)
    cases = tolerance_cases(["a1", "theta1", "theta2"], [[0.01, 0.05, 0.05], [0.02, 0.1, 0.1]], degrees=True)
    common = montecarlo_estimate(robot, cases, poses, samples=2000, seed=1)
    independent = montecarlo_estimate(robot, cases, poses, samples=2000, seed=1, common_random_numbers=False)
    assert common.sn[0, 0] - common.sn[1, 0] == pytest.approx(20 * np.log10(2), abs=1e-3)
    assert abs(independent.sn[0, 0] - independent.sn[1, 0] - 20 * np.log10(2)) > 1e-3
    # Independent draws of case c do not depend on the other cases.
    alone = montecarlo_estimate(
        robot,
        ToleranceCases(cases.parameters, cases.tolerances[:1]),
        poses,
        samples=2000,
        seed=1,
        common_random_numbers=False,
    )
    np.testing.assert_array_equal(alone.sn[0], independent.sn[0])


def test_confidence_interval_and_progress(rhino):
    robot, inner, poses, _ = rhino
    cases = ToleranceCases(inner.parameters, inner.tolerances[[0, 31]])
    calls = []
    estimate = montecarlo_estimate(
        robot, cases, poses, samples=20_000, seed=2, chunk_samples=BLOCK_SAMPLES, progress=lambda *a: calls.append(a)
    )
    scale = 2 * poses.count  # progress is in evaluations: cases x samples x poses
    done = [4096, 8192, 12288, 16384, 20_000]
    assert calls == [(scale * count, scale * 20_000) for count in done]
    assert np.all(estimate.sn_low < estimate.sn) and np.all(estimate.sn < estimate.sn_high)
    # Normal deviations, nearly linear response: y^2 ~ scaled chi-square, so se(ms)/ms ~ sqrt(2 / N) roughly.
    half_width = estimate.sn_high - estimate.sn
    assert np.all((half_width > 0.03) & (half_width < 0.15))
    exact = analytic_estimate(robot, cases, poses).sn
    assert np.all((estimate.sn_low < exact) & (exact < estimate.sn_high))
    wider = montecarlo_estimate(robot, cases, poses, samples=20_000, seed=2, confidence=0.99)
    np.testing.assert_allclose((wider.sn_high - wider.sn) / half_width, 2.5758 / 1.95996, rtol=1e-4)


def test_chunk_plan_respects_the_memory_budget():
    from robotol.evaluate.budget import working_bytes

    for cases, poses, budget in ((32, 1, 64 * 2**20), (2, 1, 64 * 2**20), (32, 3, 2**24), (8, 10_000, 2**26)):
        plan = chunk_plan(cases, poses, 6, budget, samples=10 * BLOCK_SAMPLES)
        for blocks, group, pose in plan.tasks():
            evaluations = len(blocks) * BLOCK_SAMPLES * len(group) * len(pose)
            assert working_bytes(evaluations, 6) <= budget or evaluations == BLOCK_SAMPLES
    assert chunk_plan(2, 1, 5, 64 * 2**20).blocks_per_task > 1
    assert chunk_plan(1000, 10, 6, 2**24).case_group < 1000
    assert chunk_plan(8, 10_000, 6, 2**26).pose_chunk < 10_000  # poses are cut too
    forced = chunk_plan(4, 1, 2, 2**24, chunk_samples=5000)
    assert (forced.blocks_per_task, forced.case_group) == (2, 4)


def test_bad_options(planar):
    robot, inner, poses, _ = planar
    with pytest.raises(UnknownNameError, match="normal, uniform, truncated-normal"):
        montecarlo_estimate(robot, inner, poses, distribution="gauss")
    for bad in ({"samples": 1}, {"seed": -1}, {"k": 0.0}, {"confidence": 1.0}, {"memory_bytes": 10}):
        with pytest.raises(RobotolError):
            montecarlo_estimate(robot, inner, poses, **bad)
