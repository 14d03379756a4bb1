"""The paper's Table 4 as published: a recomputation that explains its (incorrect) values.

Table 4 ("orientation accuracy", Rhino) is not a correct S/N (docs/paper.md, the anomalies): doubling every
tolerance must lower a smaller-the-better S/N by 20 log10 2 = 6.02 dB, yet the printed column falls 16.99 dB,
monotonically with the case number. It is reproduced by

    S/N_k = -10 log10( sum over cases j <= k of mean_runs(e_j) ),   e in radians,

a running sum of the mean error (not of e^2), never reset between cases. The correct per-case S/N (mean of
e^2 per case, e in degrees) is what :func:`robotol.evaluate.taguchi_estimate` with ``response="orientation"``
returns; this module exists only to show where the printed numbers come from.

Public names
------------
``as_published_sn(mean_error_rad) -> ndarray (cases, ...)``: the formula above from per-case mean errors;
``table4_as_published(robot, cases, poses, noise=None) -> ndarray (cases, poses)``: the Taguchi column of
Table 4 recomputed that way (RPY error, outer-array runs).
"""

from __future__ import annotations

import numpy as np

from robotol.design import InnerDesign, NoisePlan, ToleranceCases
from robotol.evaluate import NominalPoses, taguchi_estimate


def as_published_sn(mean_error_rad: np.ndarray) -> np.ndarray:
    """``-10 log10(cumulative sum over cases of the mean error in radians)`` (the paper's Table 4 error).

    Parameters
    ----------
    mean_error_rad : ndarray (cases, ...)
        Per-case mean (over runs or samples) of the RPY orientation error, radians; cases in table order.
    """
    return -10.0 * np.log10(np.cumsum(np.asarray(mean_error_rad, dtype=float), axis=0))


def table4_as_published(
    robot, cases: InnerDesign | ToleranceCases, poses: NominalPoses, noise: NoisePlan | None = None
) -> np.ndarray:
    """The Taguchi column of Table 4 as the paper computed it, shape (cases, poses), dB.

    Runs the crossed experiment with the RPY orientation error and applies :func:`as_published_sn` to the
    per-case mean error converted to radians. Not an S/N: see the module docstring.
    """
    estimate = taguchi_estimate(robot, cases, poses, noise=noise, response="orientation", orientation_metric="rpy")
    return as_published_sn(np.radians(estimate.mean_error))
