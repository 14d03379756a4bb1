"""Shared small studies for the study tests (fast: a 16-case planar study with few Monte Carlo samples)."""

import pytest

from study_samples import SMALL_STUDY


@pytest.fixture
def small_study_text():
    return SMALL_STUDY


@pytest.fixture
def small_study(tmp_path):
    path = tmp_path / "small.toml"
    path.write_text(SMALL_STUDY, encoding="utf-8")
    return path
