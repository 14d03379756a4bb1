"""ISO 9283 AP and RP: closed forms on a robot linear in its joints, fixed offsets, the nominal robot, seeding."""

import math

import numpy as np
import pytest

from robotol.errors import RobotolError
from robotol.evaluate import (
    JointNoise,
    iso9283_population,
    iso9283_units,
    joint_noise,
    joint_poses,
    population_statistics,
)
from robotol.evaluate.iso9283 import BLOCK_ROBOTS, robots_per_evaluation
from robotol.kinematics import Robot, forward_kinematics, load_robot, rpy_angles

HALF_PI = math.pi / 2


@pytest.fixture(scope="module")
def cartesian():
    """Three orthogonal prismatic joints: the tool position is the joint vector in a rotated frame (exactly linear)."""
    robot = Robot(
        name="cartesian",
        convention="standard",
        joint_types=("prismatic", "prismatic", "prismatic"),
        dh=[[0.0, 0.0, 0.0, -HALF_PI], [-HALF_PI, 0.0, 0.0, -HALF_PI], [0.0, 0.0, 0.0, 0.0]],
        joint_limits=[[-2.0, 2.0]] * 3,
    )
    poses = joint_poses(robot, [[0.5, 0.2, 0.3], [1.0, -0.5, 0.8]], names=["A", "B"])
    return robot, poses


def test_cartesian_robot_is_linear_with_orthonormal_axes(cartesian):
    robot, _ = cartesian
    origin = forward_kinematics(robot, np.zeros(3)).position
    axes = np.stack([forward_kinematics(robot, np.eye(3)[joint]).position - origin for joint in range(3)])
    np.testing.assert_allclose(axes @ axes.T, np.eye(3), atol=1e-15)
    joints = np.array([0.3, -1.1, 0.7])
    np.testing.assert_allclose(forward_kinematics(robot, joints).position, origin + joints @ axes, atol=1e-15)


def _maxwell_rp(sigma: float) -> float:
    """mean + 3 standard deviations of |y| for y ~ N(0, sigma^2 I_3) (the Maxwell distribution)."""
    mean = 2.0 * math.sqrt(2.0 / math.pi) * sigma
    return mean + 3.0 * math.sqrt(3.0 * sigma**2 - mean**2)


def _independent_rp(rng, sigma: float, cycles: int, replicates: int) -> np.ndarray:
    """RP of isotropic Gaussian positions computed directly from the standard's definition."""
    points = rng.normal(0.0, sigma, size=(replicates, cycles, 3))
    distances = np.sqrt(((points - points.mean(axis=1, keepdims=True)) ** 2).sum(axis=2))
    return distances.mean(axis=1) + 3.0 * distances.std(axis=1, ddof=1)


def test_rp_of_linear_robot_matches_the_closed_form(cartesian):
    robot, poses = cartesian
    sigma, cycles, robots = 1e-3, 1000, 512
    noise = joint_noise(robot, {1: ("normal", sigma), 2: ("normal", sigma), 3: ("normal", sigma)})
    units = iso9283_units(robot, poses, np.zeros((robots, 3, 4)), noise=noise, cycles=cycles, seed=3)
    # A point minus the barycentre of n is normal with variance (1 - 1/n) sigma^2 per axis.
    expected = _maxwell_rp(sigma * math.sqrt(1.0 - 1.0 / cycles))
    for pose in range(poses.count):
        values = units.rp[:, pose]
        half_width = 4.0 * values.std(ddof=1) / math.sqrt(robots)
        # The sample standard deviation underestimates by a relative O(1/n): about 2e-4 of RP here.
        assert abs(values.mean() - expected) < half_width + 5e-4 * expected
        assert half_width < 0.01 * expected  # the check has teeth: a 1 % error in RP would fail it


def test_rp_at_thirty_cycles_matches_an_independent_simulation(cartesian):
    robot, poses = cartesian
    sigma, robots = 2e-4, 2048
    noise = JointNoise(("normal", "normal", "normal"), [sigma] * 3)
    units = iso9283_units(robot, poses, np.zeros((robots, 3, 4)), noise=noise, seed=11)
    reference = _independent_rp(np.random.default_rng(2024), sigma, 30, 20_000)
    for pose in range(poses.count):
        values = units.rp[:, pose]
        standard_error = math.hypot(values.std(ddof=1) / math.sqrt(robots), reference.std(ddof=1) / math.sqrt(20_000))
        assert abs(values.mean() - reference.mean()) < 4.0 * standard_error
    # RP over 30 cycles is, on average, a few per cent below the population mean + 3 sigma (S_l is biased low).
    assert units.rp.mean() < _maxwell_rp(sigma)


def test_ap_of_a_fixed_offset_equals_the_offset(cartesian):
    robot, poses = cartesian
    deviations = np.zeros((2, 3, 4))
    deviations[0, 0, 1] = 0.003  # d1 of unit 0: the whole arm moves 3 mm along the first joint's axis
    deviations[1, 1, 1] = -0.002
    deviations[1, 2, 1] = 0.0015
    units = iso9283_units(robot, poses, deviations, cycles=5)
    np.testing.assert_allclose(units.ap[0], 0.003, rtol=1e-12)
    np.testing.assert_allclose(units.ap[1], math.hypot(0.002, 0.0015), rtol=1e-12)
    np.testing.assert_allclose(units.rp, 0.0, atol=1e-15)


def test_ap_of_a_base_offset_on_the_puma_is_that_offset_at_every_pose():
    robot = load_robot("puma560")
    poses = joint_poses(robot, [[0, 45, -180, 0, 45, 0], [30, -30, -210, 20, 60, 10]], degrees=True)
    deviations = np.zeros((1, 6, 4))
    deviations[0, 0, 1] = 4e-4  # d1 is along the fixed base axis z0: a pure translation of the tool
    noise = joint_noise(robot, {joint: ("normal", 1e-5) for joint in range(1, 7)})
    units = iso9283_units(robot, poses, deviations, noise=noise, cycles=30, seed=1)
    nominal = iso9283_units(robot, poses, np.zeros((1, 6, 4)), noise=noise, cycles=30, seed=1)
    # The same noise draws: the barycentres differ by exactly the offset, and the RP is unchanged.
    np.testing.assert_allclose(units.barycentre - nominal.barycentre, [[[0, 0, 4e-4]] * 2], atol=1e-15)
    np.testing.assert_allclose(units.rp, nominal.rp, rtol=1e-9)
    noise_free = iso9283_units(robot, poses, deviations, cycles=2)
    np.testing.assert_allclose(noise_free.ap, 4e-4, rtol=1e-9)
    np.testing.assert_allclose(noise_free.orientation_accuracy, 0.0, atol=1e-15)


def test_orientation_accuracy_of_a_base_joint_offset_is_that_angle_about_z():
    robot = load_robot("puma560")
    poses = joint_poses(robot, [[10, 30, -170, 20, 30, 40], [30, -30, -210, 20, 60, 10]], degrees=True)
    # Away from b = +-90 deg, where a and c are not defined apart (the first pose of the other tests is there).
    assert np.all(np.abs(np.degrees(rpy_angles(poses.rotation)[:, 1])) < 80)
    deviations = np.zeros((1, 6, 4))
    deviations[0, 0, 0] = 1e-3  # theta1 turns the whole arm about the base z axis: only the angle c moves
    units = iso9283_units(robot, poses, deviations, cycles=2)
    np.testing.assert_allclose(units.orientation_accuracy[0], [[0.0, 0.0, 1e-3]] * 2, atol=1e-12)
    np.testing.assert_allclose(units.orientation_repeatability, 0.0, atol=1e-15)


def test_nominal_robot_has_zero_ap_and_rp_from_noise_alone():
    robot = load_robot("ur5")
    poses = joint_poses(robot, [[0, -90, 90, -90, -90, 0], [45, -60, 100, -130, -90, 20]], degrees=True)
    parameters = ["theta2", "a2", "a3"]
    zero = iso9283_population(robot, poses, parameters, np.zeros(3), robots=100)
    np.testing.assert_allclose(zero.ap, 0.0, atol=1e-15)
    np.testing.assert_allclose(zero.rp, 0.0, atol=1e-15)
    noise = joint_noise(robot, {2: ("uniform", 1e-5), 3: ("quantisation", 2e-5)})
    noisy = iso9283_population(robot, poses, parameters, np.zeros(3), robots=100, noise=noise, seed=5)
    direct = iso9283_units(robot, poses, np.zeros((100, 6, 4)), noise=noise, seed=5)
    np.testing.assert_array_equal(noisy.rp, direct.rp)
    assert np.all(noisy.rp > 0)
    # AP from noise alone is the barycentre's scatter, of order RP / sqrt(cycles).
    assert np.all(noisy.ap < noisy.rp / 2)


def test_seeded_results_are_bit_identical_whatever_the_memory_budget():
    robot = load_robot("puma560")
    poses = joint_poses(robot, [[0, 45, -180, 0, 45, 0], [30, -30, -210, 20, 60, 10]], degrees=True)
    noise = joint_noise(robot, {joint: ("normal", 2e-5) for joint in range(1, 7)})
    arguments = (robot, poses, ["theta2", "theta3", "a2"], np.array([1e-4, 1e-4, 1e-4]))
    large = iso9283_population(*arguments, robots=3 * BLOCK_ROBOTS + 5, noise=noise, seed=9)
    small = iso9283_population(*arguments, robots=3 * BLOCK_ROBOTS + 5, noise=noise, seed=9, memory_bytes=2**20)
    fewer = iso9283_population(*arguments, robots=BLOCK_ROBOTS + 1, noise=noise, seed=9)
    for name in ("ap", "rp", "orientation_accuracy", "orientation_repeatability", "barycentre"):
        np.testing.assert_array_equal(getattr(large, name), getattr(small, name))
        np.testing.assert_array_equal(getattr(large, name)[: BLOCK_ROBOTS + 1], getattr(fewer, name))
    other = iso9283_population(*arguments, robots=3 * BLOCK_ROBOTS + 5, noise=noise, seed=10)
    assert not np.array_equal(large.ap, other.ap)
    assert large.evaluations == (3 * BLOCK_ROBOTS + 5) * 30 * 2


def test_a_block_split_unit_by_unit_gives_the_same_bits():
    robot = load_robot("puma560")
    poses = joint_poses(robot, [[0, 45, -180, 0, 45, 0], [30, -30, -210, 20, 60, 10]], degrees=True)
    noise = joint_noise(robot, {joint: ("uniform", 2e-5) for joint in range(1, 7)})
    arguments = (robot, poses, ["theta2", "a2"], np.array([1e-4, 1e-4]))
    # 400 cycles x 2 poses: about 2 MB per unit, so a 1 MiB budget evaluates one unit at a time.
    assert robots_per_evaluation(400, 2, 6, 2**20) == 1
    whole = iso9283_population(*arguments, robots=70, noise=noise, cycles=400, seed=4)
    split = iso9283_population(*arguments, robots=70, noise=noise, cycles=400, seed=4, memory_bytes=2**20)
    np.testing.assert_array_equal(whole.rp, split.rp)
    np.testing.assert_array_equal(whole.orientation_accuracy, split.orientation_accuracy)


def test_noise_kinds_have_their_spread():
    noise = JointNoise(("normal", "uniform", "quantisation", "none"), [0.5, 0.5, 0.5, 0.0])
    draws = noise.draw(np.random.default_rng(0), (200_000,))
    np.testing.assert_allclose(noise.standard_deviation, [0.5, 0.5 / math.sqrt(3), 0.5 / math.sqrt(12), 0.0])
    np.testing.assert_allclose(draws.std(axis=0), noise.standard_deviation, rtol=0.01)
    assert np.abs(draws[:, 1]).max() <= 0.5 and np.abs(draws[:, 2]).max() <= 0.25
    assert np.all(draws[:, 3] == 0.0)


def test_statistics_fractions_within_limits():
    robot = load_robot("puma560")
    poses = joint_poses(robot, [[0, 45, -180, 0, 45, 0], [30, -30, -210, 20, 60, 10]], degrees=True)
    units = iso9283_population(robot, poses, ["theta2"], np.array([1e-4]), robots=500, seed=1)
    limit = float(np.median(units.ap.max(axis=1)))
    statistics = population_statistics(units, ap_limit=limit, rp_limit=1.0)
    assert statistics.ap_within_all == pytest.approx(np.mean(np.all(units.ap <= limit, axis=1)))
    assert 0.45 <= statistics.ap_within_all <= 0.55
    assert statistics.rp_within_all == 1.0
    assert statistics.both_within_all == statistics.ap_within_all
    np.testing.assert_allclose(statistics.ap_quantiles[0], np.median(units.ap, axis=0))
    assert np.all(statistics.ap_within >= statistics.ap_within_all)


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda robot, poses: iso9283_units(robot, poses, np.zeros((1, 6, 4)), cycles=1), "cycles must be"),
        (lambda robot, poses: iso9283_units(robot, poses, np.zeros((1, 6, 4)), cycles=2.5), "cycles must be"),
        (lambda robot, poses: iso9283_population(robot, poses, ["a2"], [1e-4], robots=0), "robots must be"),
        (lambda robot, poses: iso9283_population(robot, poses, ["a2"], [-1e-4]), "tolerances must be"),
        (lambda robot, poses: JointNoise(("normal",) * 6, [0.0] * 6), "must be finite and > 0"),
        (lambda robot, poses: JointNoise(("gauss",) * 6, [1.0] * 6), "unknown noise kind"),
        (lambda robot, poses: joint_noise(robot, {7: ("normal", 1.0)}), "has joints 1..6"),
    ],
)
def test_bad_input_is_a_one_line_error(call, message):
    robot = load_robot("puma560")
    poses = joint_poses(robot, [[0, 45, -180, 0, 45, 0]], degrees=True)
    with pytest.raises(RobotolError, match=message) as raised:
        call(robot, poses)
    assert "\n" not in str(raised.value)


@pytest.mark.parametrize("limit", [0.0, -1.0, math.nan, math.inf])
def test_bad_limit_is_refused(limit):
    robot = load_robot("puma560")
    poses = joint_poses(robot, [[0, 45, -180, 0, 45, 0]], degrees=True)
    units = iso9283_units(robot, poses, np.zeros((1, 6, 4)), cycles=2)
    with pytest.raises(RobotolError, match="limit must be a finite length > 0"):
        population_statistics(units, ap_limit=limit)


def test_rp_hardly_depends_on_the_units_deviations():
    # Fixed deviations move every visit of a unit alike: RP changes only at second order (the docs rely on it).
    robot = load_robot("puma560")
    poses = joint_poses(robot, [[10, 30, -170, 20, 30, 40], [30, -30, -210, 20, 60, 10]], degrees=True)
    noise = joint_noise(robot, {joint: ("normal", 2e-5) for joint in range(1, 7)})
    parameters = ["theta2", "theta3", "a2", "d4"]
    built = iso9283_population(
        robot, poses, parameters, np.array([6e-4, 6e-4, 3.5e-4, 3.5e-4]), robots=128, noise=noise, seed=8
    )
    nominal = iso9283_units(robot, poses, np.zeros((128, 6, 4)), noise=noise, seed=8)
    assert built.ap.mean() > 20 * nominal.ap.mean()
    np.testing.assert_allclose(built.rp, nominal.rp, rtol=1e-2)
