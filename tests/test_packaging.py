"""Packaging: the declared lower bounds are the versions CI tests, the oldest scipy's API works, licence, changelog."""

import importlib.metadata
import inspect
import os
import re
import tomllib
from pathlib import Path

import numpy as np
import pytest
from scipy import stats

import robotol
from robotol.analysis.sensitivity import sobol_indices
from robotol.evaluate.poses import joint_poses
from robotol.kinematics import load_robot

ROOT = Path(__file__).resolve().parents[1]
PROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
MINIMUM_VERSIONS = ROOT / ".ci" / "minimum-versions.txt"
LOWER_BOUND = re.compile(r"^([A-Za-z0-9_.-]+)>=([0-9][0-9.]*)$")


def _lower_bounds(requirements):
    bounds = {}
    for requirement in requirements:
        match = LOWER_BOUND.match(requirement)
        assert match, f"{requirement!r} is not of the form name>=version"
        bounds[match.group(1).lower()] = match.group(2)
    return bounds


def _pins():
    pins = {}
    for number, line in enumerate(MINIMUM_VERSIONS.read_text(encoding="utf-8").splitlines(), start=1):
        line = line.split("#", 1)[0].strip()
        if line:
            name, separator, version = line.partition("==")
            assert separator, f"{MINIMUM_VERSIONS.name}:{number}: {line!r} is not of the form name==version"
            pins[name.strip().lower()] = version.strip()
    return pins


def test_each_minimum_pin_is_the_declared_lower_bound():
    declared = _lower_bounds(PROJECT["project"]["dependencies"])
    declared |= _lower_bounds(PROJECT["project"]["optional-dependencies"]["pandas"])
    assert _pins() == declared


def test_the_test_extra_does_not_raise_the_pandas_bound():
    pandas = _lower_bounds(PROJECT["project"]["optional-dependencies"]["pandas"])["pandas"]
    test_extra = [r for r in PROJECT["project"]["optional-dependencies"]["test"] if r.lower().startswith("pandas")]
    assert test_extra == [f"pandas>={pandas}"]


@pytest.mark.skipif(
    "ROBOTOL_MINIMUM_VERSIONS" not in os.environ, reason="only in CI's lowest-versions run, which sets it"
)
def test_the_lowest_versions_run_has_exactly_the_pinned_versions():
    installed = {name: importlib.metadata.version(name) for name in _pins()}
    assert installed == _pins()


def _scipy_1_11_sobol_indices(real):
    # scipy 1.11's signature: the generator is `random_state`; an `rng` keyword is a TypeError.
    def sobol_indices_without_rng(*, func, n, dists=None, method="saltelli_2010", random_state=None):
        return real(func=func, n=n, dists=dists, method=method, random_state=random_state)

    return sobol_indices_without_rng


def test_sobol_indices_work_with_the_oldest_scipy_api_and_give_the_same_numbers(monkeypatch):
    robot = load_robot("planar2")
    poses = joint_poses(robot, [[30.0, 60.0], [-45.0, 90.0]], degrees=True)
    arguments = (robot, poses, ("theta1", "theta2", "a1"), np.array([0.002, 0.004, 0.01]))
    current = sobol_indices(*arguments, samples=128, seed=5)
    monkeypatch.setattr(stats, "sobol_indices", _scipy_1_11_sobol_indices(stats.sobol_indices))
    assert "rng" not in inspect.signature(stats.sobol_indices).parameters
    oldest = sobol_indices(*arguments, samples=128, seed=5)
    np.testing.assert_array_equal(oldest.total, current.total)
    np.testing.assert_array_equal(oldest.first_order, current.first_order)
    assert np.all(oldest.total[:, 0] > 0.0)


def test_licence_is_bsd_3_clause_of_the_robotol_authors():
    licence = (ROOT / "LICENSE").read_text(encoding="utf-8")
    assert licence.startswith("BSD 3-Clause License")
    assert re.search(r"^Copyright \(c\) \d{4}, the robotol authors$", licence, flags=re.MULTILINE)
    assert "Neither the name of the copyright holder" in licence
    assert PROJECT["project"]["license"] == "BSD-3-Clause"
    assert PROJECT["project"]["license-files"] == ["LICENSE"]
    # A licence expression and a licence classifier together are an error in setuptools.
    assert not [c for c in PROJECT["project"]["classifiers"] if c.startswith("License ::")]


def test_build_backend_can_write_a_licence_expression():
    # setuptools writes PEP 639's License-Expression from 77 on; an older one rejects `license = "..."`.
    (setuptools,) = [r for r in PROJECT["build-system"]["requires"] if r.startswith("setuptools")]
    version = tuple(int(part) for part in setuptools.partition(">=")[2].split("."))
    assert version >= (77, 0)


def test_python_classifiers_name_what_requires_python_allows():
    minimum = PROJECT["project"]["requires-python"].removeprefix(">=")
    versions = [c.rsplit(" :: ", 1)[1] for c in PROJECT["project"]["classifiers"] if re.fullmatch(r".*:: 3\.\d+", c)]
    assert versions and versions[0] == minimum


def test_changelog_has_an_unreleased_section_then_the_current_version():
    changelog = (ROOT / "CHANGELOG.md").read_text(encoding="utf-8")
    headings = re.findall(r"^## (.+)$", changelog, flags=re.MULTILINE)
    assert headings[0] == "Unreleased"
    assert re.fullmatch(rf"{re.escape(robotol.__version__)} \(\d{{4}}-\d{{2}}-\d{{2}}\)", headings[1])


def test_readme_states_the_minimum_versions_ci_tests():
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    section = readme.split("## Supported versions", 1)[1].split("\n## ", 1)[0]
    for name, version in _pins().items():
        assert f"{name} {version}" in section
    assert f"Python {PROJECT['project']['requires-python'].removeprefix('>=')}" in section


def test_the_package_is_marked_as_typed_and_ships_the_marker():
    assert (ROOT / "src" / "robotol" / "py.typed").is_file()
    assert "py.typed" in PROJECT["tool"]["setuptools"]["package-data"]["robotol"]
    assert PROJECT["tool"]["mypy"]["files"] == ["src"]


def test_mypy_checks_every_module_of_src():
    # No module is exempt from the type check: an override may only declare untyped third-party imports.
    for override in PROJECT["tool"]["mypy"].get("overrides", []):
        assert "ignore_errors" not in override, override["module"]
        modules = [override["module"]] if isinstance(override["module"], str) else override["module"]
        assert not any(module == "robotol" or module.startswith("robotol.") for module in modules), modules
