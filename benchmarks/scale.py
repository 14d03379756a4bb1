"""Scaling of a large study over workers: in this process, a local process pool, and a local dask cluster.

    /work/venv/bin/python benchmarks/scale.py [--samples 262144] [--poses 48] [--workers 2]

The study: the Puma 560, three toleranced parameters at two levels (a full factorial, 8 cases), ``--poses``
joint poses within the limits, Monte Carlo only, ``--samples`` per case: 8 x 48 x 262,144 = 1.0e8 forward-kinematics
evaluations by default. It runs (``robotol.study.run_study``) once in this process (1 worker), on a
``ProcessPoolExecutor`` of ``--workers`` processes, and on a dask.distributed ``LocalCluster`` of ``--workers``
processes x 1 thread on 127.0.0.1 (its ``Client.get_executor()``). Each prints its wall time, its throughput,
its speed-up over the one-worker run, and the results.json of every run is checked to be byte-identical.
Targets on a 2-core machine: speed-up at least 1.7x with 2 workers; dask at most 10 % slower than the pool.
Wall times are of one run each: on a machine shared with other work they vary from run to run.
"""

from __future__ import annotations

import argparse
import concurrent.futures
import os
import tempfile
import time
from pathlib import Path

import numpy as np

from robotol.kinematics import load_robot
from robotol.study import load_study, planned_evaluations, run_study
from robotol.study.result import result_json_text


def study_text(samples: int, poses: int, seed: int = 7) -> str:
    """A Monte Carlo study of the Puma 560 at ``poses`` random joint poses within the limits."""
    robot = load_robot("puma560")
    low, high = np.degrees(robot.joint_limits.T)
    joints = np.random.default_rng(seed).uniform(low, high, size=(poses, robot.n_joints))
    lines = [
        "schema_version = 1",
        "[study]",
        'name = "scale"',
        'description = "Puma 560 Monte Carlo scaling study"',
        "[robot]",
        'builtin = "puma560"',
    ]
    for index, row in enumerate(joints):
        lines += ["[[poses]]", f'name = "p{index + 1}"', f"joints_deg = [{', '.join(f'{v:.6f}' for v in row)}]"]
    for parameter, tolerances in (("a2", "[0.00005, 0.0001]"), ("d3", "[0.00005, 0.0001]")):
        lines += ["[[factors]]", f'parameter = "{parameter}"', f"tolerances = {tolerances}"]
    lines += ["[[factors]]", 'parameter = "theta2"', "tolerances_deg = [0.01, 0.02]"]
    lines += ["[estimators.montecarlo]", f"samples = {samples}", "seed = 3"]
    return "\n".join(lines) + "\n"


def timed(path: Path, executor) -> tuple[float, str]:
    start = time.perf_counter()
    result = run_study(path, executor=executor)
    return time.perf_counter() - start, result_json_text(result)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=262_144)
    parser.add_argument("--poses", type=int, default=48)
    parser.add_argument("--workers", type=int, default=2)
    arguments = parser.parse_args()
    with tempfile.TemporaryDirectory() as directory:
        path = Path(directory) / "scale.toml"
        path.write_text(study_text(arguments.samples, arguments.poses), encoding="utf-8")
        evaluations = planned_evaluations(load_study(path))
        print(f"study: 8 cases x {arguments.poses} poses x {arguments.samples} samples = {evaluations:.3g} evaluations")
        print(f"machine: {os.cpu_count()} cores, load average {os.getloadavg()[0]:.2f} at the start")
        rows = []
        serial, reference = timed(path, None)
        rows.append(("1 worker (this process)", serial))
        with concurrent.futures.ProcessPoolExecutor(max_workers=arguments.workers) as pool:
            pooled, text = timed(path, pool)
        assert text == reference, "process pool results differ from the serial run"
        rows.append((f"{arguments.workers} workers (process pool)", pooled))
        import distributed

        with (
            distributed.LocalCluster(
                n_workers=arguments.workers,
                threads_per_worker=1,
                processes=True,
                host="127.0.0.1",
                dashboard_address=None,
            ) as cluster,
            distributed.Client(cluster) as client,
        ):
            dasked, text = timed(path, client.get_executor(pure=False))
        assert text == reference, "dask results differ from the serial run"
        rows.append((f"{arguments.workers} workers (dask LocalCluster)", dasked))
        print(f"{'engine':<34} {'seconds':>8} {'evaluations/s':>14} {'speed-up':>9}")
        for name, seconds in rows:
            print(f"{name:<34} {seconds:>8.2f} {evaluations / seconds:>14.4g} {serial / seconds:>8.2f}x")
        print(f"dask overhead against the process pool: {100 * (dasked / pooled - 1):+.1f} %")
        print(f"results.json identical on all three engines; load average {os.getloadavg()[0]:.2f} at the end")


if __name__ == "__main__":
    main()
