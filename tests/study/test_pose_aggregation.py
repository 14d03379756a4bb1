"""A multi-pose study's aggregates over poses are the numbers of robotol.evaluate.aggregate."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from robotol.evaluate.aggregate import aggregate_sn
from robotol.evaluate.sn import sn_from_mean_square
from robotol.options import POSE_AGGREGATES
from robotol.study.pipeline import run_study


def test_a_multi_pose_study_agrees_with_the_one_function(small_study: Path) -> None:
    result = run_study(small_study)
    assert result.poses.joints.shape[0] == 2
    for estimate in result.estimates:
        for name in POSE_AGGREGATES:
            expected = aggregate_sn(estimate.sn, estimate.mean_square, name)
            np.testing.assert_array_equal(estimate.aggregate(name), expected)
        np.testing.assert_array_equal(estimate.sn_worst, np.min(estimate.sn, axis=1))
        np.testing.assert_array_equal(estimate.sn_pooled, sn_from_mean_square(np.mean(estimate.mean_square, axis=1)))
    for analysis in result.analyses:
        estimate = result.estimate(analysis.response, analysis.estimator)
        np.testing.assert_array_equal(analysis.sn, aggregate_sn(estimate.sn, estimate.mean_square, analysis.aggregate))
