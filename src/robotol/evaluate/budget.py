"""The one memory budget policy: how much a chunk of kinematics work may hold, and how the work is cut.

Every evaluation of "these deviations at these poses" (forward kinematics, Taguchi, Monte Carlo, the Sobol
indices) goes through :func:`robotol.evaluate.batch.evaluate_deviations`, which runs forward kinematics on
sub-batches of :data:`KINEMATICS_CHUNK` evaluations, so its working arrays are a fixed size and stay in cache.
What grows with a chunk is what the caller keeps per evaluation: the errors themselves and the few arrays the
estimator derives from them (:data:`RETAINED_BYTES`). A chunk (a *task*: some sample blocks x a group of cases x
a run of poses) is cut so that ``working_bytes(...)`` stays within the budget, whatever the number of poses,
cases and samples. With several workers each task holds its own budget.

Public names
------------
``DEFAULT_MEMORY_BYTES``, ``KINEMATICS_CHUNK``, ``RETAINED_BYTES``, ``ERROR_ONLY_BYTES``,
``check_memory(memory_bytes)``, ``bytes_per_evaluation(n_joints, parameters_per_joint=4)``,
``kinematics_bytes(n_joints, parameters_per_joint=4)``, ``working_bytes(evaluations, n_joints,
parameters_per_joint=4)``, ``rows_within(memory_bytes, row_bytes)``, ``evaluations_within(memory_bytes, n_joints,
parameters_per_joint=4, retained_bytes=RETAINED_BYTES, fixed_bytes=0)``, ``SUM_SLICE_EVALUATIONS``, ``TaskPlan``,
``plan_tasks(cases, samples, poses, n_joints, memory_bytes, block, ...)``. ``parameters_per_joint`` is
``len(robot.parameter_kinds)``: 4 per DH link, 9 per URDF joint.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from robotol.errors import RobotolError

DEFAULT_MEMORY_BYTES = 64 * 2**20
"""Default working-memory budget of one task (64 MiB)."""

KINEMATICS_CHUNK = 4096
"""Evaluations per forward-kinematics call inside :func:`robotol.evaluate.batch.evaluate_deviations`: small
enough that its working arrays stay in the CPU cache, large enough that numpy's per-call overhead is amortised."""

RETAINED_BYTES = 8 * 6
"""Bytes a task keeps per evaluation: the error and up to five arrays of the same size derived from it (square,
fourth power, histogram bin indices and their offsets, the stored population)."""

ERROR_ONLY_BYTES = 8
"""Bytes a Monte Carlo task without population statistics (no ``[spec]``) keeps per evaluation: the error. It sums
the errors a slice of :data:`SUM_SLICE_EVALUATIONS` at a time (a copy and its square: a fixed 4 MiB)."""

SUM_SLICE_EVALUATIONS = 4096 * 64
"""Evaluations a Monte Carlo task without population statistics copies (and squares) at once to sum them."""


def check_memory(memory_bytes: int) -> int:
    """Validate a memory budget (bytes, >= 1 MiB)."""
    if isinstance(memory_bytes, bool) or not isinstance(memory_bytes, int | np.integer) or memory_bytes < 2**20:
        raise RobotolError(f"memory budget must be an integer number of bytes >= 1 MiB; got {memory_bytes!r}")
    return int(memory_bytes)


def bytes_per_evaluation(n_joints: int, parameters_per_joint: int = 4) -> int:
    """Working memory of one forward-kinematics evaluation inside a kinematics chunk (bytes).

    The deviations and link parameters (2 x k n floats, k = 4 per DH link, 9 per URDF joint), the frame columns
    and their temporaries (about 48 floats per link step, a few alive at once), the output pose (12) and the
    metric's temporaries (about 24).
    """
    return 8 * (2 * parameters_per_joint * n_joints + 4 * 48 + 12 + 24)


def kinematics_bytes(n_joints: int, parameters_per_joint: int = 4) -> int:
    """The fixed working memory of one kinematics chunk (bytes), whatever the size of the whole batch."""
    return KINEMATICS_CHUNK * bytes_per_evaluation(n_joints, parameters_per_joint)


def working_bytes(evaluations: int, n_joints: int, parameters_per_joint: int = 4) -> int:
    """Memory a task of ``evaluations`` holds at its peak (bytes): its retained arrays and one kinematics chunk."""
    return int(evaluations) * RETAINED_BYTES + kinematics_bytes(n_joints, parameters_per_joint)


def rows_within(memory_bytes: int, row_bytes: int) -> int:
    """How many rows of ``row_bytes`` each fit ``memory_bytes`` (at least one)."""
    return max(1, check_memory(memory_bytes) // max(1, int(row_bytes)))


def evaluations_within(
    memory_bytes: int,
    n_joints: int,
    parameters_per_joint: int = 4,
    retained_bytes: int = RETAINED_BYTES,
    fixed_bytes: int = 0,
) -> int:
    """The most evaluations one task may hold within ``memory_bytes`` (at least one kinematics chunk's worth),
    keeping ``retained_bytes`` per evaluation beside one kinematics chunk and ``fixed_bytes`` of other work."""
    free = check_memory(memory_bytes) - kinematics_bytes(n_joints, parameters_per_joint) - fixed_bytes
    return max(KINEMATICS_CHUNK, free // retained_bytes)


@dataclass(frozen=True)
class TaskPlan:
    """How the samples x cases x poses of an estimator are cut into tasks.

    Attributes
    ----------
    block : int
        Samples per random-number block (the unit of summation: results do not depend on the other fields).
    blocks_per_task : int
        Sample blocks evaluated by one task.
    case_group : int
        Cases evaluated together.
    pose_chunk : int
        Poses evaluated together.
    samples, cases, poses : int
        The whole work.
    """

    block: int
    blocks_per_task: int
    case_group: int
    pose_chunk: int
    samples: int
    cases: int
    poses: int

    @property
    def blocks(self) -> int:
        """Sample blocks in all."""
        return math.ceil(self.samples / self.block)

    def tasks(self) -> list[tuple[range, range, range]]:
        """The tasks in their fixed merge order: (sample blocks, cases, poses), poses fastest, blocks slowest."""
        return [
            (
                range(first_block, min(first_block + self.blocks_per_task, self.blocks)),
                range(first_case, min(first_case + self.case_group, self.cases)),
                range(first_pose, min(first_pose + self.pose_chunk, self.poses)),
            )
            for first_block in range(0, self.blocks, self.blocks_per_task)
            for first_case in range(0, self.cases, self.case_group)
            for first_pose in range(0, self.poses, self.pose_chunk)
        ]


def _balanced(count: int, largest: int) -> int:
    """The piece size that cuts ``count`` into as few pieces of at most ``largest`` as possible, evenly."""
    largest = max(1, min(count, int(largest)))
    return math.ceil(count / math.ceil(count / largest))


def plan_tasks(
    cases: int,
    samples: int,
    poses: int,
    n_joints: int,
    memory_bytes: int,
    block: int,
    *,
    chunk_samples: int | None = None,
    min_tasks: int = 1,
    parameters_per_joint: int = 4,
    retained_bytes: int = RETAINED_BYTES,
    fixed_bytes: int = 0,
) -> TaskPlan:
    """Cut ``cases`` x ``samples`` x ``poses`` evaluations into tasks that each fit ``memory_bytes``.

    A task is first made as wide as possible over poses (then cases) for one block; if a whole block of every
    case and pose fits, it takes several blocks, but no more than leaves ``min_tasks`` tasks (so that that many
    workers have work). ``chunk_samples`` forces the samples per task (rounded up to whole blocks), still
    within the budget's pose and case cut. A task holds ``retained_bytes`` per evaluation and ``fixed_bytes``
    beside one kinematics chunk.
    """
    allowed = evaluations_within(memory_bytes, n_joints, parameters_per_joint, retained_bytes, fixed_bytes)
    samples_in_block = min(block, samples)
    pose_chunk = _balanced(poses, allowed // samples_in_block)
    case_group = _balanced(cases, allowed // (samples_in_block * pose_chunk))
    blocks = math.ceil(samples / block)
    if chunk_samples is not None:
        if isinstance(chunk_samples, bool) or not isinstance(chunk_samples, int | np.integer) or chunk_samples < 1:
            raise RobotolError(f"chunk_samples must be a positive integer; got {chunk_samples!r}")
        per_task = math.ceil(int(chunk_samples) / block)
    elif pose_chunk < poses or case_group < cases:
        per_task = 1
    else:
        per_task = max(1, min(blocks, allowed // (block * cases * poses)))
        per_task = min(per_task, max(1, math.ceil(blocks / max(1, int(min_tasks)))))
    return TaskPlan(
        block=block,
        blocks_per_task=max(1, min(per_task, blocks)),
        case_group=case_group,
        pose_chunk=pose_chunk,
        samples=samples,
        cases=cases,
        poses=poses,
    )
