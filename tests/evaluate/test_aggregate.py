"""Aggregation over poses has one owner, robotol.evaluate.aggregate, and every caller goes through it."""

from __future__ import annotations

import numpy as np
import pytest

import robotol.evaluate.results
import robotol.optimize.model
import robotol.optimize.run
import robotol.study.result
import robotol.study.workspace
from robotol.errors import RobotolError, UnknownNameError
from robotol.evaluate.aggregate import aggregate_mean_square, aggregate_sn
from robotol.evaluate.sn import sn_from_mean_square
from robotol.optimize.model import MeanSquareModel

MEAN_SQUARE = np.array([[1.0, 100.0], [0.01, 0.1]])
SN = sn_from_mean_square(MEAN_SQUARE)


def test_closed_forms() -> None:
    np.testing.assert_allclose(aggregate_sn(SN, MEAN_SQUARE, "mean"), [-10.0, 15.0])
    np.testing.assert_allclose(aggregate_sn(SN, MEAN_SQUARE, "worst"), [-20.0, 10.0])
    np.testing.assert_allclose(aggregate_sn(SN, MEAN_SQUARE, "pooled"), -10 * np.log10([50.5, 0.055]))
    np.testing.assert_allclose(aggregate_mean_square(MEAN_SQUARE, "worst"), [100.0, 0.1])
    np.testing.assert_allclose(aggregate_mean_square(MEAN_SQUARE, "pooled"), [50.5, 0.055])
    # The worst pose is the same pose in either form.
    np.testing.assert_array_equal(
        aggregate_sn(SN, MEAN_SQUARE, "worst"), sn_from_mean_square(aggregate_mean_square(MEAN_SQUARE, "worst"))
    )


def test_an_unknown_aggregate_lists_the_choices() -> None:
    with pytest.raises(UnknownNameError, match=r"unknown aggregate 'median'; valid: mean, worst, pooled$"):
        aggregate_sn(SN, MEAN_SQUARE, "median")  # type: ignore[arg-type]
    with pytest.raises(UnknownNameError, match=r"unknown aggregate 'mean'; valid: worst, pooled$"):
        aggregate_mean_square(MEAN_SQUARE, "mean")  # type: ignore[arg-type]


def test_the_mean_and_the_worst_need_only_the_sn() -> None:
    np.testing.assert_array_equal(aggregate_sn(SN, None, "worst"), aggregate_sn(SN, MEAN_SQUARE, "worst"))
    np.testing.assert_array_equal(aggregate_sn(SN[0], None, "mean"), -10.0)
    with pytest.raises(RobotolError, match="pooled aggregate over poses needs the mean squares"):
        aggregate_sn(SN, None, "pooled")


def test_every_caller_holds_the_one_function() -> None:
    assert robotol.study.workspace.aggregate_sn is aggregate_sn
    assert robotol.evaluate.results.aggregate_sn is aggregate_sn
    assert robotol.study.result.aggregate_sn is aggregate_sn
    assert robotol.optimize.model.aggregate_mean_square is aggregate_mean_square
    assert robotol.optimize.run.aggregate_mean_square is aggregate_mean_square


def test_the_allocation_model_agrees_with_the_one_function() -> None:
    model = MeanSquareModel(("a", "b"), np.array([[1.0, 2.0], [3.0, 0.5], [0.2, 0.2]]), "position", "mm")
    tolerances = np.array([[0.1, 0.2], [0.3, 0.05]])
    for name in ("worst", "pooled"):
        np.testing.assert_array_equal(
            model.aggregate_mean_square(tolerances, name), aggregate_mean_square(model.mean_square(tolerances), name)
        )
