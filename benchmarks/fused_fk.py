"""A fused, compiled forward-kinematics kernel (numba) of the same DH-chain arithmetic as robotol's numpy path.

The reference against which ``benchmarks/fk.py`` measures the numpy path: one loop over the evaluations, the
chain of each held in registers, the same products and sums per link as ``robotol.kinematics.forward._chain_end``
(cosines and sines through the half-angle tangent, as ``robotol.kinematics.forward.cos_sin``). Bench and test
only: robotol does not depend on numba. ``tests/kinematics/test_fused_kernel.py`` checks it against the numpy
path to round-off.

Public names: ``fused_forward_kinematics(robot, joints, deviations) -> (rotation (m, 3, 3), position (m, 3))``,
``fused_montecarlo_mean_square(robot, joints, indices, tolerances, nominal, samples, seed) -> (cases,)``.
"""

from __future__ import annotations

import numba
import numpy as np


@numba.njit(cache=False, fastmath=False, boundscheck=False)
def _cos_sin(angle: float) -> tuple[float, float]:
    tangent = np.tan(0.5 * angle)
    squared = tangent * tangent
    inverse = 1.0 / (1.0 + squared)
    return (1.0 - squared) * inverse, 2.0 * tangent * inverse


@numba.njit(cache=False, fastmath=False, boundscheck=False)
def _kernel(dh, prismatic, joints, deviations, base, tool, standard, rotation, position):  # pragma: no cover
    m, n = joints.shape[0], joints.shape[1]
    for i in range(m):
        c0x, c0y, c0z = base[0, 0], base[1, 0], base[2, 0]
        c1x, c1y, c1z = base[0, 1], base[1, 1], base[2, 1]
        c2x, c2y, c2z = base[0, 2], base[1, 2], base[2, 2]
        px, py, pz = base[0, 3], base[1, 3], base[2, 3]
        for link in range(n):
            # The effective parameters as robotol forms them: (dh + joint) + deviation.
            theta = dh[link, 0] + (0.0 if prismatic[link] else joints[i, link]) + deviations[i, link, 0]
            d = dh[link, 1] + (joints[i, link] if prismatic[link] else 0.0) + deviations[i, link, 1]
            a = dh[link, 2] + deviations[i, link, 2]
            ct, st = _cos_sin(theta)
            ca, sa = _cos_sin(dh[link, 3] + deviations[i, link, 3])
            if standard:
                xx, xy, xz = c0x * ct + c1x * st, c0y * ct + c1y * st, c0z * ct + c1z * st
                yx, yy, yz = c1x * ct - c0x * st, c1y * ct - c0y * st, c1z * ct - c0z * st
                px, py, pz = px + c2x * d, py + c2y * d, pz + c2z * d
                px, py, pz = px + xx * a, py + xy * a, pz + xz * a
                c1x, c1y, c1z = yx * ca + c2x * sa, yy * ca + c2y * sa, yz * ca + c2z * sa
                c2x, c2y, c2z = c2x * ca - yx * sa, c2y * ca - yy * sa, c2z * ca - yz * sa
                c0x, c0y, c0z = xx, xy, xz
            else:
                yx, yy, yz = c1x * ca + c2x * sa, c1y * ca + c2y * sa, c1z * ca + c2z * sa
                c2x, c2y, c2z = c2x * ca - c1x * sa, c2y * ca - c1y * sa, c2z * ca - c1z * sa
                px, py, pz = px + c0x * a, py + c0y * a, pz + c0z * a
                xx, xy, xz = c0x * ct + yx * st, c0y * ct + yy * st, c0z * ct + yz * st
                c1x, c1y, c1z = yx * ct - c0x * st, yy * ct - c0y * st, yz * ct - c0z * st
                px, py, pz = px + c2x * d, py + c2y * d, pz + c2z * d
                c0x, c0y, c0z = xx, xy, xz
        columns = ((c0x, c0y, c0z), (c1x, c1y, c1z), (c2x, c2y, c2z))
        for row in range(3):
            for j in range(3):
                rotation[i, row, j] = (
                    columns[0][row] * tool[0, j] + columns[1][row] * tool[1, j] + columns[2][row] * tool[2, j]
                )
        position[i, 0] = px + c0x * tool[0, 3] + c1x * tool[1, 3] + c2x * tool[2, 3]
        position[i, 1] = py + c0y * tool[0, 3] + c1y * tool[1, 3] + c2y * tool[2, 3]
        position[i, 2] = pz + c0z * tool[0, 3] + c1z * tool[1, 3] + c2z * tool[2, 3]


def fused_forward_kinematics(robot, joints: np.ndarray, deviations: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Poses of ``joints`` (m, n) with per-evaluation DH ``deviations`` (m, n, 4): rotation and position."""
    joints = np.ascontiguousarray(joints, dtype=float)
    deviations = np.ascontiguousarray(deviations, dtype=float)
    m = joints.shape[0]
    rotation, position = np.empty((m, 3, 3)), np.empty((m, 3))
    standard = robot.convention == "standard"
    _kernel(robot.dh, robot.prismatic, joints, deviations, robot.base, robot.tool, standard, rotation, position)
    return rotation, position


@numba.njit(cache=False, fastmath=False, boundscheck=False)
def _montecarlo_kernel(
    dh, prismatic, joints, indices, tolerances, base, tool, nominal, samples, standard, seed
):  # pragma: no cover
    """Per case, the mean square position error of ``samples`` robots: normal draws (sigma = tolerance) on the
    toleranced entries ``indices`` of the (n, 4) table, the chain, the tool offset, the distance to ``nominal``."""
    np.random.seed(seed)  # noqa: NPY002 (numba compiles the legacy functions: its own generator)
    n = joints.shape[0]
    cases = tolerances.shape[0]
    result = np.zeros(cases)
    deviation = np.zeros((n, 4))
    for case in range(cases):
        total = 0.0
        for _ in range(samples):
            for f in range(indices.shape[0]):
                deviation[indices[f] // 4, indices[f] % 4] = np.random.standard_normal() * tolerances[case, f]  # noqa: NPY002
            c0x, c0y, c0z = base[0, 0], base[1, 0], base[2, 0]
            c1x, c1y, c1z = base[0, 1], base[1, 1], base[2, 1]
            c2x, c2y, c2z = base[0, 2], base[1, 2], base[2, 2]
            px, py, pz = base[0, 3], base[1, 3], base[2, 3]
            for link in range(n):
                theta = dh[link, 0] + (0.0 if prismatic[link] else joints[link]) + deviation[link, 0]
                d = dh[link, 1] + (joints[link] if prismatic[link] else 0.0) + deviation[link, 1]
                a = dh[link, 2] + deviation[link, 2]
                ct, st = _cos_sin(theta)
                ca, sa = _cos_sin(dh[link, 3] + deviation[link, 3])
                if standard:
                    xx, xy, xz = c0x * ct + c1x * st, c0y * ct + c1y * st, c0z * ct + c1z * st
                    yx, yy, yz = c1x * ct - c0x * st, c1y * ct - c0y * st, c1z * ct - c0z * st
                    px, py, pz = px + c2x * d, py + c2y * d, pz + c2z * d
                    px, py, pz = px + xx * a, py + xy * a, pz + xz * a
                    c1x, c1y, c1z = yx * ca + c2x * sa, yy * ca + c2y * sa, yz * ca + c2z * sa
                    c2x, c2y, c2z = c2x * ca - yx * sa, c2y * ca - yy * sa, c2z * ca - yz * sa
                    c0x, c0y, c0z = xx, xy, xz
                else:
                    yx, yy, yz = c1x * ca + c2x * sa, c1y * ca + c2y * sa, c1z * ca + c2z * sa
                    c2x, c2y, c2z = c2x * ca - c1x * sa, c2y * ca - c1y * sa, c2z * ca - c1z * sa
                    px, py, pz = px + c0x * a, py + c0y * a, pz + c0z * a
                    xx, xy, xz = c0x * ct + yx * st, c0y * ct + yy * st, c0z * ct + yz * st
                    c1x, c1y, c1z = yx * ct - c0x * st, yy * ct - c0y * st, yz * ct - c0z * st
                    px, py, pz = px + c2x * d, py + c2y * d, pz + c2z * d
                    c0x, c0y, c0z = xx, xy, xz
            ex = px + c0x * tool[0, 3] + c1x * tool[1, 3] + c2x * tool[2, 3] - nominal[0]
            ey = py + c0y * tool[0, 3] + c1y * tool[1, 3] + c2y * tool[2, 3] - nominal[1]
            ez = pz + c0z * tool[0, 3] + c1z * tool[1, 3] + c2z * tool[2, 3] - nominal[2]
            total += ex * ex + ey * ey + ez * ez
        result[case] = total / samples
    return result


def fused_montecarlo_mean_square(robot, joints, indices, tolerances, nominal, samples: int, seed: int) -> np.ndarray:
    """The mean square position error per case (cases, ) of a Monte Carlo run at one pose, in one compiled loop
    (numba's own normal generator: the same arithmetic as robotol's loop, other random numbers)."""
    return _montecarlo_kernel(
        robot.dh,
        robot.prismatic,
        np.ascontiguousarray(joints, dtype=float),
        np.ascontiguousarray(indices, dtype=np.int64),
        np.ascontiguousarray(tolerances, dtype=float),
        robot.base,
        robot.tool,
        np.ascontiguousarray(nominal, dtype=float),
        samples,
        robot.convention == "standard",
        seed,
    )
