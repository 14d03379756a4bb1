"""The execution interface: tasks merged once each, in task order, whatever the executor does; a study's
results.json is the same on a fake executor, a process pool and a local dask cluster as in one process."""

import concurrent.futures
import os
import signal
import socket
import threading
from concurrent.futures.process import BrokenProcessPool

import numpy as np
import pytest

from robotol.cli import main
from robotol.errors import RobotolError
from robotol.evaluate.engine import RETRIES, run_tasks
from robotol.study import run_study
from robotol.study.result import result_json_text
from study_samples import SMALL_STUDY

# Four sample blocks of Monte Carlo with a spec: several tasks, population counts and the worst pose per robot.
STUDY = SMALL_STUDY.replace("samples = 400", "samples = 12388") + "\n[spec]\nposition = { max = 0.04 }\n"


@pytest.fixture(scope="module")
def study_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("engine") / "study.toml"
    path.write_text(STUDY, encoding="utf-8")
    return path


@pytest.fixture(scope="module")
def serial_json(study_file):
    return result_json_text(run_study(study_file))


def _square(value: int) -> int:
    if value < 0:
        raise RobotolError(f"negative value {value}")
    return value * value


class ReverseExecutor(concurrent.futures.Executor):
    """Holds the submitted tasks and completes them newest first, once no more arrive (a worst-case order)."""

    def __init__(self) -> None:
        self.waiting: list[tuple[concurrent.futures.Future, object, tuple]] = []
        self.completed: list[tuple] = []
        self.lock = threading.Lock()
        self.arrived = threading.Event()
        self.stopped = False
        self.thread = threading.Thread(target=self._work, daemon=True)
        self.thread.start()

    def submit(self, function, /, *arguments, **keywords):
        future = concurrent.futures.Future()
        with self.lock:
            self.waiting.append((future, function, arguments))
        self.arrived.set()
        return future

    def _work(self) -> None:
        while not self.stopped:
            if not self.arrived.wait(0.05):
                continue
            while self.arrived.wait(0.02):  # let the caller fill its window first
                self.arrived.clear()
            with self.lock:
                batch, self.waiting = self.waiting[::-1], []
            for future, function, arguments in batch:
                if future.set_running_or_notify_cancel():
                    try:
                        future.set_result(function(*arguments))
                    except BaseException as error:
                        future.set_exception(error)
                    self.completed.append(arguments)

    def shutdown(self, wait=True, *, cancel_futures=False):
        self.stopped = True
        self.thread.join()


class BreakOnceExecutor(concurrent.futures.ThreadPoolExecutor):
    """Every task's first attempt fails as if its worker process had died."""

    def __init__(self) -> None:
        super().__init__(max_workers=2)
        self.attempts: dict[tuple, int] = {}

    def submit(self, function, /, *arguments, **keywords):
        self.attempts[arguments] = self.attempts.get(arguments, 0) + 1
        if self.attempts[arguments] == 1:
            future = concurrent.futures.Future()
            future.set_exception(BrokenProcessPool("a worker died"))
            return future
        return super().submit(function, *arguments)


def test_reverse_completion_still_merges_in_task_order():
    executor = ReverseExecutor()
    merged = []
    try:
        run_tasks(_square, [(value,) for value in range(20)], lambda i, r: merged.append((i, r)), executor=executor)
    finally:
        executor.shutdown()
    assert merged == [(value, value * value) for value in range(20)]
    order = [arguments[0] for arguments in executor.completed]
    assert order != sorted(order)  # the executor really did complete them out of order


def test_a_task_whose_worker_died_is_resubmitted_and_merged_once():
    executor = BreakOnceExecutor()
    merged, progress = [], []
    with executor:
        run_tasks(
            _square,
            [(value,) for value in range(6)],
            lambda i, r: merged.append((i, r)),
            executor=executor,
            weights=[10] * 6,
            progress=progress.append,
        )
    assert merged == [(value, value * value) for value in range(6)]
    assert set(executor.attempts.values()) == {2} and progress == [10] * 6


def test_a_task_that_keeps_losing_its_worker_runs_here():
    class AlwaysBroken(concurrent.futures.Executor):
        def submit(self, function, /, *arguments, **keywords):
            future = concurrent.futures.Future()
            future.set_exception(BrokenProcessPool("gone"))
            self.calls = getattr(self, "calls", 0) + 1
            return future

    executor = AlwaysBroken()
    merged = []
    run_tasks(_square, [(3,), (4,)], lambda i, r: merged.append(r), executor=executor, window=1)
    assert merged == [9, 16] and executor.calls == 2 * (RETRIES + 1)


def test_a_failing_task_cancels_the_rest_and_raises():
    with concurrent.futures.ThreadPoolExecutor(max_workers=1) as executor:
        merged = []
        with pytest.raises(RobotolError, match="negative value -1"):
            run_tasks(_square, [(2,), (-1,), (5,)], lambda i, r: merged.append(r), executor=executor)
    assert merged == [4]


def test_study_on_a_reverse_order_executor_equals_the_serial_run(study_file, serial_json):
    executor = ReverseExecutor()
    try:
        text = result_json_text(run_study(study_file, executor=executor))
    finally:
        executor.shutdown()
    assert text == serial_json
    assert len(executor.completed) > 1


def test_study_on_a_two_process_pool_equals_the_serial_run(study_file, serial_json):
    with concurrent.futures.ProcessPoolExecutor(max_workers=2) as executor:
        assert result_json_text(run_study(study_file, executor=executor)) == serial_json


@pytest.fixture(scope="module")
def dask_cluster():
    distributed = pytest.importorskip("distributed")
    cluster = distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=None
    )
    client = distributed.Client(cluster, set_as_default=False)
    yield cluster, client
    client.close()
    cluster.close()


def test_study_on_a_local_dask_cluster_equals_the_serial_run(study_file, serial_json, dask_cluster):
    _, client = dask_cluster
    executor = client.get_executor(pure=False)
    assert result_json_text(run_study(study_file, executor=executor)) == serial_json


def test_killing_a_dask_worker_mid_run_gives_the_same_results(study_file, serial_json, dask_cluster):
    _, client = dask_cluster
    client.wait_for_workers(2, timeout=60)
    pids = [pid for pid in client.run(os.getpid).values() if pid != os.getpid()]
    killed = []

    def kill_one(done: int, total: int) -> None:
        if not killed and 0 < done < total:
            os.kill(pids[0], signal.SIGKILL)
            killed.append(done)

    text = result_json_text(run_study(study_file, executor=client.get_executor(pure=False), progress=kill_one))
    assert killed and text == serial_json


def test_an_unreachable_scheduler_is_exit_2_naming_the_address(study_file, tmp_path, monkeypatch, capsys):
    pytest.importorskip("distributed")
    monkeypatch.setattr("robotol.cli._engine.CONNECT_TIMEOUT", 1)
    with socket.socket() as probe:  # a port nothing listens on: bound, then closed
        probe.bind(("127.0.0.1", 0))
        port = probe.getsockname()[1]
    address = f"tcp://127.0.0.1:{port}"
    out = tmp_path / "out"
    assert main(["run", str(study_file), "--out", str(out), "--scheduler", address]) == 2
    error = capsys.readouterr().err.strip()
    assert error.startswith("robotol: error: cannot reach the dask scheduler at " + address)
    assert "\n" not in error and not out.exists()


def test_run_with_two_workers_writes_the_serial_results(study_file, serial_json, tmp_path):
    out = tmp_path / "out"
    assert main(["run", str(study_file), "--out", str(out), "--workers", "2"]) == 0
    assert (out / "results.json").read_text(encoding="utf-8") == serial_json


class _Interrupt:
    """A progress bar whose second update (the first Monte Carlo task) is Ctrl-C."""

    def __init__(self) -> None:
        self.calls = 0

    def __call__(self, done: int, total: int) -> None:
        self.calls += 1
        if self.calls == 2:
            raise KeyboardInterrupt

    def close(self) -> None:
        pass


def test_ctrl_c_cancels_the_tasks_and_leaves_no_output_directory(study_file, tmp_path, monkeypatch):
    submitted = []
    original = concurrent.futures.ProcessPoolExecutor.submit

    def counting_submit(self, *arguments, **keywords):
        future = original(self, *arguments, **keywords)
        submitted.append(future)
        return future

    monkeypatch.setattr(concurrent.futures.ProcessPoolExecutor, "submit", counting_submit)
    monkeypatch.setattr("robotol.report.progress_for", _Interrupt)  # imported by the handler
    out = tmp_path / "out"
    assert main(["run", str(study_file), "--out", str(out), "--workers", "2"]) == 130
    assert not out.exists()
    assert len(submitted) > 1  # the interrupt came while tasks were out on the pool


def test_an_interrupt_cancels_the_outstanding_tasks():
    ran = []

    def record(value):
        ran.append(value)
        return value

    def merge(index, result):
        raise KeyboardInterrupt

    with concurrent.futures.ThreadPoolExecutor(max_workers=1) as executor, pytest.raises(KeyboardInterrupt):
        run_tasks(record, [(value,) for value in range(40)], merge, executor=executor, window=40)
    assert len(ran) < 40  # the tasks not yet started were cancelled, not run


def test_validate_estimates_the_run_time_for_the_chosen_workers(study_file, capsys):
    import json

    assert main(["validate", str(study_file), "--workers", "2", "--format", "json"]) == 0
    two = json.loads(capsys.readouterr().out)
    assert main(["validate", str(study_file), "--workers", "1", "--format", "json"]) == 0
    one = json.loads(capsys.readouterr().out)
    assert (two["workers"], one["workers"]) == (2, 1)
    assert one["estimated_seconds"] == pytest.approx(one["planned_evaluations"] / one["evaluations_per_second"])
    assert two["estimated_seconds"] > 0 and two["memory_budget_bytes"] == 64 * 2**20
    assert main(["validate", str(study_file), "--workers", "2"]) == 0
    assert "on 2 worker(s)" in capsys.readouterr().out
    # Without --workers a study of 10^8 evaluations or fewer is not timed (no calibration run).
    assert main(["validate", str(study_file), "--format", "json"]) == 0
    assert json.loads(capsys.readouterr().out)["estimated_seconds"] is None


def test_the_exhaustive_allocation_grid_in_tasks_equals_one_pass(monkeypatch):
    from robotol.optimize import allocation as allocation_module
    from robotol.optimize.allocation import allocate
    from robotol.optimize.costs import FactorCost, ReciprocalCost
    from robotol.optimize.model import MeanSquareModel, Target

    rng = np.random.default_rng(3)
    names = ("a1", "a2", "theta1", "theta2", "d3")
    model = MeanSquareModel(names, rng.uniform(0.1, 10.0, size=(6, len(names))), "position", "mm")
    grades = np.linspace(0.01, 0.2, 9)
    costs = [FactorCost(name, ReciprocalCost(0.5, float(rng.uniform(1, 3))), grades, (0.01, 0.2)) for name in names]
    target = Target("max_rms_error", 0.5, "worst")
    whole = allocate(model, costs, target, method="exhaustive")
    monkeypatch.setattr(allocation_module, "_CHUNK", 1000)  # 60 chunks of the 59,049-point grid
    executor = ReverseExecutor()
    try:
        chunked = allocate(model, costs, target, method="exhaustive", executor=executor)
    finally:
        executor.shutdown()
    assert len(executor.completed) == 60 and whole.feasible
    np.testing.assert_array_equal(chunked.tolerances, whole.tolerances)
    assert chunked.cost == whole.cost
    np.testing.assert_array_equal(chunked.pareto.cost, whole.pareto.cost)


@pytest.mark.parametrize("response", ["position", "orientation"])
def test_a_urdf_robot_with_base_and_tool_factors_runs_bit_identically_on_any_executor(response):
    from pathlib import Path

    from robotol.design import tolerance_cases
    from robotol.evaluate import joint_poses, montecarlo_estimate, taguchi_estimate
    from robotol.kinematics import load_urdf

    robot = load_urdf(Path(__file__).parents[1] / "data" / "urdf" / "ur5_robot.urdf", tip_link="tool0")
    joints = np.random.default_rng(5).uniform(-2.0, 2.0, (40, robot.n_joints))
    poses = joint_poses(robot, joints)
    parameters = ["shoulder_lift_joint.offset_deg", "elbow_joint.z", "wrist_1_joint.roll_deg", "base.yaw_deg", "tool.x"]
    cases = tolerance_cases(
        parameters, [[0.02, 0.0005, 0.05, 0.01, 0.001], [0.05, 0.0002, 0.02, 0.03, 0.002]], degrees=True
    )
    common = {"response": response, "orientation_metric": "geodesic"}
    serial_mc = montecarlo_estimate(robot, cases, poses, samples=9000, seed=4, **common)
    serial_tm = taguchi_estimate(robot, cases, poses, **common)
    # A 1 MiB budget cuts the poses and the sample blocks into many tasks; the threads complete them in any order.
    with concurrent.futures.ThreadPoolExecutor(max_workers=3) as executor:
        chunked_mc = montecarlo_estimate(
            robot, cases, poses, samples=9000, seed=4, memory_bytes=2**20, executor=executor, **common
        )
        chunked_tm = taguchi_estimate(robot, cases, poses, memory_bytes=2**20, executor=executor, **common)
    assert np.array_equal(serial_mc.mean_square, chunked_mc.mean_square)
    assert np.array_equal(serial_tm.mean_square, chunked_tm.mean_square)
    assert np.all(np.isfinite(serial_mc.sn)) and np.all(serial_mc.mean_square > 0)


def test_the_position_only_path_equals_forward_kinematics_for_urdf_and_frame_deviations():
    from pathlib import Path

    from robotol.evaluate import joint_poses
    from robotol.evaluate.batch import evaluate_deviations
    from robotol.kinematics import forward_kinematics, load_robot, load_urdf

    rng = np.random.default_rng(11)
    urdf = load_urdf(Path(__file__).parents[1] / "data" / "urdf" / "panda.urdf", tip_link="panda_hand_tcp")
    for robot in (urdf, load_robot("puma560")):
        poses = joint_poses(robot, rng.uniform(-1.0, 1.0, (5, robot.n_joints)))
        deviations = rng.normal(0.0, 1e-3, (2, 3, robot.parameter_count))  # the table and the base/tool frames
        errors = evaluate_deviations(robot, poses, deviations, "position", "rpy")
        tool = forward_kinematics(robot, poses.joints, deviations[..., np.newaxis, :]).position
        expected = np.sqrt(((tool - poses.position) ** 2).sum(axis=-1))
        np.testing.assert_allclose(errors, expected, rtol=1e-12, atol=1e-15)
        assert errors.shape == (2, 3, 5) and np.all(errors > 0)
