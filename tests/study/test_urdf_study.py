"""Studies on URDF robots: the estimators agree, the UR5 URDF matches the UR5 DH table, redundant factors are
flagged, the allocation works on URDF factors, and bad URDF factors are located errors."""

from pathlib import Path

import numpy as np
import pytest

from robotol.design import tolerance_cases
from robotol.errors import StudyFileError
from robotol.evaluate import analytic_estimate, joint_poses, montecarlo_estimate
from robotol.kinematics import forward_kinematics, load_robot, load_urdf
from robotol.kinematics.robot import parameter_is_angle
from robotol.study import load_study
from robotol.study.optimization import optimize_study

DATA = Path(__file__).parents[1] / "data" / "urdf"
UR5 = DATA / "ur5_robot.urdf"
UR5_JOINTS = (
    "shoulder_pan_joint",
    "shoulder_lift_joint",
    "elbow_joint",
    "wrist_1_joint",
    "wrist_2_joint",
    "wrist_3_joint",
)
POSES_DEG = np.array([[0.0, -60.0, 90.0, -120.0, -90.0, 0.0], [60.0, -90.0, 60.0, -60.0, -90.0, 30.0]])


def _ur5():
    return load_urdf(UR5, base_link="base_link", tip_link="tool0")


def test_analytic_agrees_with_monte_carlo_on_urdf_placement_factors():
    robot = _ur5()
    poses = joint_poses(robot, np.radians(POSES_DEG))
    parameters = ["shoulder_lift_joint.offset_deg", "elbow_joint.z", "wrist_1_joint.roll_deg", "base.yaw_deg", "tool.x"]
    cases = tolerance_cases(
        parameters, [[0.02, 0.0005, 0.05, 0.01, 0.001], [0.05, 0.0002, 0.02, 0.03, 0.002]], degrees=True
    )
    analytic = analytic_estimate(robot, cases, poses)
    sampled = montecarlo_estimate(robot, cases, poses, samples=100_000, seed=3)
    assert np.all((sampled.sn_low - 0.02 < analytic.sn) & (analytic.sn < sampled.sn_high + 0.02))
    np.testing.assert_allclose(analytic.sn, sampled.sn, atol=0.1)


def test_ur5_urdf_and_dh_table_give_the_same_sn_for_joint_offsets():
    urdf, dh = _ur5(), load_robot("ur5")
    tolerances = [[0.01, 0.02, 0.03, 0.04, 0.05, 0.06], [0.05, 0.01, 0.02, 0.01, 0.03, 0.02]]
    urdf_cases = tolerance_cases([f"{joint}.offset_deg" for joint in UR5_JOINTS], tolerances, degrees=True)
    dh_cases = tolerance_cases([f"theta{joint + 1}" for joint in range(6)], tolerances, degrees=True)
    joints = np.radians(POSES_DEG)
    for estimate in (analytic_estimate, lambda *arguments: montecarlo_estimate(*arguments, samples=2000, seed=5)):
        from_urdf = estimate(urdf, urdf_cases, joint_poses(urdf, joints))
        from_dh = estimate(dh, dh_cases, joint_poses(dh, joints))
        np.testing.assert_allclose(from_urdf.sn, from_dh.sn, rtol=0, atol=1e-6)


def _config(tmp_path, factors, robot=None, extra=""):
    robot = robot or f'urdf = "{UR5}"\nbase_link = "base_link"\ntip_link = "tool0"\nlength_unit = "mm"'
    text = f"""schema_version = 1
[study]
name = "urdf"
[robot]
{robot}
[[poses]]
joints_deg = [0.0, -60.0, 90.0, -120.0, -90.0, 0.0]
[[poses]]
joints_deg = [60.0, -90.0, 60.0, -60.0, -90.0, 30.0]
[[poses]]
joints_deg = [-45.0, -30.0, 100.0, -160.0, -90.0, 0.0]
{factors}
[design.inner]
array = "full-factorial"
[estimators.analytic]
{extra}"""
    path = tmp_path / "study.toml"
    path.write_text(text)
    return path


def _factor(parameter, values):
    key = "tolerances_deg" if parameter_is_angle(parameter) else "tolerances"
    return f'[[factors]]\nparameter = "{parameter}"\n{key} = {values}\n'


def test_redundant_and_no_effect_factors_are_flagged(tmp_path):
    factors = (
        _factor("elbow_joint.offset_deg", [0.01, 0.02])
        + _factor("elbow_joint.pitch_deg", [0.01, 0.02])
        + _factor("tool.roll_deg", [0.01, 0.02])
        + _factor("wrist_1_joint.y", [0.1, 0.2])
    )
    resolved = load_study(_config(tmp_path, factors))
    assert resolved.robot.length_unit == "mm"
    found = resolved.identifiability
    assert found.no_effect == ("tool.roll_deg",)
    assert found.redundant == (("elbow_joint.offset_deg", "elbow_joint.pitch_deg"),)


def test_allocation_on_urdf_factors_calls_a_no_effect_factor_no_effect(tmp_path):
    costs = ""
    factors = ""
    for parameter, values, bounds in (
        ("shoulder_lift_joint.offset_deg", [0.01, 0.02], [0.002, 0.1]),
        ("elbow_joint.z", [0.05, 0.1], [0.01, 0.5]),
        ("tool.roll_deg", [0.01, 0.02], [0.002, 0.1]),
    ):
        factors += _factor(parameter, values)
        costs += f'[optimize.costs."{parameter}"]\nmodel = "reciprocal"\na = 1.0\nb = 0.1\nbounds = {bounds}\n'
    extra = '[optimize]\nresponse = "position"\ntarget = { max_rms_error = 0.3, unit = "mm" }\n' + costs
    result = optimize_study(str(_config(tmp_path, factors, extra=extra)))
    allocation = result.allocation
    assert allocation.feasible
    assert allocation.no_effect == ("tool.roll_deg",) and "tool.roll_deg" not in allocation.widenable
    assert allocation.rms_error <= 0.3 * (1 + 1e-6)


@pytest.mark.parametrize(
    ("factors", "robot", "message"),
    [
        (
            _factor("theta2", [0.01, 0.02]),
            None,
            "robot 'ur5' is a URDF chain: its parameters are named after its joints",
        ),
        (_factor("knee_joint.x", [0.1, 0.2]), None, "is not one of robot 'ur5'"),
        (_factor("base.offset_deg", [0.1, 0.2]), None, "unknown kinematic parameter 'base.offset_deg'"),
        (_factor("theta2", [0.01, 0.02]), 'builtin = "ur5"\ntip_link = "tool0"', "applies to a URDF robot"),
        (_factor("elbow_joint.x", [0.1, 0.2]), 'builtin = "ur5"', "a DH robot has theta<i>"),
    ],
)
def test_bad_urdf_factors_are_located_errors(tmp_path, factors, robot, message):
    with pytest.raises(StudyFileError, match=message) as caught:
        load_study(_config(tmp_path, factors, robot=robot))
    assert "\n" not in str(caught.value)


def test_base_and_tool_factors_on_a_dh_robot(tmp_path):
    factors = _factor("theta2", [0.01, 0.02]) + _factor("base.z", [0.1, 0.2]) + _factor("tool.yaw_deg", [0.01, 0.02])
    resolved = load_study(_config(tmp_path, factors, robot='builtin = "ur5"'))
    assert [factor.parameter for factor in resolved.factors] == ["theta2", "base.z", "tool.yaw_deg"]
    assert resolved.identifiability.no_effect == ("tool.yaw_deg",)


def test_study_tool_and_length_unit_apply_to_the_urdf_chain(tmp_path):
    robot = (
        f'urdf = "{UR5}"\nbase_link = "base_link"\ntip_link = "tool0"\nlength_unit = "mm"\n'
        "tool = { xyz = [0.0, 0.0, 120.0], rpy_deg = [90.0, 0.0, 0.0] }"
    )
    resolved = load_study(_config(tmp_path, _factor("elbow_joint.z", [0.05, 0.1]), robot=robot))
    plain = load_urdf(UR5, base_link="base_link", tip_link="tool0", length_unit="mm")
    joints = np.radians(POSES_DEG)
    with_tool = forward_kinematics(resolved.robot, joints)
    flange = forward_kinematics(plain, joints)
    # 120 mm along the flange's z axis; the tool turned 90 deg about that axis (phi of Rz(phi) Ry(Gamma) Rx(psi)).
    np.testing.assert_allclose(with_tool.position, flange.position + 120.0 * flange.rotation[..., :, 2], atol=1e-9)
    np.testing.assert_allclose(with_tool.rotation[..., :, 0], flange.rotation[..., :, 1], atol=1e-12)


def test_a_builtin_robot_takes_no_urdf_keys(tmp_path):
    with pytest.raises(StudyFileError, match=r"robot\.length_unit: applies to a URDF robot"):
        load_study(_config(tmp_path, _factor("theta2", [0.01, 0.02]), robot='builtin = "ur5"\nlength_unit = "mm"'))
