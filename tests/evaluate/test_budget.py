"""The memory budget: every estimator cuts its work over poses too, and the cut never changes a result."""

import tracemalloc

import numpy as np
import pytest

from robotol.analysis import sobol_indices
from robotol.design import tolerance_factor
from robotol.design.factors import ToleranceCases
from robotol.evaluate import analytic_estimate, joint_poses, montecarlo_estimate, taguchi_estimate
from robotol.evaluate.budget import plan_tasks, working_bytes
from robotol.evaluate.montecarlo import BLOCK_SAMPLES
from robotol.kinematics import load_robot


@pytest.fixture(scope="module")
def puma_many_poses():
    """Puma 560, 3 tolerance cases of 4 factors, 300 poses within the joint limits."""
    robot = load_robot("puma560")
    rng = np.random.default_rng(11)
    low, high = robot.joint_limits.T
    poses = joint_poses(robot, rng.uniform(low, high, size=(300, robot.n_joints)))
    factors = [
        tolerance_factor("a2", [0.0001, 0.0002]),
        tolerance_factor("d3", [0.0001, 0.0002]),
        tolerance_factor("theta2", [0.01, 0.02], degrees=True),
        tolerance_factor("alpha3", [0.01, 0.02], degrees=True),
    ]
    tolerances = np.array([[f.tolerances[level] for f in factors] for level in (0, 1, 0)])
    tolerances[2, 0] = factors[0].tolerances[1]
    tolerances[:, 2:] = np.radians(tolerances[:, 2:])
    return robot, ToleranceCases(tuple(f.parameter for f in factors), tolerances), poses


def test_every_task_fits_the_budget_whatever_the_poses():
    for poses in (1, 100, 10_000, 1_000_000):
        plan = plan_tasks(8, 40_000, poses, 6, 32 * 2**20, BLOCK_SAMPLES)
        assert plan.pose_chunk <= poses
        for blocks, cases, pose in plan.tasks():
            evaluations = len(blocks) * BLOCK_SAMPLES * len(cases) * len(pose)
            assert working_bytes(evaluations, 6) <= 32 * 2**20
        covered = {(c, p) for _, cases, pose in plan.tasks() for c in cases for p in (pose.start, pose.stop - 1)}
        assert {c for c, _ in covered} == set(range(8))


def test_montecarlo_peak_memory_stays_within_the_budget(puma_many_poses):
    robot, cases, poses = puma_many_poses
    budget = 8 * 2**20
    # Unbounded, one block of the three cases at the 300 poses would hold 3.7e6 errors and their poses (> 300 MB).
    tracemalloc.start()
    try:
        montecarlo_estimate(robot, cases, poses, samples=BLOCK_SAMPLES, seed=1, memory_bytes=budget)
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert peak < 2 * budget


def test_pose_chunked_results_equal_unchunked_bit_for_bit(puma_many_poses):
    robot, cases, poses = puma_many_poses
    spec_poses = np.arange(poses.count) % 3 != 1  # the worst pose per robot spans the pose chunks
    options = {"samples": BLOCK_SAMPLES + 500, "seed": 4, "limit": 0.0004, "spec_poses": spec_poses}
    whole = montecarlo_estimate(robot, cases, poses, memory_bytes=2**30, **options)
    cut = montecarlo_estimate(robot, cases, poses, memory_bytes=2**20, **options)
    assert plan_tasks(3, options["samples"], poses.count, 6, 2**20, BLOCK_SAMPLES).pose_chunk < poses.count
    for name in ("mean_square", "sn", "sn_low", "mean_error", "mean_square_standard_error"):
        np.testing.assert_array_equal(getattr(cut, name), getattr(whole, name))
    for name in ("within", "within_all", "quantiles", "worst_quantiles", "pooled_quantiles", "capability"):
        np.testing.assert_array_equal(getattr(cut.population, name), getattr(whole.population, name))
    np.testing.assert_array_equal(cut.population.counts.worst_histogram, whole.population.counts.worst_histogram)
    np.testing.assert_array_equal(cut.population.counts.worst_sum, whole.population.counts.worst_sum)
    assert 0 < whole.population.within_all.min() < options["samples"]  # the limit bites: the test can fail


def test_taguchi_analytic_and_sobol_cut_over_poses(puma_many_poses):
    robot, cases, poses = puma_many_poses
    np.testing.assert_array_equal(
        taguchi_estimate(robot, cases, poses, memory_bytes=2**20).mean_square,
        taguchi_estimate(robot, cases, poses, memory_bytes=2**30).mean_square,
    )
    np.testing.assert_array_equal(
        analytic_estimate(robot, cases, poses, memory_bytes=2**20).mean_square,
        analytic_estimate(robot, cases, poses, memory_bytes=2**30).mean_square,
    )
    few = joint_poses(robot, poses.joints[:40])
    small = sobol_indices(robot, few, cases.parameters, cases.tolerances[0], samples=64, memory_bytes=2**20)
    large = sobol_indices(robot, few, cases.parameters, cases.tolerances[0], samples=64, memory_bytes=2**30)
    np.testing.assert_array_equal(small.total, large.total)


def test_montecarlo_deviation_sets_are_held_within_the_budget():
    # A single pose and many cases: the task's errors are small, but the flat deviation sets (every parameter of
    # the robot, toleranced or not, per case and sample) of all its cases at once were over twice the budget.
    robot = load_robot("puma560")
    poses = joint_poses(robot, np.zeros((1, robot.n_joints)))
    factor = tolerance_factor("a2", [0.0001, 0.0002])
    cases = ToleranceCases((factor.parameter,), np.linspace(0.0001, 0.0002, 16)[:, np.newaxis])
    budget = 16 * 2**20
    tracemalloc.start()
    try:
        montecarlo_estimate(robot, cases, poses, samples=10 * BLOCK_SAMPLES, seed=2, memory_bytes=budget)
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert peak < budget, peak / budget


@pytest.mark.parametrize(
    ("name", "case_count", "pose_count", "mebibytes", "common"),
    [("planar2", 1, 1, 16, True), ("puma560", 1, 4, 32, True), ("puma560", 4, 4, 32, False)],
)
def test_a_montecarlo_task_that_fills_its_plan_stays_within_the_budget(name, case_count, pose_count, mebibytes, common):
    # Few cases x poses: what a task holds per sample (draws, deviation sets of every parameter) outweighs its
    # errors unless it is bounded by a block.
    from robotol.evaluate.montecarlo import chunk_plan

    robot = load_robot(name)
    low, high = robot.joint_limits.T
    poses = joint_poses(robot, np.random.default_rng(1).uniform(low, high, size=(pose_count, robot.n_joints)))
    parameters = ("a1", "a2", "theta1") if name == "planar2" else ("a2", "d3", "theta2")
    cases = ToleranceCases(parameters, np.full((case_count, 3), 1e-4))
    budget = mebibytes * 2**20
    plan = chunk_plan(
        case_count,
        pose_count,
        robot.n_joints,
        budget,
        samples=10**8,
        population=False,
        draws_per_sample=3 * (1 if common else case_count),
    )
    samples = plan.blocks_per_task * BLOCK_SAMPLES  # one task, as large as the plan allows
    assert samples >= 30 * BLOCK_SAMPLES
    tracemalloc.start()
    try:
        montecarlo_estimate(
            robot, cases, poses, samples=samples, seed=1, memory_bytes=budget, common_random_numbers=common
        )
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert peak < budget
