"""Forward-kinematics time of a URDF chain against the DH table of the same arm (the UR5), per joint.

Both robots have six joints, so the time ratio is the ratio per joint. Three regimes of per-sample deviations:

* ``nominal``: no deviations;
* ``4 per joint``: the DH arm's theta, d, a, alpha against the URDF joint's offset, x, z and pitch (the same number
  of perturbed parameters);
* ``all``: every DH parameter (4 per joint) against every URDF placement parameter (x, y, z, roll, pitch, yaw and
  the offset: 7 per joint; the axis tilts stay nominal).

A URDF joint costs one elementary step per nonzero placement component, so its time grows with the number of
perturbed parameters. Run by hand: ``python benchmarks/urdf_fk.py [--samples 100000]``.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from robotol.kinematics import forward_kinematics, load_robot, load_urdf

URDF = Path(__file__).resolve().parents[1] / "tests" / "data" / "urdf" / "ur5_robot.urdf"
SIGMA = 1e-4


def best_time(robot, joints, deviations, repeats: int) -> float:
    best = np.inf
    for _ in range(repeats):
        start = time.perf_counter()
        forward_kinematics(robot, joints, deviations)
        best = min(best, time.perf_counter() - start)
    return best


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=100_000)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--seed", type=int, default=2024)
    arguments = parser.parse_args()
    dh = load_robot("ur5")
    urdf = load_urdf(URDF, base_link="base_link", tip_link="tool0")
    rng = np.random.default_rng(arguments.seed)
    count = arguments.samples
    joints = rng.uniform(-np.pi, np.pi, size=(count, 6))
    dh_all = rng.normal(size=(count, 6, 4)) * SIGMA
    urdf_all = np.zeros((count, 6, 9))
    urdf_all[..., :7] = rng.normal(size=(count, 6, 7)) * SIGMA
    urdf_four = np.zeros((count, 6, 9))
    for column in (6, 0, 2, 4):  # offset, x, z, pitch
        urdf_four[..., column] = rng.normal(size=(count, 6)) * SIGMA
    print(f"UR5, {count} samples, best of {arguments.repeats}; seconds per call and URDF / DH ratio (per joint)")
    print(f"{'deviations':<14} {'DH s':>9} {'URDF s':>9} {'ratio':>7}")
    for label, dh_deviations, urdf_deviations in (
        ("nominal", None, None),
        ("4 per joint", dh_all, urdf_four),
        ("all", dh_all, urdf_all),
    ):
        dh_seconds = best_time(dh, joints, dh_deviations, arguments.repeats)
        urdf_seconds = best_time(urdf, joints, urdf_deviations, arguments.repeats)
        print(f"{label:<14} {dh_seconds:>9.4f} {urdf_seconds:>9.4f} {urdf_seconds / dh_seconds:>7.2f}")


if __name__ == "__main__":
    main()
