"""robotol.evaluate: three estimators of the same per-case, per-pose smaller-the-better S/N.

Public names
------------
NominalPoses, joint_poses, cartesian_poses
    The nominal poses (joint configurations, or Cartesian targets solved by inverse kinematics).
response_errors, RESPONSE_KINDS, ORIENTATION_METRICS
    Position error (length unit) and orientation error (degrees: the paper's RPY error or the geodesic angle).
taguchi_estimate, taguchi_errors
    The outer-array estimate (the paper's Taguchi method).
montecarlo_estimate
    Sampled deviations (normal sigma = t/k, uniform, truncated normal), common random numbers, chunked, seeded.
analytic_estimate
    First-order propagation through the parameter Jacobian (one Jacobian per pose).
Estimate, TaguchiEstimate, MonteCarloEstimate, AnalyticEstimate
    Typed results (see robotol.evaluate.results).
error_covariances, quadratic_form_yield
    The first-order yield at a pose: P(error <= limit) for the Gaussian quadratic form of J delta.
DISTRIBUTIONS, second_moment
    Deviation distributions and their second moments.
JointNoise, joint_noise, iso9283_units, iso9283_population, population_statistics, Iso9283Units, Iso9283Statistics
    ISO 9283 pose accuracy (AP) and repeatability (RP) of simulated robots with per-cycle joint noise.

See docs/experiment.md for the whole API.
"""

from robotol.evaluate.analytic import analytic_estimate
from robotol.evaluate.analytic_yield import error_covariances, quadratic_form_yield
from robotol.evaluate.distributions import DISTRIBUTIONS, second_moment
from robotol.evaluate.iso9283 import (
    Iso9283Statistics,
    Iso9283Units,
    JointNoise,
    iso9283_population,
    iso9283_units,
    joint_noise,
    population_statistics,
)
from robotol.evaluate.montecarlo import montecarlo_estimate
from robotol.evaluate.poses import NominalPoses, cartesian_poses, joint_poses
from robotol.evaluate.responses import ORIENTATION_METRICS, RESPONSE_KINDS, response_errors
from robotol.evaluate.results import AnalyticEstimate, Estimate, MonteCarloEstimate, TaguchiEstimate
from robotol.evaluate.taguchi import taguchi_errors, taguchi_estimate

__all__ = [
    "DISTRIBUTIONS",
    "ORIENTATION_METRICS",
    "RESPONSE_KINDS",
    "AnalyticEstimate",
    "Estimate",
    "Iso9283Statistics",
    "Iso9283Units",
    "JointNoise",
    "MonteCarloEstimate",
    "NominalPoses",
    "TaguchiEstimate",
    "analytic_estimate",
    "cartesian_poses",
    "error_covariances",
    "iso9283_population",
    "iso9283_units",
    "joint_noise",
    "joint_poses",
    "montecarlo_estimate",
    "population_statistics",
    "quadratic_form_yield",
    "response_errors",
    "second_moment",
    "taguchi_errors",
    "taguchi_estimate",
]
