"""Robot TOML files: the built-in robots, the schema's validation, inline tables."""

import math
import re
import tomllib

import numpy as np
import pytest

from robotol.errors import RobotFileError, UnknownNameError
from robotol.kinematics import builtin_robot_names, load_robot, robot_from_mapping

MINIMAL = """
name = "mini"
convention = "standard"
length_unit = "mm"

[[links]]
joint = "revolute"
d = 1.0
a = 2.0
alpha_deg = 90
"""


def test_builtin_names_include_the_required_robots():
    names = builtin_robot_names()
    assert {"planar2", "rhino", "puma560"} <= set(names)
    assert list(names) == sorted(names)


@pytest.mark.parametrize("name", builtin_robot_names())
def test_every_builtin_robot_loads_with_a_source(name):
    robot = load_robot(name)
    assert robot.name == name
    assert robot.source.strip()
    assert robot.description.strip()
    assert robot.n_joints >= 2


def test_rhino_table_matches_paper_notes():
    robot = load_robot("rhino")
    assert robot.length_unit == "in"
    assert robot.convention == "standard"
    np.testing.assert_array_equal(robot.dh[:, 1], [9.75, 0, 0, 0, 7.125])
    np.testing.assert_array_equal(robot.dh[:, 2], [0, 9, 9, 9.375, 0])
    np.testing.assert_allclose(np.degrees(robot.dh[:, 3]), [-90, 0, 0, -90, 0])


def test_planar2_is_the_paper_arm_in_cm():
    robot = load_robot("planar2")
    assert robot.length_unit == "cm"
    np.testing.assert_array_equal(robot.dh[:, 2], [10.0, 8.0])


def test_puma560_is_the_toolbox_table():
    robot = load_robot("puma560")
    assert robot.length_unit == "m"
    np.testing.assert_array_equal(robot.dh[:, 1], [0.67183, 0, 0.15005, 0.4318, 0, 0])
    np.testing.assert_array_equal(robot.dh[:, 2], [0, 0.4318, 0.0203, 0, 0, 0])
    np.testing.assert_allclose(np.degrees(robot.dh[:, 3]), [90, 0, -90, 90, -90, 0])


def test_unknown_robot_lists_the_builtin_names():
    with pytest.raises(UnknownNameError) as caught:
        load_robot("r2d2")
    message = str(caught.value)
    assert "'r2d2'" in message
    for name in builtin_robot_names():
        assert name in message


def test_toml_path_loads_with_units_converted(tmp_path):
    path = tmp_path / "mini.toml"
    path.write_text(MINIMAL + "limits_deg = [-90, 45]\n[base]\nxyz = [0, 0, 5]\nrpy_deg = [90, 0, 0]\n")
    robot = load_robot(path)
    assert robot.name == "mini"
    assert robot.length_unit == "mm"
    assert robot.dh[0].tolist() == [0.0, 1.0, 2.0, math.pi / 2]
    np.testing.assert_allclose(robot.joint_limits, [[-math.pi / 2, math.pi / 4]])
    np.testing.assert_allclose(robot.base[:3, 3], [0, 0, 5])
    np.testing.assert_allclose(robot.base[:3, :3], [[0, -1, 0], [1, 0, 0], [0, 0, 1]], atol=1e-15)
    assert load_robot(str(path)).name == "mini"


def test_missing_file_is_a_robot_file_error(tmp_path):
    with pytest.raises(RobotFileError, match="cannot read robot file"):
        load_robot(tmp_path / "absent.toml")


def test_invalid_toml_names_the_file(tmp_path):
    path = tmp_path / "broken.toml"
    path.write_text("name = \n")
    with pytest.raises(RobotFileError) as caught:
        load_robot(path)
    assert str(caught.value).startswith(f"{path}: invalid TOML")
    assert "\n" not in str(caught.value)


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (lambda t: t.replace('convention = "standard"', 'convention = "dh"'), "convention: 'dh' is not one of"),
        (lambda t: t.replace('length_unit = "mm"', 'length_unit = "parsec"'), "length_unit: 'parsec' is not one"),
        (lambda t: t.replace("a = 2.0", 'a = "two"'), "links[1].a: expected a number, got 'two'"),
        (lambda t: t.replace("d = 1.0\n", ""), "links[1].d: is required"),
        (lambda t: t.replace('joint = "revolute"', 'joint = "ball"'), "links[1].joint: 'ball' is not one of"),
        (lambda t: t + "colour = 1\n", "links[1].colour: unknown key; valid keys are"),
        (lambda t: "weight = 3\n" + t, "weight: unknown key"),
        (lambda t: t + "limits_deg = [10, -10]\n", "links[1].limits_deg: lower limit 10.0 exceeds upper limit -10.0"),
        (lambda t: t + "limits_deg = [10]\n", "links[1].limits_deg: expected a list of 2 numbers"),
        (lambda t: t.replace('"revolute"', '"prismatic"'), "links[1].limits: is required for a prismatic joint"),
        (lambda t: t.split("[[links]]")[0], "links: expected a non-empty array"),
        (lambda t: t.replace('name = "mini"', ""), "name: is required"),
        (lambda t: t + "[tool]\nxyz = [1, 2]\n", "tool.xyz: expected a list of 3 numbers"),
    ],
)
def test_schema_errors_name_the_file_and_key(tmp_path, edit, message):
    path = tmp_path / "bad.toml"
    path.write_text(edit(MINIMAL))
    with pytest.raises(RobotFileError) as caught:
        load_robot(path)
    text = str(caught.value)
    assert re.match(rf"{re.escape(str(path))}(:\d+)?: ", text), text
    assert message in text
    assert "\n" not in text


def test_prismatic_limits_are_in_the_length_unit():
    table = tomllib.loads(MINIMAL.replace('"revolute"', '"prismatic"') + "limits = [0.5, 3.0]\n")
    robot = robot_from_mapping(table, origin="inline")
    assert robot.joint_types == ("prismatic",)
    assert robot.joint_limits.tolist() == [[0.5, 3.0]]


def test_inline_table_errors_name_the_origin():
    table = tomllib.loads(MINIMAL)
    table["links"][0]["alpha_deg"] = True
    with pytest.raises(RobotFileError, match=r"^study.toml: robot: links\[1\].alpha_deg: expected a number"):
        robot_from_mapping(table, origin="study.toml: robot")


TWO_LINKS = MINIMAL + '\n[[links]]\njoint = "revolute"\nd = 0.0\na = {a}\nalpha_deg = {alpha}\n'


@pytest.mark.parametrize(
    ("a", "alpha", "message"),
    [
        ("1e308", "0.0", ":15: links[2].a: got 1e+308; a robot length is at most 1e+100 in magnitude (mm)"),
        ("-2e100", "0.0", ":15: links[2].a: got -2e+100; a robot length is at most 1e+100 in magnitude (mm)"),
        ("1.0", "1e308", ":16: links[2].alpha_deg: got 1e+308; a fixed angle is at most 360 in magnitude (deg)"),
    ],
)
def test_magnitudes_are_bounded_as_in_study_files(tmp_path, a, alpha, message):
    path = tmp_path / "big.toml"
    path.write_text(TWO_LINKS.format(a=a, alpha=alpha), encoding="utf-8")
    with pytest.raises(RobotFileError) as caught:
        load_robot(path)
    assert str(caught.value) == f"{path}{message}"


def test_bounds_of_limits_and_transforms(tmp_path):
    for extra, message in [
        (
            "limits_deg = [-4000, 10]\n",
            "links[1].limits_deg[1]: got -4000; a joint limit is at most 3600 in magnitude (deg)",
        ),
        (
            "[base]\nxyz = [0, 0, 1e101]\n",
            "base.xyz[3]: got 1e+101; a robot length is at most 1e+100 in magnitude (mm)",
        ),
        (
            "[tool]\nrpy_deg = [0, 400, 0]\n",
            "tool.rpy_deg[2]: got 400; a fixed angle is at most 360 in magnitude (deg)",
        ),
    ]:
        path = tmp_path / "robot.toml"
        path.write_text(MINIMAL + extra, encoding="utf-8")
        with pytest.raises(RobotFileError, match=re.escape(message)):
            load_robot(path)


def test_a_byte_order_mark_is_accepted(tmp_path):
    path = tmp_path / "bom.toml"
    path.write_bytes(b"\xef\xbb\xbf" + MINIMAL.encode("utf-8"))
    assert load_robot(path).name == "mini"
