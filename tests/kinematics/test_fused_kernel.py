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


def test_the_fused_montecarlo_loop_estimates_what_robotol_estimates():
    spec = importlib.util.spec_from_file_location("fused_fk_mc", KERNEL)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    from robotol.design.factors import ToleranceCases, parameter_flat_indices
    from robotol.evaluate import joint_poses, montecarlo_estimate

    robot = load_robot("puma560")
    parameters = ("a2", "d3", "theta2")
    tolerances = np.array([[1e-4, 1e-4, np.radians(0.01)], [2e-4, 1e-4, np.radians(0.02)]])
    joints = np.radians([10.0, -40.0, 60.0, 20.0, 30.0, 40.0])
    poses = joint_poses(robot, joints[None])
    indices = parameter_flat_indices(robot, parameters)
    fused = module.fused_montecarlo_mean_square(robot, joints, indices, tolerances, poses.position[0], 40_000, 1)
    ours = montecarlo_estimate(robot, ToleranceCases(parameters, tolerances), poses, samples=40_000, seed=1)
    # Other random numbers: the mean squares agree within their sampling error (about 0.7 % each here).
    np.testing.assert_allclose(fused, ours.mean_square[:, 0], rtol=0.04)
