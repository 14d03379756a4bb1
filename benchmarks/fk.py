"""Forward-kinematics throughput: robotol's numpy path against a fused compiled kernel, and the Robotics Toolbox.

The fused kernel (``benchmarks/fused_fk.py``, numba, single-threaded) does the whole DH-chain arithmetic in one
compiled loop: the ratio robotol / fused says how close robotol comes to compiled code per core (target at least
0.7), both with its compiled chain (``ROBOTOL_COMPILED=1``: numpy for the link terms, the chain loop compiled;
what robotol runs by default, with numba installed, once a process has evaluated 5 x 10^6 chains) and with numpy
only (``ROBOTOL_COMPILED=0``; robotol without numba). The poses are compared with the fused kernel's (max |dT|,
round-off only) and robotol's two paths with each other (the same bits).

Every sample is a different robot: its 24 DH parameters are the Puma 560's plus a per-sample normal deviation
(0.1 mm on lengths, 0.05 deg on angles), at a per-sample random joint configuration. robotol evaluates the whole
batch in one call. The toolbox has no batched form over parameters, so a user must, per sample, either

* ``mutate``: write the sample's parameters into the links of one ``DHRobot`` and call ``fkine(q)``, or
* ``construct``: build a new ``DHRobot`` from ``RevoluteDH`` links and call ``fkine(q)``;

both are timed (``construct`` is so slow that it runs on the first ``--construct-samples`` samples only, and its
throughput is quoted per sample). The results are cross-checked: the toolbox's poses must equal robotol's.

A second comparison times robotol's whole Monte Carlo loop (``montecarlo_estimate`` in one process: draws,
deviation sets, kinematics, errors, sums) against a fused numba loop of the same arithmetic (numba's own normal
generator), both ways again.

The toolbox comparison runs when roboticstoolbox-python is installed (otherwise it is skipped, said so), for
example::

    python3 -m venv /work/venv-bench
    /work/venv-bench/bin/pip install roboticstoolbox-python -e .
    /work/venv-bench/bin/python benchmarks/fk.py
"""

from __future__ import annotations

import argparse
import os
import time
import warnings

import numpy as np

from robotol.kinematics import compiled, forward_kinematics, load_robot

LENGTH_SIGMA = 1e-4  # metres
ANGLE_SIGMA = np.radians(0.05)


def make_samples(robot, count: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """Joint configurations (count, 6) within the limits and DH deviations (count, 6, 4)."""
    rng = np.random.default_rng(seed)
    low, high = robot.joint_limits.T
    joints = rng.uniform(low, high, size=(count, robot.n_joints))
    sigma = np.array([ANGLE_SIGMA, LENGTH_SIGMA, LENGTH_SIGMA, ANGLE_SIGMA])
    deviations = rng.normal(size=(count, robot.n_joints, 4)) * sigma
    return joints, deviations


def time_robotol(robot, joints, deviations, repeats: int) -> tuple[float, np.ndarray]:
    best = np.inf
    pose = None
    for _ in range(repeats):
        start = time.perf_counter()
        pose = forward_kinematics(robot, joints, deviations)
        best = min(best, time.perf_counter() - start)
    return best, pose.matrix()


def toolbox_mutate(toolbox_robot, robot, joints, deviations) -> tuple[float, np.ndarray]:
    """One DHRobot whose link parameters are overwritten per sample; returns (seconds, poses (m, 4, 4))."""
    links = toolbox_robot.links
    parameters = robot.dh + deviations  # (m, 6, 4): theta offset, d, a, alpha
    poses = np.empty((len(joints), 4, 4))
    start = time.perf_counter()
    for sample in range(len(joints)):
        row = parameters[sample]
        for link, (theta, d, a, alpha) in zip(links, row, strict=True):
            link.offset = theta
            link.d = d
            link.a = a
            link.alpha = alpha
        poses[sample] = toolbox_robot.fkine(joints[sample]).A
    return time.perf_counter() - start, poses


def toolbox_construct(rtb, robot, joints, deviations) -> tuple[float, np.ndarray]:
    """A new DHRobot per sample; returns (seconds, poses (m, 4, 4))."""
    parameters = robot.dh + deviations
    poses = np.empty((len(joints), 4, 4))
    start = time.perf_counter()
    for sample in range(len(joints)):
        links = [rtb.RevoluteDH(d=d, a=a, alpha=alpha, offset=theta) for theta, d, a, alpha in parameters[sample]]
        poses[sample] = rtb.DHRobot(links).fkine(joints[sample]).A
    return time.perf_counter() - start, poses


def _fused_kernel():
    """The fused numba kernel, compiled before it is timed."""
    import sys
    from pathlib import Path

    sys.path.insert(0, str(Path(__file__).resolve().parent))
    from fused_fk import fused_forward_kinematics

    return fused_forward_kinematics


def compare_montecarlo(robot, samples: int, rounds: int) -> None:
    """robotol's Monte Carlo loop (``montecarlo_estimate``: draws, deviation sets, kinematics, errors, sums, in this
    process) against a fused numba loop of the same arithmetic (``fused_fk.fused_montecarlo_mean_square``), timed
    alternately in CPU time: 8 cases of 3 toleranced parameters at one pose, position error."""
    import sys
    from pathlib import Path

    from robotol.design.factors import ToleranceCases, parameter_flat_indices
    from robotol.evaluate import joint_poses, montecarlo_estimate

    sys.path.insert(0, str(Path(__file__).resolve().parent))
    from fused_fk import fused_montecarlo_mean_square

    parameters = ("a2", "d3", "theta2")
    levels = np.array([[(case >> bit) & 1 for bit in (2, 1, 0)] for case in range(8)])
    tolerances = np.where(levels == 0, 1.0, 2.0) * np.array([1e-4, 1e-4, np.radians(0.01)])
    cases = ToleranceCases(parameters, tolerances)
    joints = np.radians([10.0, -40.0, 60.0, 20.0, 30.0, 40.0])
    poses = joint_poses(robot, joints[None])
    indices = parameter_flat_indices(robot, parameters)
    fused_montecarlo_mean_square(robot, joints, indices, tolerances, poses.position[0], 16, 0)  # compile
    print(
        f"Monte Carlo loop: robotol's montecarlo_estimate against a fused numba loop of the same arithmetic "
        f"(puma560, 8 cases x {samples} samples, 1 pose, position; one core, CPU time, {rounds} rounds)"
    )
    header = f"{'path':>9} {'robotol /s':>12} {'fused /s':>12} {'ratio of best':>14} {'median ratio':>13}"
    print(header + f" {'S/N case 1 (dB)':>26}")
    times: dict[str, list[float]] = {"1": [], "0": [], "fused": []}
    sn = {}
    evaluations = 8 * samples
    for _ in range(rounds):
        for setting in ("1", "0"):
            _robotol_path(setting)
            start = time.process_time()
            estimate = montecarlo_estimate(robot, cases, poses, samples=samples, seed=3)
            times[setting].append(time.process_time() - start)
            sn[setting] = float(estimate.sn[0, 0])
        start = time.process_time()
        mean_square = fused_montecarlo_mean_square(robot, joints, indices, tolerances, poses.position[0], samples, 3)
        times["fused"].append(time.process_time() - start)
        sn["fused"] = float(-10.0 * np.log10(mean_square[0]))
    fused = min(times["fused"])
    for setting, name in (("1", "compiled"), ("0", "numpy")):
        ours = min(times[setting])
        ratios = [f / o for o, f in zip(times[setting], times["fused"], strict=True)]
        print(
            f"{name:>9} {evaluations / ours:>12.4g} {evaluations / fused:>12.4g} {fused / ours:>13.2f}x"
            f" {float(np.median(ratios)):>12.2f}x {sn[setting]:>12.4f} vs {sn['fused']:.4f}"
        )
    os.environ.pop("ROBOTOL_COMPILED")
    compiled.reset_for_tests()
    print("(other random numbers: the S/N agree within the Monte Carlo error, about 0.01 dB here)")


def _robotol_path(setting: str) -> None:
    """Choose robotol's chain for the timings that follow: ``"1"`` compiled, ``"0"`` numpy only."""
    os.environ["ROBOTOL_COMPILED"] = setting
    compiled.reset_for_tests()


def compare_fused(robot, sizes, seed: int, rounds: int) -> None:
    """robotol (its compiled chain, and its numpy-only path) and the fused kernel timed alternately, ``rounds``
    times each, so that a machine busy with other work slows all alike; the ratios of the best times and the
    medians of the per-round ratios are printed. All are one thread, timed in this process's CPU time
    (``time.process_time``): on a quiet machine the wall time, on a busy one without the time the process
    waited for a core."""
    import numba

    fused_forward_kinematics = _fused_kernel()
    joints, deviations = make_samples(robot, 2, seed)
    fused_forward_kinematics(robot, joints, deviations)  # compile
    for setting in ("1", "0"):  # load robotol's compiled chain (from numba's cache after the first run)
        _robotol_path(setting)
        forward_kinematics(robot, joints, deviations)
    print(
        f"robotol (compiled chain, ROBOTOL_COMPILED=1; numpy only, =0) vs a fused numba {numba.__version__} "
        "kernel of the same arithmetic (one core)"
    )
    print(f"timed alternately in CPU time, {rounds} rounds each; load average {os.getloadavg()[0]:.2f} at the start")
    header = f"{'samples':>9} {'path':>9} {'robotol /s':>12} {'fused /s':>12} {'ratio of best':>14}"
    print(header + f" {'median ratio':>13} {'max |dT|':>9}")
    for size in sizes:
        joints, deviations = make_samples(robot, size, seed)
        repeats = max(1, 200_000 // size)  # calls per timing: long enough for the clock at small sizes
        times: dict[str, list[float]] = {"1": [], "0": [], "fused": []}
        poses = {}
        for _ in range(rounds):
            for setting in ("1", "0"):
                _robotol_path(setting)
                start = time.process_time()
                for _ in range(repeats):
                    poses[setting] = forward_kinematics(robot, joints, deviations)
                times[setting].append((time.process_time() - start) / repeats)
            start = time.process_time()
            for _ in range(repeats):
                rotation, position = fused_forward_kinematics(robot, joints, deviations)
            times["fused"].append((time.process_time() - start) / repeats)
        fused = min(times["fused"])
        for setting, name in (("1", "compiled"), ("0", "numpy")):
            ours = min(times[setting])
            ratios = [f / o for o, f in zip(times[setting], times["fused"], strict=True)]
            pose = poses[setting]
            difference = max(
                float(np.abs(pose.rotation - rotation).max()), float(np.abs(pose.position - position).max())
            )
            print(
                f"{size:>9} {name:>9} {size / ours:>12.4g} {size / fused:>12.4g} {fused / ours:>13.2f}x"
                f" {float(np.median(ratios)):>12.2f}x {difference:>9.1e}"
            )
        same = np.array_equal(poses["1"].rotation, poses["0"].rotation)
        same = same and np.array_equal(poses["1"].position, poses["0"].position)
        print(f"{size:>9} robotol's two paths give {'the same bits' if same else 'DIFFERENT numbers'}")
    os.environ.pop("ROBOTOL_COMPILED")
    compiled.reset_for_tests()
    print("ratio = robotol's throughput over the fused kernel's (target at least 0.70x at every size)")
    print(f"load average {os.getloadavg()[0]:.2f} at the end")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=[10_000, 1_000_000])
    parser.add_argument("--construct-samples", type=int, default=1000)
    parser.add_argument("--toolbox-max-samples", type=int, default=None, help="cap the toolbox 'mutate' run")
    parser.add_argument("--seed", type=int, default=2024)
    parser.add_argument("--rounds", type=int, default=7, help="alternate timings of each path per size")
    parser.add_argument("--montecarlo-samples", type=int, default=65_536, help="samples per case of the loop")
    arguments = parser.parse_args()

    warnings.filterwarnings("ignore")
    robot = load_robot("puma560")
    compare_fused(robot, arguments.sizes, arguments.seed, arguments.rounds)
    compare_montecarlo(robot, arguments.montecarlo_samples, arguments.rounds)
    try:
        import roboticstoolbox as rtb
    except ImportError:
        print("roboticstoolbox-python is not installed: the toolbox comparison is skipped")
        return
    toolbox_robot = rtb.models.DH.Puma560()
    print(f"robotol puma560 vs roboticstoolbox-python {rtb.__version__} DHRobot.fkine; numpy {np.__version__}")
    print("per-sample perturbed DH parameters and joints; throughput in samples per second")
    header = f"{'samples':>9} {'robotol s':>10} {'robotol /s':>12} {'rtb mutate s':>13} {'rtb mutate /s':>14}"
    header += f" {'ratio':>7} {'rtb construct /s':>17} {'ratio':>8} {'max |dT|':>9}"
    print(header)
    for size in arguments.sizes:
        joints, deviations = make_samples(robot, size, arguments.seed)
        seconds, ours = time_robotol(robot, joints, deviations, repeats=3 if size <= 100_000 else 2)
        ours_rate = size / seconds
        toolbox_count = size if arguments.toolbox_max_samples is None else min(size, arguments.toolbox_max_samples)
        mutate_seconds, mutate_poses = toolbox_mutate(
            toolbox_robot, robot, joints[:toolbox_count], deviations[:toolbox_count]
        )
        mutate_rate = toolbox_count / mutate_seconds
        construct_count = min(size, arguments.construct_samples)
        construct_seconds, construct_poses = toolbox_construct(
            rtb, robot, joints[:construct_count], deviations[:construct_count]
        )
        construct_rate = construct_count / construct_seconds
        difference = max(
            float(np.abs(mutate_poses - ours[:toolbox_count]).max()),
            float(np.abs(construct_poses - ours[:construct_count]).max()),
        )
        print(
            f"{size:>9} {seconds:>10.4f} {ours_rate:>12.4g} {mutate_seconds:>13.2f} {mutate_rate:>14.4g}"
            f" {ours_rate / mutate_rate:>7.0f} {construct_rate:>17.4g} {ours_rate / construct_rate:>8.0f}"
            f" {difference:>9.1e}"
        )
        if toolbox_count < size:
            print(f"          (toolbox 'mutate' timed on the first {toolbox_count} samples)")
    print(f"rtb construct timed on the first {arguments.construct_samples} samples of each size")


if __name__ == "__main__":
    main()
