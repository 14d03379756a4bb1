"""Memory and time of a whole-workspace study: the Puma 560 over 10,000 Sobol poses against the same over 100.

    /work/venv/bin/python benchmarks/workspace.py [--poses 10000] [--small-poses 100] [--samples 4096]

The poses are a scrambled Sobol sample (``scipy.stats.qmc.Sobol``, seeded) scaled to the joint limits; the study
has three toleranced parameters at two levels (8 cases) and Monte Carlo with ``--samples`` per case. Both
studies run in this one process, the small one first, through ``robotol.study.run_study`` with the default
memory budget. Printed: each study's evaluations, wall time and time per evaluation, their ratio (target at
most 1.5), and the process's peak resident memory after each (``getrusage`` high-water mark; target under
1 GiB for the large study). On a machine shared with other work the times vary from run to run.
"""

from __future__ import annotations

import argparse
import os
import resource
import tempfile
import time
from pathlib import Path

import numpy as np
from scipy.stats import qmc

from robotol.kinematics import load_robot
from robotol.study import load_study, planned_evaluations, run_study


def sobol_joints(count: int, seed: int = 1) -> np.ndarray:
    """``count`` joint configurations (degrees) within the Puma 560's limits, from one Sobol sequence."""
    robot = load_robot("puma560")
    low, high = np.degrees(robot.joint_limits.T)
    sampler = qmc.Sobol(d=robot.n_joints, scramble=True, seed=seed)
    points = sampler.random(2 ** int(np.ceil(np.log2(count))))[:count]
    return qmc.scale(points, low, high)


def study_text(joints: np.ndarray, samples: int) -> str:
    lines = ["schema_version = 1", "[study]", 'name = "workspace"', "[robot]", 'builtin = "puma560"']
    for index, row in enumerate(joints):
        lines += ["[[poses]]", f'name = "w{index + 1}"', f"joints_deg = [{', '.join(f'{v:.9f}' for v in row)}]"]
    for parameter, tolerances in (("a2", "[0.00005, 0.0001]"), ("d3", "[0.00005, 0.0001]")):
        lines += ["[[factors]]", f'parameter = "{parameter}"', f"tolerances = {tolerances}"]
    lines += ["[[factors]]", 'parameter = "theta2"', "tolerances_deg = [0.01, 0.02]"]
    lines += ["[estimators.montecarlo]", f"samples = {samples}", "seed = 3"]
    return "\n".join(lines) + "\n"


def peak_rss_mib() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0  # kilobytes on Linux


def run(directory: Path, joints: np.ndarray, samples: int) -> tuple[int, int, float]:
    path = directory / f"workspace_{len(joints)}.toml"
    path.write_text(study_text(joints, samples), encoding="utf-8")
    planned = planned_evaluations(load_study(path))
    start = time.perf_counter()
    result = run_study(path)
    seconds = time.perf_counter() - start
    return planned, sum(result.evaluation_counts().values()), seconds


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--poses", type=int, default=10_000)
    parser.add_argument("--small-poses", type=int, default=100)
    parser.add_argument("--samples", type=int, default=4096)
    arguments = parser.parse_args()
    joints = sobol_joints(arguments.poses)
    print(f"machine: {os.cpu_count()} cores, load average {os.getloadavg()[0]:.2f} at the start")
    print(f"{'poses':>6} {'planned':>10} {'evaluated':>10} {'seconds':>8} {'ns/evaluation':>14} {'peak RSS MiB':>13}")
    per_evaluation = []
    with tempfile.TemporaryDirectory() as directory:
        for count in (arguments.small_poses, arguments.poses):
            planned, evaluated, seconds = run(Path(directory), joints[:count], arguments.samples)
            per_evaluation.append(seconds / evaluated)
            print(
                f"{count:>6} {planned:>10.3g} {evaluated:>10.3g} {seconds:>8.1f} {1e9 * per_evaluation[-1]:>14.1f}"
                f" {peak_rss_mib():>13.0f}"
            )
    print(
        f"time per evaluation, {arguments.poses} poses against {arguments.small_poses}: "
        f"{per_evaluation[1] / per_evaluation[0]:.2f}x (target at most 1.5x)"
    )
    print(
        f"peak resident memory {peak_rss_mib():.0f} MiB (target under 1024 MiB); "
        f"load average {os.getloadavg()[0]:.2f} at the end"
    )


if __name__ == "__main__":
    main()
