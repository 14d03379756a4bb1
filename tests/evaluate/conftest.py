"""The paper's two case studies as fixtures, and its printed tables (tests/data/experiment, sources in the files)."""

from pathlib import Path

import numpy as np
import pytest

from robotol.design import full_factorial_design, noise_plan, tolerance_factor
from robotol.evaluate import joint_poses
from robotol.kinematics import load_robot

DATA = Path(__file__).resolve().parents[1] / "data" / "experiment"
RHINO_JOINTS_DEG = (22.881, 70.350, 100.075, -228.676, 126.276)


def read_table(name: str) -> dict[str, np.ndarray]:
    """Columns of a transcribed table, by header name."""
    lines = [line for line in (DATA / name).read_text(encoding="utf-8").splitlines() if not line.startswith("#")]
    header = lines[0].split(",")
    rows = np.array([[float(value) for value in line.split(",")] for line in lines[1:]])
    return {key: rows[:, index] for index, key in enumerate(header)}


@pytest.fixture(scope="session")
def planar():
    """(robot, inner design, poses, noise plan) of the paper's Section 4.1."""
    robot = load_robot("planar2")
    factors = [
        tolerance_factor("a1", [0.015, 0.03], name="L1"),
        tolerance_factor("a2", [0.015, 0.03], name="L2"),
        tolerance_factor("theta1", [0.15, 0.3], degrees=True),
        tolerance_factor("theta2", [0.15, 0.3], degrees=True),
    ]
    return (
        robot,
        full_factorial_design(factors),
        joint_poses(robot, [0.0, 0.0]),
        noise_plan(4, array="L8", columns=[0, 1, 3, 6]),
    )


@pytest.fixture(scope="session")
def rhino():
    """(robot, inner design, poses, noise plan) of the paper's Section 4.2."""
    robot = load_robot("rhino")
    factors = [tolerance_factor(f"theta{index}", [0.05, 0.10], degrees=True) for index in range(1, 6)]
    poses = joint_poses(robot, RHINO_JOINTS_DEG, degrees=True)
    return robot, full_factorial_design(factors), poses, noise_plan(5, array="L16", columns=[0, 1, 3, 7, 14])


@pytest.fixture(scope="session")
def table1():
    return read_table("table1_planar.csv")


@pytest.fixture(scope="session")
def table3():
    return read_table("table3_rhino_position.csv")
