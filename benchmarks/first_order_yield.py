"""How close the first-order (analytic) yield per pose is to Monte Carlo on the shipped examples.

For each example and response: limits of 1, 2 and 3 times the median RMS error over cases and poses; every case
and pose; the largest difference between the first-order and the Monte Carlo per-pose yield, and the fraction of
(case, pose) pairs where the first-order value falls outside the Monte Carlo 95 % interval (about 5 % by chance).
Run by hand: ``python benchmarks/first_order_yield.py`` (a few minutes); docs/spec.md quotes its output.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from robotol.evaluate import montecarlo_estimate
from robotol.evaluate.analytic_yield import analytic_yield
from robotol.study import load_study

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
RUNS = (
    ("paper_two_link", 100_000),
    ("paper_rhino", 100_000),
    ("planar3_inline", 100_000),
    ("puma560_workspace", 20_000),
)


def main() -> None:
    for name, samples in RUNS:
        resolved = load_study(EXAMPLES / f"{name}.toml")
        section = resolved.study.config.estimators.montecarlo
        metric = resolved.study.config.responses.orientation_metric
        common = {"distribution": section.distribution, "k": section.k, "orientation_metric": metric}
        for response in resolved.responses:
            pilot = montecarlo_estimate(
                resolved.robot, resolved.inner, resolved.poses, samples=1000, response=response, **common
            )
            rms = float(np.sqrt(np.median(pilot.mean_square)))
            for factor in (1.0, 2.0, 3.0):
                limit = factor * rms
                sampled = montecarlo_estimate(
                    resolved.robot,
                    resolved.inner,
                    resolved.poses,
                    samples=samples,
                    seed=11,
                    limit=limit,
                    response=response,
                    **common,
                ).population
                first = analytic_yield(
                    resolved.robot, resolved.inner, resolved.poses, limit, response=response, **common
                ).yield_pose
                difference = np.abs(first - sampled.yield_pose)
                outside = np.mean((first < sampled.yield_pose_low) | (first > sampled.yield_pose_high))
                print(
                    f"{name} {response} ({section.distribution}) limit {factor:g} x RMS: Monte Carlo yields "
                    f"{sampled.yield_pose.min():.4f}-{sampled.yield_pose.max():.4f}, max |first order - MC| "
                    f"{difference.max():.4f}, outside the 95 % interval {outside:.0%} of {difference.size}"
                )


if __name__ == "__main__":
    main()
