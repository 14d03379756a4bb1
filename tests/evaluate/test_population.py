"""Population statistics: exact merging, Clopper-Pearson, quantiles, and the closed-form yields of a planar arm."""

import itertools
import math

import numpy as np
import pytest
from scipy import integrate, special

from robotol.design import ToleranceCases
from robotol.errors import RobotolError
from robotol.evaluate import joint_poses, montecarlo_estimate
from robotol.evaluate.analytic_yield import analytic_yield, quadratic_form_out_of_spec, quadratic_form_yield
from robotol.evaluate.montecarlo import BLOCK_SAMPLES
from robotol.evaluate.population import (
    HistogramBins,
    clopper_pearson,
    population_counts,
    population_statistics,
)
from robotol.kinematics import load_robot

INTEGER_FIELDS = ("within", "within_all", "histogram", "worst_histogram")


def _population(seed=0, shape=(3, 5000, 4)):
    return np.abs(np.random.default_rng(seed).normal(size=shape)) * np.array([1.0, 0.5, 2.0, 0.1])


@pytest.mark.parametrize("pieces", [1, 2, 7])
def test_a_population_counted_in_pieces_merges_exactly(pieces):
    errors = _population()
    mask = np.array([True, False, True, True])
    whole = population_counts(errors, 1.5, mask)
    cuts = np.linspace(0, errors.shape[1], pieces + 1).astype(int)
    parts = [population_counts(errors[:, a:b], 1.5, mask) for a, b in itertools.pairwise(cuts)]
    merged = parts[0]
    for part in parts[1:]:
        merged = merged.merge(part)
    assert merged.samples == whole.samples
    for name in (*INTEGER_FIELDS, "maximum", "minimum"):
        np.testing.assert_array_equal(getattr(merged, name), getattr(whole, name))
        assert getattr(merged, name).dtype == getattr(whole, name).dtype
    assert merged.histogram.dtype == np.int64
    assert int(merged.histogram[0, 0].sum()) == errors.shape[1]


def test_counts_match_a_direct_count():
    errors = _population()
    mask = np.array([True, True, False, True])
    counts = population_counts(errors, 1.0, mask)
    np.testing.assert_array_equal(counts.within, np.sum(errors <= 1.0, axis=1))
    np.testing.assert_array_equal(counts.within_all, np.sum(np.all(errors[:, :, mask] <= 1.0, axis=2), axis=1))
    worst = np.max(errors[:, :, mask], axis=2)
    np.testing.assert_allclose(counts.worst_sum, worst.sum(axis=1))


def test_histogram_quantiles_are_upper_bounds_within_the_resolution():
    errors = _population(shape=(2, 20_000, 4))
    counts = population_counts(errors, 1.0)
    args = {"confidence": 0.95, "pose_mean": errors.mean(axis=1), "pose_mean_square": (errors**2).mean(axis=1)}
    from_histogram = population_statistics(counts, **args)
    exact = population_statistics(counts, **args, stored=errors)
    assert exact.quantile_method == "exact" and from_histogram.quantile_method == "histogram"
    resolution = from_histogram.quantile_resolution
    assert resolution == pytest.approx(10 ** (1 / 400) - 1)
    assert np.all(from_histogram.quantiles >= exact.quantiles)
    assert np.all(from_histogram.quantiles <= exact.quantiles * (1 + resolution) * (1 + 1e-12))
    assert np.all(from_histogram.worst_quantiles >= exact.worst_quantiles)
    assert np.all(from_histogram.worst_quantiles <= exact.worst_quantiles * (1 + resolution) * (1 + 1e-12))
    np.testing.assert_array_equal(exact.maximum, errors.max(axis=1))
    expected = np.quantile(np.max(errors, axis=2), 0.99, axis=1, method="inverted_cdf")
    np.testing.assert_array_equal(exact.worst_quantiles[:, 3], expected)


def test_clopper_pearson_known_values():
    low, high = clopper_pearson(np.array([0, 10, 100]), 100, 0.95)
    # Textbook: 0 of 100 -> [0, 0.0362]; 100 of 100 -> [0.9638, 1].
    assert low[0] == 0.0 and high[0] == pytest.approx(0.036217, abs=1e-6)
    assert high[2] == 1.0 and low[2] == pytest.approx(1 - 0.036217, abs=1e-6)
    assert low[1] == pytest.approx(0.049005, abs=1e-6) and high[1] == pytest.approx(0.176223, abs=1e-6)


def test_bad_limit_is_an_error():
    with pytest.raises(RobotolError, match="limit"):
        HistogramBins(-1.0)
    with pytest.raises(RobotolError, match="limit"):
        HistogramBins(math.nan)


def _planar(parameters, sigma):
    robot = load_robot("planar2")
    poses = joint_poses(robot, [[0.0, 0.0]])
    cases = ToleranceCases(tuple(parameters), np.full((1, len(parameters)), sigma))
    return robot, cases, poses


@pytest.mark.parametrize(
    ("parameters", "exact"),
    [
        (("a1",), lambda ratio: math.erf(ratio / math.sqrt(2.0))),  # error = |delta|
        (("a1", "d1"), lambda ratio: 1.0 - math.exp(-0.5 * ratio * ratio)),  # Rayleigh: x and z deviations
    ],
)
@pytest.mark.parametrize("ratio", [0.5, 1.0, 2.0, 3.0])
def test_closed_form_yields(parameters, exact, ratio):
    sigma = 0.02
    limit = ratio * sigma
    robot, cases, poses = _planar(parameters, sigma)
    expected = exact(ratio)
    first_order = analytic_yield(robot, cases, poses, limit)
    assert abs(first_order.yield_pose[0, 0] - expected) < 1e-6
    sampled = montecarlo_estimate(robot, cases, poses, samples=20_000, seed=1, limit=limit, confidence=0.999)
    population = sampled.population
    assert population.yield_all_low[0] <= expected <= population.yield_all_high[0]
    assert population.yield_all[0] == population.yield_pose[0, 0]


def test_analytic_yield_equals_an_adaptive_quadrature():
    rng = np.random.default_rng(3)
    for _ in range(10):
        eigenvalues = rng.random(3) ** 4
        limit = rng.random() * 5 * math.sqrt(eigenvalues.max())
        rotation = np.linalg.qr(rng.normal(size=(3, 3)))[0]
        covariance = rotation @ np.diag(eigenvalues) @ rotation.T
        ordered = np.sort(eigenvalues)[::-1]

        def survival(phi, t, ordered=ordered, limit=limit):
            spread = ordered[0] * t * t + (1 - t * t) * (ordered[1] * np.cos(phi) ** 2 + ordered[2] * np.sin(phi) ** 2)
            x = limit * limit / spread
            return special.erfc(np.sqrt(x / 2)) + np.sqrt(2 * x / np.pi) * np.exp(-x / 2)

        reference, _ = integrate.dblquad(survival, 0, 1, 0, math.pi / 2, epsabs=1e-13, epsrel=1e-12)
        assert quadratic_form_out_of_spec(covariance, limit) == pytest.approx(reference / (math.pi / 2), abs=1e-9)


def test_analytic_yield_of_an_isotropic_error_is_the_chi_distribution():
    covariance = np.eye(3) * 4.0
    from scipy import stats

    for limit in (1.0, 4.0, 12.0):
        assert quadratic_form_yield(covariance, limit) == pytest.approx(stats.chi(3).cdf(limit / 2.0), abs=1e-12)
    # The tail keeps its relative accuracy (ppm and below).
    assert quadratic_form_out_of_spec(covariance, 12.0) == pytest.approx(stats.chi(3).sf(6.0), rel=1e-9)


def test_montecarlo_population_is_bit_identical_whatever_the_chunking(rhino):
    robot, inner, poses, _ = rhino
    cases = ToleranceCases(inner.parameters, inner.tolerances[:4])
    options = {"samples": 2 * BLOCK_SAMPLES + 77, "seed": 5, "limit": 0.05}
    reference = montecarlo_estimate(robot, cases, poses, **options).population
    for chunking in ({"chunk_samples": 1}, {"memory_bytes": 2**20}):
        other = montecarlo_estimate(robot, cases, poses, **options, **chunking).population
        for name in ("within", "within_all", "quantiles", "worst_quantiles", "capability", "yield_all_low"):
            np.testing.assert_array_equal(getattr(other, name), getattr(reference, name))
        np.testing.assert_array_equal(other.counts.histogram, reference.counts.histogram)
    bounded = montecarlo_estimate(robot, cases, poses, **options, population_bytes=0).population
    assert bounded.quantile_method == "histogram" and reference.quantile_method == "exact"
    np.testing.assert_array_equal(bounded.counts.histogram, reference.counts.histogram)
    assert np.all(bounded.quantiles >= reference.quantiles)


def test_capability_definition():
    errors = np.abs(np.random.default_rng(2).normal(size=(1, 4000, 1)))
    counts = population_counts(errors, 3.0)
    mean, square = errors.mean(axis=1), (errors**2).mean(axis=1)
    statistics = population_statistics(counts, confidence=0.95, pose_mean=mean, pose_mean_square=square)
    sigma = errors[0, :, 0].std(ddof=1)
    assert statistics.capability_pose[0, 0] == pytest.approx((3.0 - errors[0, :, 0].mean()) / (3 * sigma))
    assert statistics.capability[0] == pytest.approx(statistics.capability_pose[0, 0])
    assert statistics.ppm_out[0] == pytest.approx(1e6 * np.mean(errors > 3.0))


def test_clopper_pearson_equals_the_beta_quantiles_of_scipy_stats():
    from scipy import stats

    within = np.array([0, 1, 7, 500, 9_999, 10_000])
    low, high = clopper_pearson(within, 10_000, 0.99)
    expected_low = np.where(within > 0, stats.beta.ppf(0.005, within, 10_000 - within + 1), 0.0)
    expected_high = np.where(within < 10_000, stats.beta.ppf(0.995, within + 1, 10_000 - within), 1.0)
    # scipy versions compute the beta quantile by different routes (1e-12 apart in scipy 1.11).
    np.testing.assert_allclose(low, np.nan_to_num(expected_low), rtol=1e-10, atol=1e-15)
    np.testing.assert_allclose(high, np.nan_to_num(expected_high, nan=1.0), rtol=1e-10, atol=1e-15)
