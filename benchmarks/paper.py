"""Wall time of the whole ``robotol paper`` command against a bare numpy recomputation of the same tables.

    /work/venv/bin/python benchmarks/paper.py [--runs 5]

Each run is a fresh process, timed from start to exit (interpreter start-up and imports included), so it is what a
user waits for: ``robotol paper --out <temporary directory>``, and ``python benchmarks/paper.py --bare``, this
file's own recomputation with numpy alone (no robotol, no scipy) of what the paper's tables need: both studies'
Taguchi S/N (outer arrays L8 columns 1, 2, 4, 7 and L16 columns 1, 2, 4, 8, 15), Monte Carlo S/N (10,000 common
normal draws per case, sigma = tolerance; for the two-link arm also sigma = tolerance / 3 and uniform, as anomaly 7
needs), first-order S/N, position and RPY orientation errors, the ANOVAs of Tables 2, 5 and 6, the improvements
and Table 4's as-published running sum. It writes no report and draws no figure; robotol paper does both, so the
ratio includes them. The two runs alternate. Prints every run, the medians and their ratio (the target is at
most 2), the largest difference between the two Taguchi columns (they compute the same numbers), and then one
in-process run of robotol split into its stages.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

TWO_LINK_LENGTHS = (10.0, 8.0)  # cm; theta1 = theta2 = 0
RHINO_DH = ((9.75, 0.0, -90.0), (0.0, 9.0, 0.0), (0.0, 9.0, 0.0), (0.0, 9.375, -90.0), (7.125, 0.0, 0.0))  # d, a, alpha
RHINO_JOINTS_DEG = (22.881, 70.350, 100.075, -228.676, 126.276)
SAMPLES = 10_000


def bare_recomputation() -> dict[str, list[float]]:
    """The paper's tables with numpy alone; returns the Taguchi columns and the ANOVA SS for the cross-check."""
    import numpy as np

    def two_level_array(runs: int, columns: tuple[int, ...]) -> np.ndarray:
        # Standard Taguchi order: column c (1-based) is the parity of the run's bits that c's binary digits select,
        # basic column 2^i on bit (k - 1 - i) of the 0-based run number. Level 1 = -1 (nominal - t), level 2 = +1.
        bits = runs.bit_length() - 1
        run = np.arange(runs)[:, None]
        table = np.zeros((runs, len(columns)), dtype=int)
        for index, column in enumerate(columns):
            for bit in range(bits):
                if column >> bit & 1:
                    table[:, index] ^= (run[:, 0] >> (bits - 1 - bit)) & 1
        return np.where(table == 1, 1.0, -1.0)

    def full_factorial(factors: int) -> np.ndarray:
        # 0 = tight, 1 = loose; first factor slowest.
        return (np.arange(2**factors)[:, None] >> np.arange(factors - 1, -1, -1)) & 1

    def sn(mean_square: np.ndarray) -> np.ndarray:
        return -10.0 * np.log10(mean_square)

    def two_link_position(deviations: np.ndarray) -> np.ndarray:
        # deviations (..., 4): dL1, dL2, dtheta1, dtheta2; nominal pose theta = 0.
        l1, l2 = TWO_LINK_LENGTHS[0] + deviations[..., 0], TWO_LINK_LENGTHS[1] + deviations[..., 1]
        t1, t12 = deviations[..., 2], deviations[..., 2] + deviations[..., 3]
        x = l1 * np.cos(t1) + l2 * np.cos(t12) - sum(TWO_LINK_LENGTHS)
        y = l1 * np.sin(t1) + l2 * np.sin(t12)
        return np.hypot(x, y)

    def rhino_pose(deviations: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        # Standard DH, A_i = Rz(theta) Tz(d) Tx(a) Rx(alpha); deviations (..., 5) on the joint angles (radians).
        shape = deviations.shape[:-1]
        transform = np.broadcast_to(np.eye(4), (*shape, 4, 4)).copy()
        for link, (d, a, alpha) in enumerate(RHINO_DH):
            theta = np.radians(RHINO_JOINTS_DEG[link]) + deviations[..., link]
            ct, st = np.cos(theta), np.sin(theta)
            ca, sa = np.cos(np.radians(alpha)), np.sin(np.radians(alpha))
            step = np.zeros((*shape, 4, 4))
            step[..., 0, 0], step[..., 0, 1], step[..., 0, 2], step[..., 0, 3] = ct, -st * ca, st * sa, a * ct
            step[..., 1, 0], step[..., 1, 1], step[..., 1, 2], step[..., 1, 3] = st, ct * ca, -ct * sa, a * st
            step[..., 2, 1], step[..., 2, 2], step[..., 2, 3], step[..., 3, 3] = sa, ca, d, 1.0
            transform = transform @ step
        return transform[..., :3, 3], transform[..., :3, :3]

    def rpy(rotation: np.ndarray) -> np.ndarray:
        phi = np.arctan2(rotation[..., 1, 0], rotation[..., 0, 0])
        gamma = np.arctan2(-rotation[..., 2, 0], np.hypot(rotation[..., 2, 1], rotation[..., 2, 2]))
        psi = np.arctan2(rotation[..., 2, 1], rotation[..., 2, 2])
        return np.stack((phi, gamma, psi), axis=-1)

    nominal_position, nominal_rotation = rhino_pose(np.zeros(5))
    nominal_rpy = rpy(nominal_rotation)

    def rhino_errors(deviations: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        position, rotation = rhino_pose(deviations)
        difference = (rpy(rotation) - nominal_rpy + np.pi) % (2.0 * np.pi) - np.pi
        return np.linalg.norm(position - nominal_position, axis=-1), np.degrees(np.linalg.norm(difference, axis=-1))

    def first_order_mean_square(error_of, tolerances: np.ndarray, scale: float) -> np.ndarray:
        # E[y^2] = sum_i (dy/dx_i)^2 sigma_i^2 with sigma = t, the Jacobian by central differences of the
        # signed components (y itself has a kink at zero deviation).
        step = 1e-7
        count = tolerances.shape[1]
        columns = []
        for index in range(count):
            offset = np.zeros(count)
            offset[index] = step
            columns.append((error_of(offset) - error_of(-offset)) / (2.0 * step))
        jacobian = np.stack(columns, axis=-1) * scale  # (components, F)
        return np.einsum("cf,nf->n", jacobian**2, tolerances**2)

    def main_effect_ss(sn_values: np.ndarray, levels: np.ndarray) -> np.ndarray:
        signs = np.where(levels == 1, 1.0, -1.0)
        return (signs.T @ sn_values) ** 2 / sn_values.shape[0]

    def interaction_ss(sn_values: np.ndarray, levels: np.ndarray, first: int, second: int) -> float:
        signs = np.where(levels[:, first] == levels[:, second], 1.0, -1.0)
        return float((signs @ sn_values) ** 2 / sn_values.shape[0])

    rng = np.random.default_rng(0)
    results: dict[str, list[float]] = {}

    # Two-link arm (Tables 1 and 2): L1, L2 (cm), theta1, theta2 (deg); tight = half the loose tolerance.
    levels = full_factorial(4)
    loose = np.array([0.03, 0.03, np.radians(0.3), np.radians(0.3)])
    tolerances = loose * np.where(levels == 0, 0.5, 1.0)  # (16, 4)
    outer = two_level_array(8, (1, 2, 4, 7))
    taguchi = sn(np.mean(two_link_position(tolerances[:, None, :] * outer[None]) ** 2, axis=1))
    draws = {
        "normal": rng.standard_normal((SAMPLES, 4)),
        "normal_third": rng.standard_normal((SAMPLES, 4)) / 3.0,
        "uniform": rng.uniform(-1.0, 1.0, (SAMPLES, 4)),
    }
    montecarlo = {
        name: sn(np.mean(two_link_position(tolerances[:, None, :] * values[None]) ** 2, axis=1))
        for name, values in draws.items()
    }

    def two_link_components(deviation: np.ndarray) -> np.ndarray:
        l1, l2 = TWO_LINK_LENGTHS[0] + deviation[0], TWO_LINK_LENGTHS[1] + deviation[1]
        t1, t12 = deviation[2], deviation[2] + deviation[3]
        return np.array([l1 * np.cos(t1) + l2 * np.cos(t12), l1 * np.sin(t1) + l2 * np.sin(t12)])

    analytic = sn(first_order_mean_square(two_link_components, tolerances, 1.0))
    ss = main_effect_ss(taguchi, levels)
    improvement = (taguchi - taguchi[15]) / taguchi[15] * 100.0
    rms_reduction = (1.0 - 10.0 ** (-(taguchi - taguchi[15]) / 20.0)) * 100.0
    results["table1_taguchi_sn"] = taguchi.tolist()
    results["table2_ss"] = ss.tolist()
    results["two_link_other"] = [float(montecarlo["normal"][0]), float(analytic[0]), float(improvement[12])]
    results["two_link_rms_reduction"] = [float(rms_reduction[12])]

    # Rhino (Tables 3-6): theta1..theta5, 0.05 / 0.10 deg.
    levels = full_factorial(5)
    tolerances = np.radians(0.10) * np.where(levels == 0, 0.5, 1.0)  # (32, 5)
    outer = two_level_array(16, (1, 2, 4, 8, 15))
    position, orientation = rhino_errors(tolerances[:, None, :] * outer[None])
    taguchi_position, taguchi_orientation = sn(np.mean(position**2, axis=1)), sn(np.mean(orientation**2, axis=1))
    draws = rng.standard_normal((SAMPLES, 5))
    sampled_position, sampled_orientation = rhino_errors(tolerances[:, None, :] * draws[None])
    montecarlo_position = sn(np.mean(sampled_position**2, axis=1))
    montecarlo_orientation = sn(np.mean(sampled_orientation**2, axis=1))

    def rhino_position_components(deviation: np.ndarray) -> np.ndarray:
        return rhino_pose(deviation)[0]

    def rhino_rpy_components(deviation: np.ndarray) -> np.ndarray:
        return np.degrees(rpy(rhino_pose(deviation)[1]))

    analytic_position = sn(first_order_mean_square(rhino_position_components, tolerances, 1.0))
    analytic_orientation = sn(first_order_mean_square(rhino_rpy_components, tolerances, 1.0))
    as_published = sn(np.cumsum(np.mean(np.radians(orientation), axis=1)))
    table5 = np.append(main_effect_ss(taguchi_position, levels), interaction_ss(taguchi_position, levels, 1, 3))
    table6 = main_effect_ss(taguchi_orientation, levels)
    results["table3_taguchi_sn"] = taguchi_position.tolist()
    results["table4_taguchi_sn"] = taguchi_orientation.tolist()
    results["table4_as_published_sn"] = as_published.tolist()
    results["table5_ss"] = table5.tolist()
    results["table6_ss"] = table6.tolist()
    results["rhino_other"] = [
        float(montecarlo_position[0]),
        float(montecarlo_orientation[0]),
        float(analytic_position[0]),
        float(analytic_orientation[0]),
    ]
    return results


def largest_difference(results: dict) -> dict[str, float]:
    """The largest difference between the bare recomputation and robotol's results.json, per Taguchi column."""
    bare = bare_recomputation()
    columns = {"1": "table1_taguchi_sn", "3": "table3_taguchi_sn", "4": "table4_taguchi_sn"}
    differences = {}
    for table, key in columns.items():
        robotol_values = [row["taguchi_sn"] for row in results["tables"][table]["rows"]]
        differences[f"Table {table} Taguchi S/N"] = max(
            abs(a - b) for a, b in zip(robotol_values, bare[key], strict=True)
        )
    published = [row["as_published_sn"] for row in results["tables"]["4"]["rows"]]
    differences["Table 4 as published"] = max(
        abs(a - b) for a, b in zip(published, bare["table4_as_published_sn"], strict=True)
    )
    return differences


def _child_cpu_seconds() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def timed_runs(runs: int) -> tuple[list[tuple[float, float]], list[tuple[float, float]], dict]:
    """(wall, CPU) seconds of ``runs`` alternating ``robotol paper`` and bare runs (after one untimed run of each),
    and the results.json of the last robotol run. CPU time (user + system of the process) is what a shared,
    loaded machine distorts least.

    Bytecode is compiled as an installed package has it: a private ``PYTHONPYCACHEPREFIX``, even under
    ``PYTHONDONTWRITEBYTECODE``.
    """
    executable = Path(sys.executable).with_name("robotol")
    robotol = [str(executable)] if executable.exists() else [sys.executable, "-m", "robotol"]
    robotol_seconds, bare_seconds, results = [], [], {}
    with tempfile.TemporaryDirectory(prefix="robotol-paper-bench-") as directory:
        environment = {key: value for key, value in os.environ.items() if key != "PYTHONDONTWRITEBYTECODE"}
        environment["PYTHONPYCACHEPREFIX"] = str(Path(directory) / "bytecode")
        for run in range(runs + 1):
            out = Path(directory) / f"out{run}"
            start, start_cpu = time.perf_counter(), _child_cpu_seconds()
            subprocess.run([*robotol, "paper", "--out", str(out)], check=True, capture_output=True, env=environment)
            middle, middle_cpu = time.perf_counter(), _child_cpu_seconds()
            subprocess.run([sys.executable, __file__, "--bare"], check=True, capture_output=True, env=environment)
            end, end_cpu = time.perf_counter(), _child_cpu_seconds()
            if run:
                robotol_seconds.append((middle - start, middle_cpu - start_cpu))
                bare_seconds.append((end - middle, end_cpu - middle_cpu))
            results = json.loads((out / "results.json").read_text(encoding="utf-8"))
            shutil.rmtree(out)
    return robotol_seconds, bare_seconds, results


def stage_seconds() -> dict[str, float]:
    start = time.perf_counter()
    from robotol.paper.figures import paper_figures
    from robotol.paper.report import paper_document
    from robotol.paper.reproduce import reproduce_paper
    from robotol.paper.results_json import paper_results_text

    imported = time.perf_counter()
    comparison = reproduce_paper()
    reproduced = time.perf_counter()
    figures = paper_figures(comparison)
    drawn = time.perf_counter()
    from robotol.report.document import render_html, render_markdown

    document = paper_document(comparison, figures)
    render_markdown(document)
    render_html(document)
    paper_results_text(comparison)
    rendered = time.perf_counter()
    return {
        "imports": imported - start,
        "both studies + comparison (reproduce_paper)": reproduced - imported,
        "figures": drawn - reproduced,
        "report.md, report.html, results.json": rendered - drawn,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=5, help="number of timed runs of each (default 5)")
    parser.add_argument("--bare", action="store_true", help="run the bare numpy recomputation once and exit")
    arguments = parser.parse_args()
    if arguments.bare:
        json.dump(bare_recomputation(), sys.stdout)
        return
    print(f"python {platform.python_version()}, {platform.machine()}, {os.cpu_count()} CPUs")
    robotol_seconds, bare_seconds, results = timed_runs(arguments.runs)
    for index, (value, bare) in enumerate(zip(robotol_seconds, bare_seconds, strict=True), start=1):
        print(
            f"run {index}: robotol paper {value[0]:.2f} s (CPU {value[1]:.2f} s), "
            f"bare numpy {bare[0]:.2f} s (CPU {bare[1]:.2f} s)"
        )
    for measure, index in (("wall", 0), ("CPU", 1)):
        median = statistics.median(value[index] for value in robotol_seconds)
        bare_median = statistics.median(value[index] for value in bare_seconds)
        verdict = "within" if median / bare_median <= 2.0 else "over"
        print(
            f"{measure} time: robotol paper median {median:.2f} s, bare recomputation {bare_median:.2f} s, "
            f"ratio {median / bare_median:.2f} ({verdict} the target 2)"
        )
    print("largest difference, robotol against the bare recomputation:")
    for name, value in largest_difference(results).items():
        print(f"  {name}: {value:.2e} dB")
    print("one in-process run of robotol by stage:")
    for stage, value in stage_seconds().items():
        print(f"  {stage}: {value:.2f} s")


if __name__ == "__main__":
    main()
