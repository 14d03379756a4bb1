"""The [iso9283] section: validation (one-line errors at the key), checks against the robot, and a small run."""

import math
import re
from pathlib import Path

import numpy as np
import pytest

from robotol.errors import StudyFileError
from robotol.report.iso9283_report import iso9283_json_data, iso9283_sentence
from robotol.study import load_study, study_from_text
from robotol.study.config.iso9283_section import limit_in_robot_unit
from robotol.study.iso9283 import run_iso9283

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
PUMA = EXAMPLES / "puma560_iso9283.toml"


def _text(**replacements):
    text = PUMA.read_text(encoding="utf-8").replace("robots = 2000", "robots = 64")
    for old, new in replacements.items():
        assert old in text, old
        text = text.replace(old, new)
    return text


def _study(text, tmp_path):
    return study_from_text(text, origin="study.toml", base_directory=tmp_path)


@pytest.mark.parametrize(
    ("old", "new", "message"),
    [
        ("ap = 0.5", "ap = -0.5", "iso9283.limits.ap"),
        ("ap = 0.5", "ap = 0.0", "iso9283.limits.ap"),
        ("ap = 0.5", "ap = nan", "iso9283.limits.ap"),
        ('unit = "mm"\nap', 'unit = "furlong"\nap', "iso9283.limits.unit"),
        ("ap = 0.5\nrp = 0.05", "", "give ap, rp or both"),
        ("edge = 0.15", "edge = 0.0", "iso9283.cube.edge"),
        ("edge = 0.15", "edge = -0.1", "iso9283.cube.edge"),
        ("edge = 0.15", "edge = inf", "iso9283.cube.edge"),
        ("edge = 0.15\n", "", "both centre and edge"),
        ("edge = 0.15", "edge = 0.15\nbox_low = [0, 0, 0]\nbox_high = [1, 1, 1]", "either centre and edge"),
        ("cycles = 30", "cycles = 1", "iso9283.cycles"),
        ("cycles = 30", "cycles = 0", "iso9283.cycles"),
        ("cycles = 30", "cycles = 1001", "iso9283.cycles"),
        ("robots = 64", "robots = 1000001", "iso9283.robots"),
        ("cycles = 30", "cycles = 30.5", "iso9283.cycles"),
        ("robots = 64", "robots = 0", "iso9283.robots"),
        ("sigma_deg = 0.001", "sigma_deg = 0.001\nstep_deg = 0.001", "exactly one of"),
        ("sigma_deg = 0.001", "sigma_deg = -0.001", "sigma_deg"),
        ("joints = [1, 2, 3]", "joints = [1, 1, 3]", "lists a joint twice"),
        ("seed = 1", "seed = 1\nquantiles = [0.5, 1.0]", "quantiles"),
        ("seed = 1", "seed = 1\ncolour = 3", "colour"),
    ],
)
def test_bad_section_is_a_one_line_error_at_its_key(tmp_path, old, new, message):
    with pytest.raises(StudyFileError, match=re.escape(message)) as raised:
        _study(_text(**{old: new}), tmp_path)
    assert "\n" not in str(raised.value)
    assert str(raised.value).startswith("study.toml")


def test_box_must_be_ordered(tmp_path):
    text = _text(**{"centre = [0.5, 0.0, 0.2]\nedge = 0.15": "box_low = [0.0, 0.0, 0.0]\nbox_high = [1.0, 0.0, 1.0]"})
    with pytest.raises(StudyFileError, match=r"box_low \[0.0, 0.0, 0.0\] must be below box_high .* on every axis"):
        _study(text, tmp_path)


@pytest.mark.parametrize(
    ("old", "new", "message"),
    [
        ("joints = [4, 5, 6]", "joints = [4, 5, 7]", "has joints 1..6; got joint 7"),
        ("joints = [4, 5, 6]", "joints = [3, 4, 5]", "joint 3 already has noise in iso9283.noise[1]"),
        ("step_deg = 0.003", "step = 0.003", "joint 4 is revolute: its noise takes one of sigma_deg"),
        ("levels = [2, 2, 2, 2]", "levels = [2, 2, 2]", "give one level per factor (4); got 3"),
        ("levels = [2, 2, 2, 2]", "levels = [2, 3, 2, 2]", "factor 'theta3' has levels 1..2; got 3"),
    ],
)
def test_section_is_checked_against_robot_and_factors_at_validation(tmp_path, old, new, message):
    with pytest.raises(StudyFileError, match=re.escape(message)) as raised:
        load_study(_study(_text(**{old: new}), tmp_path))
    assert "\n" not in str(raised.value) and "iso9283." in str(raised.value)


def test_a_study_without_the_section_is_refused(tmp_path):
    text = _text()
    text = text[: text.index("[iso9283]")]
    with pytest.raises(StudyFileError, match=r"no \[iso9283\] section"):
        run_iso9283(_study(text, tmp_path))


def test_unreachable_cube_is_an_error_at_the_cube(tmp_path):
    text = _text(**{"centre = [0.5, 0.0, 0.2]": "centre = [3.0, 0.0, 0.2]"})
    with pytest.raises(StudyFileError, match="none of the five poses is reachable") as raised:
        run_iso9283(_study(text, tmp_path))
    assert "iso9283.cube" in str(raised.value)


def test_partly_reachable_cube_reports_the_unreachable_poses(tmp_path):
    text = _text(**{"edge = 0.15": "edge = 0.6"})
    result = run_iso9283(_study(text, tmp_path))
    assert 0 < len(result.pose_names) < 5
    assert len(result.plan.cube.unreachable) == 5 - len(result.pose_names)
    assert result.units.ap.shape == (64, len(result.pose_names))


def test_small_run_uses_the_sections_settings(tmp_path):
    result = run_iso9283(_study(_text(), tmp_path))
    plan = result.plan
    assert result.pose_names == ("P1", "P2", "P3", "P4", "P5") and result.units.cycles == 30
    assert plan.distribution == "normal" and plan.k == 3.0 and plan.levels == (2, 2, 2, 2)
    np.testing.assert_allclose(plan.tolerances, [math.radians(0.035), math.radians(0.035), 3.5e-4, 3.5e-4])
    assert plan.ap_limit == pytest.approx(5e-4) and plan.rp_limit == pytest.approx(5e-5)
    np.testing.assert_allclose(plan.noise.values[:3], math.radians(0.001))
    assert plan.noise.kinds == ("normal",) * 3 + ("quantisation",) * 3
    again = run_iso9283(_study(_text(), tmp_path))
    np.testing.assert_array_equal(result.units.ap, again.units.ap)
    assert result.statistics.ap_within_all == np.mean(np.all(result.units.ap <= plan.ap_limit, axis=1))


def test_limits_convert_to_the_robots_unit():
    assert limit_in_robot_unit(0.5, "mm", "m") == pytest.approx(5e-4)
    assert limit_in_robot_unit(1.0, "in", "mm") == pytest.approx(25.4)
    assert limit_in_robot_unit(0.5, None, "m") == 0.5
    assert limit_in_robot_unit(None, "mm", "m") is None


def test_without_limits_the_sentence_gives_the_means(tmp_path):
    text = _text()
    text = text[: text.index("[iso9283.limits]")]
    result = run_iso9283(_study(text, tmp_path))
    assert result.statistics.ap_within_all is None and result.statistics.both_within_all is None
    sentence = iso9283_sentence(result)
    assert sentence.startswith("with these tolerances the mean AP is at most")
    assert sentence.endswith(" m over the poses (no datasheet limits given)")
    data = iso9283_json_data(result)
    assert data["limits"] == {"ap": None, "rp": None} and data["length_unit"] == "m"
