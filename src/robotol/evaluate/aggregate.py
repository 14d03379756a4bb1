"""Aggregation over poses: the one rule that turns per-pose S/N or mean squares into one value per case.

- ``"mean"``: the mean of the per-pose S/N (dB);
- ``"worst"``: the worst pose, i.e. the lowest S/N, equivalently the largest mean square;
- ``"pooled"``: the mean square averaged over the poses, and its S/N ``-10 log10`` of it (the RMS error over all
  the poses).

The poses are the last axis. Every stage that aggregates (the estimates, the study's analysis and tightening, the
workspace's regions and rankings, the allocation's mean-square model and its Monte Carlo confirmation) calls these
two functions.

Public names: ``aggregate_sn``, ``aggregate_mean_square``.
"""

from __future__ import annotations

import numpy as np

from robotol.errors import RobotolError
from robotol.evaluate.sn import sn_from_mean_square
from robotol.options import POSE_AGGREGATES, TARGET_AGGREGATES, PoseAggregate, TargetAggregate, checked_choice


def aggregate_mean_square(mean_square: np.ndarray, aggregate: TargetAggregate) -> np.ndarray:
    """Mean square (...) aggregated over the poses (the last axis) of ``mean_square`` (..., P).

    ``"worst"``: the largest over the poses; ``"pooled"``: their mean. (``"mean"`` of the S/N has no mean-square
    form: use :func:`aggregate_sn`.)
    """
    values = np.asarray(mean_square, dtype=float)
    if checked_choice("aggregate", aggregate, TARGET_AGGREGATES) == "worst":
        return np.max(values, axis=-1)
    return np.mean(values, axis=-1)


def aggregate_sn(sn: np.ndarray, mean_square: np.ndarray | None, aggregate: PoseAggregate) -> np.ndarray:
    """S/N (...) in dB aggregated over the poses (the last axis) of ``sn`` and ``mean_square`` (..., P).

    ``sn`` is ``-10 log10(mean_square)``; both are taken so that the mean of the S/N and the S/N of the pooled mean
    square come from the values the estimator reported. ``mean_square`` may be ``None`` for ``"mean"`` and
    ``"worst"``, which need only the S/N.
    """
    name = checked_choice("aggregate", aggregate, POSE_AGGREGATES)
    if name == "mean":
        return np.mean(np.asarray(sn, dtype=float), axis=-1)
    if name == "worst":
        return np.min(np.asarray(sn, dtype=float), axis=-1)
    if mean_square is None:
        raise RobotolError("the pooled aggregate over poses needs the mean squares, not only the S/N")
    return sn_from_mean_square(aggregate_mean_square(mean_square, "pooled"))
