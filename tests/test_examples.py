"""Every study in examples/ validates and runs (Monte Carlo samples capped so the suite stays fast)."""

import functools
import tomllib
from pathlib import Path

import numpy as np
import pytest

from robotol.evaluate import second_moment
from robotol.report import findings
from robotol.study import StudyConfig, run_study, study_from_config
from robotol.study.iso9283 import run_iso9283

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
SAMPLES_CAP = 300


def _studies():
    return sorted(path for path in EXAMPLES.glob("*.toml"))


def test_required_examples_exist():
    names = {path.name for path in _studies()}
    assert {"paper_two_link.toml", "paper_rhino.toml", "puma560_workspace.toml", "planar3_inline.toml"} <= names
    for name in ("paper_two_link.toml", "paper_rhino.toml"):
        assert (EXAMPLES / name).is_symlink()
        assert not Path((EXAMPLES / name).readlink()).is_absolute()


@functools.cache
def _run_example(path):
    mapping = tomllib.loads(path.read_text(encoding="utf-8"))
    montecarlo = mapping.get("estimators", {}).get("montecarlo")
    if montecarlo is not None:
        montecarlo["samples"] = min(montecarlo.get("samples", 10_000), SAMPLES_CAP)
    if "optimize" in mapping:
        mapping.pop("optimize")  # robotol optimize runs that section; its own tests cover it
    config = StudyConfig.from_mapping(mapping)
    return run_study(study_from_config(config, base_directory=path.resolve().parent))


@pytest.mark.parametrize("path", _studies(), ids=lambda path: path.name)
def test_example_runs(path):
    result = _run_example(path)
    assert result.design.cases >= 8
    for estimate in result.estimates:
        assert np.all(np.isfinite(estimate.sn))
    for analysis in result.analyses:
        assert analysis.anova.rows[-1].source == "total"


def test_puma_example_is_a_workspace_study():
    config = StudyConfig.from_mapping(tomllib.loads((EXAMPLES / "puma560_workspace.toml").read_text(encoding="utf-8")))
    assert config.robot.builtin == "puma560"
    assert len(config.poses) >= 10
    kinds = {factor.parameter.rstrip("0123456789") for factor in config.factors}
    assert {"theta", "a", "d"} <= kinds
    assert config.design.inner.array.startswith("L") and config.design.inner.interactions


def test_planar3_findings_explain_the_distribution_offset():
    # Uniform deviations (E[d^2] = t^2/3) against the outer array's two levels (t^2): the S/N differ by
    # 10 log10(3) dB by construction, and the findings must say so rather than print a bare 4.7 dB difference.
    result = _run_example(EXAMPLES / "planar3_inline.toml")
    expected = 10 * np.log10(1 / second_moment("uniform", 1.0))
    assert f"{expected:.3f}" == "4.771"
    lines = [line for line in findings(result) if " S/N differ by at most " in line]
    assert len(lines) == 4  # montecarlo and analytic against taguchi, for position and orientation
    for line in lines:
        assert "of which 4.771 dB is expected because they measure different deviations" in line
        assert "uniform on +-t, E[d^2] = t^2/3; taguchi: the outer array's two levels -t, +t, E[d^2] = t^2" in line
        assert "S/N is 10 log10(3) = 4.771 dB higher); the remainder, at most " in line
    for response in result.responses:
        taguchi = result.estimate(response, "taguchi")
        analytic = result.estimate(response, "analytic")
        remainder = np.max(np.abs(analytic.sn - taguchi.sn - expected))
        assert remainder < 0.01  # nearly linear here: after the offset, first order and the outer array agree
        line = next(line for line in lines if line.startswith(f"{response.capitalize()}: analytic"))
        assert f"the remainder, at most {remainder:.3f} dB, is nonlinearity." in line


def _iso9283_studies():
    return [path for path in _studies() if "iso9283" in tomllib.loads(path.read_text(encoding="utf-8"))]


def test_iso9283_examples_cover_the_puma_and_the_ur5():
    robots = {tomllib.loads(path.read_text(encoding="utf-8"))["robot"]["builtin"] for path in _iso9283_studies()}
    assert {"puma560", "ur5"} <= robots


@pytest.mark.parametrize("path", _iso9283_studies(), ids=lambda path: path.name)
def test_iso9283_example_runs(path):
    mapping = tomllib.loads(path.read_text(encoding="utf-8"))
    mapping["iso9283"]["robots"] = min(mapping["iso9283"].get("robots", 1000), 128)
    config = StudyConfig.from_mapping(mapping)
    result = run_iso9283(study_from_config(config, base_directory=path.resolve().parent))
    assert result.pose_names == ("P1", "P2", "P3", "P4", "P5")
    assert np.all(result.units.ap > 0) and np.all(result.units.rp > 0)
    assert result.statistics.ap_within_all is not None and result.statistics.rp_within_all is not None


def test_puma_example_reports_its_yield():
    result = _run_example(EXAMPLES / "puma560_workspace.toml")
    spec = result.spec.response("position")
    assert spec.limit == 0.4 and spec.unit == "mm" and len(spec.poses) == len(result.poses.names)
    assert all(0.0 <= case.yield_low <= case.yield_fraction <= case.yield_high <= 1.0 for case in spec.cases)
    assert any("% of robots within 0.4 mm at every pose" in line for line in findings(result))


def test_workspace_map_example_maps_a_sobol_pose_set():
    result = _run_example(EXAMPLES / "workspace_map.toml")
    assert result.robot_name == "puma560"
    pose_set = result.workspace.pose_sets[0]
    assert (pose_set.method, pose_set.generated, len(pose_set.names)) == ("sobol", 256, 256)
    view = result.workspace.response("position")
    assert 0.0 < view.share_poses < 1.0 and len(view.regions) == 9
    # The arm is least accurate with the forearm in line with the upper arm (elbow near -90 deg).
    assert view.regions[view.worst_region].label.endswith("joint 3 -135..-45 deg")
