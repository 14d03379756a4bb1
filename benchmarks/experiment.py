"""Throughput of the tolerance experiment on the paper's Rhino study (run by hand, never by the tests).

    /work/venv/bin/python benchmarks/experiment.py [--repeats 5] [--loop-samples 2000] [--large-samples 0]

Measures, for the 32 inner cases x 1 pose of Section 4.2 (position error):
- the Taguchi run (L16 columns 1, 2, 4, 8, 15: 32 x 16 = 512 forward-kinematics evaluations);
- the Monte Carlo run (normal, k = 1, 10,000 samples per case: 320,000 evaluations);
- the analytic run (one parameter Jacobian);
- a straightforward Python loop calling ``forward_kinematics`` once per sample: timed on ``--loop-samples``
  evaluations and extrapolated linearly to 512 and 320,000 (stated in the output);
- the Monte Carlo run with and without the population statistics of a spec (yield, quantiles, histograms),
  side by side in one run (alternating repeats), on the Rhino study and on the Puma 560 workspace example;
- the first-order yield at one pose against a 10^5-sample Monte Carlo at the same pose;
- optionally (``--large-samples 10000000``) one case with that many samples, with the peak of traced memory.

Wall times are the best of ``--repeats`` runs (``time.perf_counter``).
"""

from __future__ import annotations

import argparse
import platform
import time
import tracemalloc
from pathlib import Path

import numpy as np

from robotol.design import ToleranceCases, full_factorial_design, noise_plan, tolerance_factor
from robotol.evaluate import analytic_estimate, joint_poses, montecarlo_estimate, taguchi_estimate
from robotol.evaluate.analytic_yield import analytic_yield
from robotol.kinematics import forward_kinematics, load_robot, position_error
from robotol.study import load_study

PUMA_EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "puma560_workspace.toml"


def best_time(function, repeats: int) -> tuple[float, object]:
    best, result = float("inf"), None
    for _ in range(repeats):
        start = time.perf_counter()
        result = function()
        best = min(best, time.perf_counter() - start)
    return best, result


def loop_seconds_per_evaluation(robot, inner, poses, count: int) -> float:
    """One forward_kinematics call per sample, as a direct translation of the paper's procedure would do."""
    rng = np.random.default_rng(0)
    indices = [4 * link for link in range(robot.n_joints)]
    tolerances = inner.tolerances
    start = time.perf_counter()
    for sample in range(count):
        deviations = np.zeros((robot.n_joints, 4))
        deviations.reshape(-1)[indices] = rng.standard_normal(len(indices)) * tolerances[sample % len(tolerances)]
        pose = forward_kinematics(robot, poses.joints[0], deviations)
        position_error(poses.position[0], pose.position)
    return (time.perf_counter() - start) / count


def population_overhead(robot, inner, poses, repeats: int) -> None:
    """Monte Carlo with the spec's population statistics against without, alternating runs (best CPU time of each)."""
    puma = load_study(PUMA_EXAMPLE)
    studies = (
        ("rhino, 32 cases x 1 pose x 10,000", robot, inner, poses, 10_000, 0.05),
        ("puma560, 16 cases x 12 poses x 2,000", puma.robot, puma.inner, puma.poses, 2_000, 0.0004),
    )
    for name, arm, cases, nominal, samples, limit in studies:
        for label, bytes_ in (("exact quantiles", 64 * 2**20), ("histogram quantiles", 0)):
            without = with_population = float("inf")
            for repeat in range(max(4, repeats)):
                # Alternate which runs first, so that a drift in the machine's load favours neither.
                for with_spec in (False, True) if repeat % 2 == 0 else (True, False):
                    options = {"limit": limit, "population_bytes": bytes_} if with_spec else {}
                    # CPU time of this process: on a shared machine wall time mostly measures the neighbours.
                    start = time.process_time()
                    montecarlo_estimate(arm, cases, nominal, samples=samples, seed=0, **options)
                    elapsed = time.process_time() - start
                    if with_spec:
                        with_population = min(with_population, elapsed)
                    else:
                        without = min(without, elapsed)
            print(
                f"monte carlo {name}: {without:.3f} s CPU without, {with_population:.3f} s with yield + quantiles "
                f"({label}): {with_population / without:.3f} x"
            )


def analytic_yield_speed(robot, inner, poses, repeats: int) -> None:
    """First-order yield at one pose against a 10^5-sample Monte Carlo yield at the same pose (one case)."""
    case = ToleranceCases(inner.parameters, inner.tolerances[-1:])
    limit = 0.05
    sampled_seconds, sampled = best_time(
        lambda: montecarlo_estimate(robot, case, poses, samples=100_000, seed=0, limit=limit), max(1, repeats // 2)
    )
    first_seconds, first = best_time(lambda: analytic_yield(robot, case, poses, limit), max(20, repeats))
    # Many poses at once: the cost per pose when the Jacobians and quadratic forms are batched.
    many = joint_poses(robot, np.tile(poses.joints, (1000, 1)))
    batch_seconds, _ = best_time(lambda: analytic_yield(robot, case, many, limit), repeats)
    population = sampled.population
    print(
        f"yield at one pose (rhino, loosest case, limit {limit} {robot.length_unit}): Monte Carlo 10^5 samples "
        f"{sampled_seconds:.3f} s ({population.yield_all[0]:.5f} [{population.yield_all_low[0]:.5f}, "
        f"{population.yield_all_high[0]:.5f}]), first order {first_seconds * 1e6:.0f} us "
        f"({first.yield_pose[0, 0]:.5f}): {sampled_seconds / first_seconds:,.0f} x faster; "
        f"batched over 1000 poses {batch_seconds / 1000 * 1e6:.1f} us per pose "
        f"({sampled_seconds / (batch_seconds / 1000):,.0f} x)"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--loop-samples", type=int, default=2000)
    parser.add_argument("--large-samples", type=int, default=0)
    args = parser.parse_args()

    robot = load_robot("rhino")
    inner = full_factorial_design([tolerance_factor(f"theta{i}", [0.05, 0.10], degrees=True) for i in range(1, 6)])
    poses = joint_poses(robot, [22.881, 70.350, 100.075, -228.676, 126.276], degrees=True)
    noise = noise_plan(5, array="L16", columns=[0, 1, 3, 7, 14])
    print(f"python {platform.python_version()}, numpy {np.__version__}, {platform.machine()}")

    rows = []
    seconds, taguchi = best_time(lambda: taguchi_estimate(robot, inner, poses, noise=noise), args.repeats)
    rows.append(("taguchi (L16, 32 x 16)", taguchi.evaluations, seconds))
    seconds, sampled = best_time(
        lambda: montecarlo_estimate(robot, inner, poses, samples=10_000, seed=0), max(1, args.repeats // 2)
    )
    rows.append(("monte carlo (32 x 10,000)", sampled.evaluations, seconds))
    seconds, analytic = best_time(lambda: analytic_estimate(robot, inner, poses), args.repeats)
    per_loop = loop_seconds_per_evaluation(robot, inner, poses, args.loop_samples)

    print(f"{'run':<28}{'evaluations':>12}{'wall s':>11}{'eval/s':>13}{'loop s (extrap.)':>18}{'speed-up':>10}")
    for name, evaluations, wall in rows:
        loop = per_loop * evaluations
        print(f"{name:<28}{evaluations:>12,}{wall:>11.4f}{evaluations / wall:>13,.0f}{loop:>18.2f}{loop / wall:>10.0f}")
    print(f"{'analytic (1 jacobian)':<28}{analytic.evaluations:>12,}{seconds:>11.5f}")
    print(
        f"loop: {args.loop_samples:,} single forward_kinematics calls timed, {per_loop * 1e6:.1f} us each, "
        "extrapolated linearly to each run's evaluation count"
    )
    print(
        f"Taguchi vs Monte Carlo: {sampled.evaluations // taguchi.evaluations} x fewer evaluations, "
        f"{rows[1][2] / rows[0][2]:.0f} x less wall time; max |TM - MC| = "
        f"{np.max(np.abs(taguchi.sn - sampled.sn)):.3f} dB"
    )

    population_overhead(robot, inner, poses, args.repeats)
    analytic_yield_speed(robot, inner, poses, args.repeats)

    if args.large_samples:
        cases = ToleranceCases(inner.parameters, inner.tolerances[-1:])
        tracemalloc.start()
        start = time.perf_counter()
        large = montecarlo_estimate(robot, cases, poses, samples=args.large_samples, seed=0)
        wall = time.perf_counter() - start
        _, peak = tracemalloc.get_traced_memory()
        tracemalloc.stop()
        print(
            f"large: 1 case x {args.large_samples:,} samples in {wall:.1f} s "
            f"({args.large_samples / wall:,.0f} eval/s under tracemalloc), peak traced memory {peak / 2**20:.1f} MiB, "
            f"S/N {large.sn[0, 0]:.4f} dB [{large.sn_low[0, 0]:.4f}, {large.sn_high[0, 0]:.4f}]"
        )


if __name__ == "__main__":
    main()
