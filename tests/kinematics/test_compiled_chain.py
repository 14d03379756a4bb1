"""The optional compiled DH chain: the numpy chain's numbers bit for bit, and the rule that chooses it."""

from pathlib import Path

import numpy as np
import pytest

from robotol.errors import KinematicsError, RobotolError
from robotol.kinematics import Robot, compiled, forward_kinematics, load_robot
from robotol.kinematics.forward import frame_columns


@pytest.fixture(autouse=True)
def fresh_state(monkeypatch):
    monkeypatch.delenv("ROBOTOL_COMPILED", raising=False)
    compiled.reset_for_tests()
    yield
    compiled.reset_for_tests()


def _random_robot(convention: str, seed: int) -> Robot:
    rng = np.random.default_rng(seed)
    transforms = []
    for _ in range(2):
        angle = rng.uniform(-3, 3)
        transform = np.eye(4)
        transform[:3, :3] = [[np.cos(angle), -np.sin(angle), 0], [np.sin(angle), np.cos(angle), 0], [0, 0, 1]]
        transform[:3, 3] = rng.normal(size=3)
        transforms.append(transform)
    return Robot(
        name=f"random-{convention}",
        convention=convention,
        joint_types=("revolute", "prismatic", "revolute", "revolute", "prismatic", "revolute"),
        dh=rng.normal(size=(6, 4)),
        joint_limits=np.array([[-3.0, 3.0], [0.0, 1.0], [-3.0, 3.0], [-3.0, 3.0], [0.0, 1.0], [-3.0, 3.0]]),
        base=transforms[0],
        tool=transforms[1],
    )


def _both_paths(monkeypatch, evaluate):
    results = []
    for setting in ("0", "1"):
        monkeypatch.setenv("ROBOTOL_COMPILED", setting)
        compiled.reset_for_tests()
        results.append(evaluate())
    return results


ROBOTS = [
    _random_robot("standard", 1),
    _random_robot("modified", 2),
    load_robot("puma560"),
    load_robot("panda"),
    load_robot("planar2"),
]


@pytest.mark.parametrize("robot", ROBOTS, ids=lambda robot: robot.name)
@pytest.mark.parametrize("samples", [1, 7, 5000])
def test_the_compiled_chain_gives_the_numpy_chains_bits(monkeypatch, robot, samples):
    pytest.importorskip("numba")
    rng = np.random.default_rng(samples)
    low, high = robot.joint_limits.T
    joints = rng.uniform(low, high, size=(samples, robot.n_joints))
    table = rng.normal(size=(samples, robot.n_joints, 4)) * 1e-3
    flat = np.zeros((samples, robot.parameter_count))
    # A few toleranced table parameters, the rest constant (a deviation of the base or tool frame gives each
    # sample its own base, which the numpy chain takes).
    flat[:, [0, 5, 4 * robot.n_joints - 1]] = rng.normal(size=(samples, 3)) * 1e-3
    for deviations in (table, flat, None):
        numpy_pose, compiled_pose = _both_paths(monkeypatch, lambda: forward_kinematics(robot, joints, deviations))
        assert compiled._STATE["kernel"] is not None
        assert np.array_equal(numpy_pose.rotation, compiled_pose.rotation)
        assert np.array_equal(numpy_pose.position, compiled_pose.position)
    numpy_columns, compiled_columns = _both_paths(
        monkeypatch, lambda: [column.copy() for column in frame_columns(robot, joints, flat)]
    )
    assert all(np.array_equal(a, b) for a, b in zip(numpy_columns, compiled_columns, strict=True))


def test_a_study_gives_the_same_results_json_on_either_path(monkeypatch, tmp_path):
    pytest.importorskip("numba")
    from robotol.study import run_study
    from robotol.study.codec import result_json_text

    study = Path(__file__).resolve().parents[2] / "examples" / "two_link_optimize.toml"
    texts = _both_paths(monkeypatch, lambda: result_json_text(run_study(study)))
    assert texts[0] == texts[1]


def test_by_default_the_chain_is_compiled_only_after_enough_numpy_evaluations(monkeypatch):
    loads = []
    monkeypatch.setattr(compiled, "_load", lambda: loads.append(1) or "kernel")
    assert compiled.compiled_chain(compiled.COMPILE_AFTER - 1) is None
    assert compiled.compiled_chain(1) is None and not loads  # now COMPILE_AFTER chains are behind
    assert compiled.compiled_chain(10) == "kernel" and compiled.compiled_chain(10) == "kernel"
    assert loads == [1]


def test_setting_0_never_loads_the_compiled_chain_and_1_loads_it_at_once(monkeypatch):
    loads = []
    monkeypatch.setattr(compiled, "_load", lambda: loads.append(1) or "kernel")
    monkeypatch.setenv("ROBOTOL_COMPILED", "0")
    assert compiled.compiled_chain(10 * compiled.COMPILE_AFTER) is None
    assert compiled.compiled_chain(10 * compiled.COMPILE_AFTER) is None and not loads
    monkeypatch.setenv("ROBOTOL_COMPILED", "1")
    assert compiled.compiled_chain(1) == "kernel" and loads == [1]


def test_without_numba_the_numpy_chain_runs(monkeypatch):
    import sys

    monkeypatch.setitem(sys.modules, "numba", None)  # import numba raises ImportError
    monkeypatch.setenv("ROBOTOL_COMPILED", "1")
    assert compiled.compiled_chain(1) is None
    assert compiled.compiled_chain(1) is None  # not tried again
    robot = load_robot("puma560")
    pose = forward_kinematics(robot, np.zeros((3, 6)))
    np.testing.assert_allclose(pose.position, forward_kinematics(robot, np.zeros(6)).position[None].repeat(3, 0))


def test_a_bad_setting_is_a_one_line_error(monkeypatch, capsys):
    monkeypatch.setenv("ROBOTOL_COMPILED", "yes")
    with pytest.raises(KinematicsError, match=r"ROBOTOL_COMPILED must be 0 \(numpy only\), 1 \(compiled\) or unset"):
        forward_kinematics(load_robot("puma560"), np.zeros(6))
    assert issubclass(KinematicsError, RobotolError)
    from robotol.cli import main

    assert main(["fk", "puma560", "--joints-deg", "0", "0", "0", "0", "0", "0"]) == 2
    error = capsys.readouterr().err
    assert error.count("\n") == 1 and "ROBOTOL_COMPILED must be" in error


def test_a_large_study_loads_the_compiled_chain_before_it_starts_and_a_small_one_does_not(monkeypatch):
    from robotol.study import pipeline, run_study

    study = Path(__file__).resolve().parents[2] / "examples" / "two_link_optimize.toml"
    loads = []
    monkeypatch.setattr(pipeline, "load_compiled_chain", lambda: loads.append(1) or True)
    run_study(study)
    assert loads == []
    monkeypatch.setattr(pipeline, "COMPILE_AFTER", 1)
    run_study(study)
    assert loads == [1]


def test_the_dask_preload_loads_the_compiled_chain_unless_told_not_to(monkeypatch):
    from robotol.evaluate import worker

    loads = []
    monkeypatch.setattr(compiled, "_load", lambda: loads.append(1) or "kernel")
    monkeypatch.setenv("ROBOTOL_COMPILED", "0")
    worker.dask_setup(None)
    assert loads == [] and compiled.compiled_chain(1) is None
    monkeypatch.delenv("ROBOTOL_COMPILED")
    worker.dask_setup(None)
    assert loads == [1] and compiled.compiled_chain(1) == "kernel"


def test_validate_calibrates_the_chain_a_large_run_will_use(monkeypatch):
    from robotol.study import load_study, pipeline
    from robotol.study.planning import plan_run

    study = load_study(Path(__file__).resolve().parents[2] / "examples" / "two_link_optimize.toml")
    loads = []
    monkeypatch.setattr(pipeline, "load_compiled_chain", lambda: loads.append(1) or True)
    plan_run(study, estimate_time=True)
    assert loads == []  # a small study: numpy, as its run
    monkeypatch.setattr(pipeline, "COMPILE_AFTER", 1)
    plan_run(study, estimate_time=True)
    assert loads == [1]


def test_a_process_pool_for_a_large_study_starts_its_workers_with_the_compiled_chain(monkeypatch):
    import argparse

    from robotol.cli import _engine

    started = []

    class Pool:
        def __init__(self, max_workers, initializer=None):
            started.append(initializer)

        def shutdown(self, **options):
            pass

    monkeypatch.setattr("concurrent.futures.ProcessPoolExecutor", Pool)
    options = argparse.Namespace(workers=2, scheduler=None)
    for compiled_chain in (False, True):
        with _engine.study_executor(options, 10**9, compiled_chain=compiled_chain):
            pass
    assert started == [None, compiled.load_compiled_chain]
