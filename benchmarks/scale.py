"""Scaling of a large study over workers: in this process, a local process pool, and a local dask cluster.

    /work/venv/bin/python benchmarks/scale.py [--samples 262144] [--poses 48] [--workers 2] [--rounds 1]

The study: the Puma 560, three toleranced parameters at two levels (a full factorial, 8 cases), ``--poses``
joint poses within the limits, Monte Carlo only, ``--samples`` per case: 8 x 48 x 262,144 = 1.0e8 forward-kinematics
evaluations by default. It runs (``robotol.study.run_study``) in this process (1 worker), on a
``ProcessPoolExecutor`` of ``--workers`` processes, and on a dask.distributed ``LocalCluster`` of ``--workers``
processes x 1 thread on 127.0.0.1 (its ``Client.get_executor()``), each engine started afresh for each run and
not timed. The cluster's workers are set up as docs/scale-out.md advises for compute-bound work: robotol
imported when a worker starts (``preload``, as ``dask worker --preload robotol.evaluate.worker``: a long-lived
cluster's workers pay the import once, not in each run), and the workers' statistical profiler off and their
event-loop watchdog and system monitor slowed (1 s and 5 s instead of 20 ms and 0.5 s): each wakes the worker's
event loop, which takes the interpreter lock from the computing thread.

With ``--rounds N`` the three engines run one after the other N times, so that other work on the machine slows
them alike; the medians are printed, and the pool and dask times are also compared round by round. The
results.json of every run is checked to be byte-identical. Targets on a 2-core machine: speed-up at least 1.7x
with 2 workers; dask at most 10 % slower than the pool.
"""

from __future__ import annotations

import argparse
import concurrent.futures
import os
import statistics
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


def run_serial(path: Path, workers: int) -> tuple[float, str]:
    return timed(path, None)


def run_pool(path: Path, workers: int) -> tuple[float, str]:
    with concurrent.futures.ProcessPoolExecutor(max_workers=workers) as pool:
        return timed(path, pool)


def run_dask(path: Path, workers: int) -> tuple[float, str]:
    import dask
    import distributed

    with (
        dask.config.set(
            {
                "distributed.worker.profile.enabled": False,
                "distributed.admin.tick.interval": "1s",
                "distributed.admin.system-monitor.interval": "5s",
            }
        ),
        distributed.LocalCluster(
            n_workers=workers,
            threads_per_worker=1,
            processes=True,
            host="127.0.0.1",
            dashboard_address=None,
            preload=["robotol.evaluate.worker"],
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        return timed(path, client.get_executor(pure=False))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=262_144)
    parser.add_argument("--poses", type=int, default=48)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--rounds", type=int, default=1, help="runs of each engine, alternating")
    arguments = parser.parse_args()
    engines = (
        ("1 worker (this process)", run_serial),
        (f"{arguments.workers} workers (process pool)", run_pool),
        (f"{arguments.workers} workers (dask LocalCluster)", run_dask),
    )
    with tempfile.TemporaryDirectory() as directory:
        path = Path(directory) / "scale.toml"
        path.write_text(study_text(arguments.samples, arguments.poses), encoding="utf-8")
        evaluations = planned_evaluations(load_study(path))
        print(f"study: 8 cases x {arguments.poses} poses x {arguments.samples} samples = {evaluations:.3g} evaluations")
        print(f"machine: {os.cpu_count()} cores, load average {os.getloadavg()[0]:.2f} at the start")
        times: dict[str, list[float]] = {name: [] for name, _ in engines}
        reference = None
        for round_index in range(arguments.rounds):
            for name, run in engines:
                seconds, text = run(path, arguments.workers)
                reference = text if reference is None else reference
                assert text == reference, f"{name}: results differ from the first run"
                times[name].append(seconds)
                print(f"round {round_index + 1}: {name:<34} {seconds:8.2f} s (load {os.getloadavg()[0]:.2f})")
        medians = {name: statistics.median(values) for name, values in times.items()}
        serial = medians[engines[0][0]]
        title = f"engine (median of {arguments.rounds})"
        print(f"{title:<34} {'seconds':>8} {'evaluations/s':>14} {'speed-up':>9}")
        for name, seconds in medians.items():
            print(f"{name:<34} {seconds:>8.2f} {evaluations / seconds:>14.4g} {serial / seconds:>8.2f}x")
        pooled, dasked = times[engines[1][0]], times[engines[2][0]]
        per_round = [100 * (d / p - 1) for p, d in zip(pooled, dasked, strict=True)]
        overhead = 100 * (statistics.median(dasked) / statistics.median(pooled) - 1)
        print(
            f"speed-up of {arguments.workers} workers (process pool): {serial / medians[engines[1][0]]:.2f}x "
            "(target at least 1.7x on 2 cores)"
        )
        print(
            f"dask overhead against the process pool: {overhead:+.1f} %"
            f" of the medians; per round {', '.join(f'{value:+.1f} %' for value in per_round)} (target at most +10 %)"
        )
        print(f"results.json identical on all engines and rounds; load average {os.getloadavg()[0]:.2f} at the end")


if __name__ == "__main__":
    main()
