"""The scipy generator keyword: ``rng`` where the installed scipy has it, else the oldest supported one's name."""

import numpy as np
import pytest
from scipy.stats import qmc

from robotol.compat import generator_keyword
from robotol.design.pose_sets import sample_points


def test_the_keyword_of_each_signature():
    def new(*, rng=None): ...
    def sobol_indices_1_11(*, func, n, random_state=None): ...
    def sobol_1_11(d, *, scramble=True, seed=None): ...
    def none(d): ...

    assert generator_keyword(new) == "rng"
    assert generator_keyword(sobol_indices_1_11) == "random_state"
    assert generator_keyword(sobol_1_11) == "seed"
    with pytest.raises(TypeError, match="no random generator keyword"):
        generator_keyword(none)


def test_pose_samples_with_the_oldest_scipy_signature_give_the_same_points(monkeypatch):
    current = sample_points([0.0, -1.0], [1.0, 1.0], 16, method="sobol", seed=3)
    real = qmc.Sobol

    class Sobol1_11:
        # scipy 1.11's signature: the generator is `seed`; an `rng` keyword is a TypeError.
        def __new__(cls, d, *, scramble=True, seed=None):
            return real(d, scramble=scramble, **{generator_keyword(real): seed})

    monkeypatch.setattr(qmc, "Sobol", Sobol1_11)
    np.testing.assert_array_equal(sample_points([0.0, -1.0], [1.0, 1.0], 16, method="sobol", seed=3), current)
