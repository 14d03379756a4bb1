"""The fused numba kernel of benchmarks/fk.py does the numpy path's arithmetic: the same poses to round-off."""

import importlib.util
from pathlib import Path

import numpy as np
import pytest

from robotol.kinematics import forward_kinematics, load_robot

pytest.importorskip("numba")
KERNEL = Path(__file__).resolve().parents[2] / "benchmarks" / "fused_fk.py"


@pytest.fixture(scope="module")
def fused():
    spec = importlib.util.spec_from_file_location("fused_fk", KERNEL)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.fused_forward_kinematics


@pytest.mark.parametrize("name", ["puma560", "panda", "kr5", "rhino"])
def test_fused_kernel_equals_the_numpy_path(fused, name):
    robot = load_robot(name)
    rng = np.random.default_rng(5)
    low, high = robot.joint_limits.T
    joints = rng.uniform(low, high, size=(500, robot.n_joints))
    deviations = rng.normal(size=(500, robot.n_joints, 4)) * 1e-3
    rotation, position = fused(robot, joints, deviations)
    pose = forward_kinematics(robot, joints, deviations)
    np.testing.assert_allclose(rotation, pose.rotation, rtol=0, atol=1e-14)
    np.testing.assert_allclose(position, pose.position, rtol=0, atol=1e-14 * max(1.0, np.abs(pose.position).max()))
