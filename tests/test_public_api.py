"""The curated public API: every name in ``robotol.__all__`` resolves, and importing robotol stays light."""

import subprocess
import sys

import pytest

import robotol


@pytest.mark.parametrize("name", robotol.__all__)
def test_every_public_name_resolves(name):
    assert getattr(robotol, name) is not None


def test_unknown_attribute_is_an_attribute_error():
    with pytest.raises(AttributeError, match="no attribute 'nonsense'"):
        robotol.nonsense


def test_import_has_no_heavy_side_effects():
    code = "import sys, robotol; print(any(m in sys.modules for m in ('scipy', 'matplotlib', 'pydantic')))"
    completed = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert completed.stdout.strip() == "False"


def test_one_name_per_concept():
    # No public name is another with a word added ("full_factorial" beside "full_factorial_design").
    names = [name for name in robotol.__all__ if not name.startswith("_")]
    for name in names:
        for other in names:
            if other != name:
                assert not other.startswith(name + "_") and not other.endswith("_" + name), (name, other)


def test_the_units_are_stated_once_in_the_package_docstring():
    text = " ".join(robotol.__doc__.split())
    assert "angles in radians and lengths in the robot's length unit" in text
    assert "degrees=True" in text


def test_python_functions_take_radians_unless_told_degrees():
    import numpy as np

    robot = robotol.load_robot("planar2")
    radians = robotol.joint_poses(robot, [[0.0, np.pi / 2]])
    degrees = robotol.joint_poses(robot, [[0.0, 90.0]], degrees=True)
    np.testing.assert_allclose(radians.position, degrees.position)
    assert robotol.tolerance_factor("theta1", [0.001, 0.002]).tolerances == (0.001, 0.002)
    np.testing.assert_allclose(
        robotol.tolerance_factor("theta1", [0.1, 0.2], degrees=True).tolerances, np.radians([0.1, 0.2])
    )
