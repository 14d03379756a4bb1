"""Values that validate must refuse because no run could mean anything with them: bounds on tolerances and robot
lengths, the order of the tolerance levels, pooling every term, and inline-robot errors that name the origin once."""

from pathlib import Path

import pytest

from robotol.errors import StudyFileError
from robotol.study import load_study, study_from_text
from robotol.study.resolve import resolve_study
from study_samples import TWO_FACTOR_STUDY

BASE = TWO_FACTOR_STUDY

INLINE = """\
schema_version = 1
[study]
name = "inline"
[robot.inline]
name = "arm"
convention = "standard"
length_unit = "m"
[[robot.inline.links]]
joint = "revolute"
d = 0.0
a = {a}
alpha_deg = 0.0
[[robot.inline.links]]
joint = "revolute"
d = 0.0
a = 1.0
alpha_deg = 0.0
{extra}
[[poses]]
joints_deg = [0.0, 30.0]
[[factors]]
parameter = "theta1"
tolerances_deg = [0.1, 0.2]
[estimators.taguchi]
"""


def _resolve(text: str, tmp_path: Path):
    return resolve_study(study_from_text(text, origin="case.toml", base_directory=tmp_path))


def _error(text: str, tmp_path: Path) -> str:
    with pytest.raises(StudyFileError) as raised:
        _resolve(text, tmp_path)
    message = str(raised.value)
    assert "\n" not in message
    return message


@pytest.mark.parametrize(
    ("old", "new", "fragments"),
    [
        (
            "tolerances = [0.015, 0.03]",
            "tolerances = [0.015, 1e308]",
            ["case.toml:11: factors[1].tolerances[2]: got 1e+308", "smaller than the reach bound", "18 cm"],
        ),
        ("tolerances = [0.015, 0.03]", "tolerances = [0.015, 18.0]", ["factors[1].tolerances[2]: got 18.0"]),
        (
            "tolerances_deg = [0.15, 0.3]",
            "tolerances_deg = [0.15, 1e6]",
            ["case.toml:14: factors[2].tolerances_deg[2]: got 1000000.0; an angle tolerance is at most 180 deg"],
        ),
        ("tolerances_deg = [0.15, 0.3]", "tolerances_deg = [0.15, 180.5]", ["at most 180 deg"]),
        (
            "tolerances_deg = [0.15, 0.3]",
            "tolerances_deg = [0.3, 0.15]",
            ["factors[2].tolerances_deg: got [0.3, 0.15]; tolerances must be listed tightest first"],
        ),
        ("tolerances = [0.015, 0.03]", "tolerances = [0.01, 0.03, 0.02]", ["tightest first"]),
        # Equal values are reported as such, not as a wrong order.
        ("tolerances = [0.015, 0.03]", "tolerances = [0.03, 0.015, 0.03]", ["must differ"]),
    ],
)
def test_tolerance_bounds_and_order(tmp_path, old, new, fragments):
    assert old in BASE
    message = _error(BASE.replace(old, new, 1), tmp_path)
    for fragment in fragments:
        assert fragment in message, message


def test_tolerances_at_the_bounds_are_accepted(tmp_path):
    text = BASE.replace("tolerances = [0.015, 0.03]", "tolerances = [0.015, 17.9]").replace(
        "tolerances_deg = [0.15, 0.3]", "tolerances_deg = [0.15, 180.0]"
    )
    resolved = _resolve(text, tmp_path)
    assert resolved.factors[0].user_tolerances[-1] == 17.9
    assert resolved.factors[1].user_tolerances[-1] == 180.0


def test_three_levels_tightest_first_are_accepted(tmp_path):
    resolved = _resolve(BASE.replace("[0.015, 0.03]", "[0.01, 0.02, 0.03]"), tmp_path)
    assert resolved.factors[0].levels == 3
    # The reference case "loosest" is then every factor at its last, loosest tolerance.
    assert resolved.inner.tolerances[resolved.reference_case].tolist() == pytest.approx(
        [0.03, 0.3 * 3.141592653589793 / 180]
    )


@pytest.mark.parametrize("table", ["[analysis]", "[analysis.position]"])
def test_pooling_every_term_fails_at_validation(tmp_path, table):
    text = BASE + f'{table}\npool = ["a1", "theta1"]\n'
    message = _error(text, tmp_path)
    key = "analysis.pool" if table == "[analysis]" else "analysis.position.pool"
    line = text.splitlines().index('pool = ["a1", "theta1"]') + 1
    assert f"case.toml:{line}: {key}:" in message
    assert 'got ["a1", "theta1"]; every term would be pooled' in message


def test_pooling_some_terms_still_validates(tmp_path):
    assert _resolve(BASE + '[analysis]\npool = ["a1"]\n', tmp_path).analysis_plans[0].settings.pool == ("a1",)


@pytest.mark.parametrize(
    ("a", "extra", "fragment"),
    [
        ("1e308", "", "case.toml:11: robot.inline.links[1].a: got 1e+308; a robot length is at most 1e+100"),
        ("-2e100", "", "robot.inline.links[1].a: got -2e+100"),
    ],
)
def test_inline_robot_lengths_are_bounded(tmp_path, a, extra, fragment):
    message = _error(INLINE.format(a=a, extra=extra), tmp_path)
    assert fragment in message, message


def test_inline_robot_at_the_length_bound_validates(tmp_path):
    resolved = _resolve(INLINE.format(a="1e100", extra=""), tmp_path)
    assert resolved.robot.dh[0, 2] == 1e100


def test_inline_robot_error_names_file_and_key_once(tmp_path):
    text = INLINE.format(a="1.0", extra="").replace("a = 1.0\nalpha_deg", "a = 1.0\nfoo = 1\nalpha_deg", 1)
    message = _error(text, tmp_path)
    assert message.startswith("case.toml:12: robot.inline.links[1].foo: unknown key"), message
    assert message.count("case.toml") == 1 and message.count("robot.inline") == 1


def test_robot_file_lengths_are_bounded(tmp_path):
    (tmp_path / "arm.toml").write_text(
        'name = "far"\nconvention = "standard"\nlength_unit = "m"\n'
        '[[links]]\njoint = "revolute"\nd = 5e200\na = 1.0\nalpha_deg = 0.0\n',
        encoding="utf-8",
    )
    text = BASE.replace('builtin = "planar2"', 'file = "arm.toml"').replace("[0.0, 0.0]", "[0.0]")
    text = text.replace('[[factors]]\nparameter = "theta1"\ntolerances_deg = [0.15, 0.3]\n', "")
    message = _error(text, tmp_path)
    assert "robot.file: " in message, message
    assert "arm.toml:6: links[1].d: got 5e+200; a robot length is at most 1e+100" in message, message


@pytest.mark.parametrize("name", ["rhino.toml", "two_link.toml"])
def test_the_papers_studies_still_validate(name):
    # The Rhino pose has theta4 = -228.676 deg, inside the built-in Rhino's +-360 deg limits.
    path = Path(__file__).resolve().parents[2] / "src" / "robotol" / "paper" / "studies" / name
    resolved = load_study(path)
    assert resolved.inner.cases in (16, 32)
