"""The inner array's column placement in a study: the evidence that effects with no physical cause are no
longer called significant (Puma 560 example, the UR5 starter), given columns kept with warnings, and an ANOVA
whose error is exactly zero judged by Lenth's method instead of an infinite F."""

import math
import tomllib
from pathlib import Path

import numpy as np
import pytest

from robotol.analysis import ZERO_ERROR_WARNING
from robotol.kinematics.jacobian import parameter_jacobian
from robotol.report.starter import starter_study
from robotol.report.study_report import findings
from robotol.study import StudyConfig, load_study, run_study, study_from_config

ROOT = Path(__file__).resolve().parents[2]
PUMA = ROOT / "examples" / "puma560_workspace.toml"


def _study(mapping: dict, base: Path, samples: int = 200):
    montecarlo = mapping.get("estimators", {}).get("montecarlo")
    if montecarlo is not None:
        montecarlo["samples"] = samples
    return study_from_config(StudyConfig.from_mapping(mapping), base_directory=base)


def _puma(columns=None, interactions=None):
    mapping = tomllib.loads(PUMA.read_text(encoding="utf-8"))
    if columns is not None:
        mapping["design"]["inner"]["columns"] = columns
    if interactions is not None:
        mapping["design"]["inner"]["interactions"] = interactions
    return _study(mapping, PUMA.parent)


def _ur5(**inner):
    mapping = tomllib.loads(starter_study("ur5"))
    mapping["design"]["inner"].update(inner)
    return mapping


def _no_position_effect(resolved, parameter: str) -> bool:
    jacobian = parameter_jacobian(resolved.robot, np.asarray(resolved.poses.joints)).position
    column = resolved.robot.parameter_names().index(parameter)
    return bool(np.max(np.abs(jacobian[..., column])) < 1e-15)


@pytest.fixture(scope="module")
def puma():
    study = _puma()
    return load_study(study), run_study(study)


def test_puma_theta4_and_theta5_cannot_move_the_tool_point(puma):
    resolved, _ = puma
    assert _no_position_effect(resolved, "theta4") and _no_position_effect(resolved, "theta5")


def test_puma_placement_is_resolution_iv_and_theta4_theta5_are_not_significant(puma):
    resolved, result = puma
    design = result.design
    assert design.inner_placement == "exact" and design.inner_resolution == 4
    assert design.inner_duplicate_runs == 0
    assert all("x" in alias.effect for alias in design.inner_aliases)  # no main effect aliased with a 2fi
    significant = result.analysis("position").anova.significant()
    assert "theta4" not in significant and "theta5" not in significant
    assert {"theta1", "theta2"} <= set(significant)
    # The requested interactions are clear of the main effects and of each other.
    carriers = resolved.inner_placement.interaction_columns
    assert not set(sum(carriers, ())) & set(resolved.inner.columns) and len(set(sum(carriers, ()))) == 3
    # theta1 x theta2, the effect the former columns put on theta4's column, is fitted and significant.
    assert "theta1xtheta2" in significant


def test_puma_report_lists_the_aliases(puma, tmp_path):
    _, result = puma
    from robotol.report.study_report import study_document

    text = repr(study_document(result, figures=()))
    assert "resolution IV" in text and "theta1xtheta2 = theta3xa2, theta4xtheta5" in text


def test_given_columns_are_kept_and_their_aliasing_is_flagged():
    # The example's former columns and interactions: theta4 on 7 = 6 xor 1, the column of theta1 x theta2.
    study = _puma(columns=[6, 1, 2, 7, 8, 4, 9], interactions=[["theta2", "theta3"], ["theta2", "a2"]])
    result = run_study(study)
    assert result.design.inner_columns == (6, 1, 2, 7, 8, 4, 9)
    assert result.design.inner_placement == "given" and result.design.inner_resolution == 3
    lines = findings(result)
    assert any(
        "given design.inner.columns alias main effects" in line and "theta4 with theta1xtheta2" in line
        for line in lines
    )
    # On these columns theta4 reads as significant (it carries theta1 x theta2), and the finding says so.
    assert "theta4" in result.analysis("position").anova.significant()
    assert "theta4 is aliased with theta1xtheta2: its position effect may be that interaction's." in lines


def test_ur5_starter_does_not_call_theta6_significant():
    study = _study(_ur5(), ROOT)
    resolved = load_study(study)
    assert _no_position_effect(resolved, "theta6")
    result = run_study(study)
    assert result.design.inner_duplicate_runs == 0 and result.design.inner_resolution == 4
    assert "theta6" not in result.analysis("position").anova.significant()


def test_repeated_runs_give_zero_error_and_no_infinite_f():
    mapping = _ur5(columns=[1, 2, 3, 4, 5, 6, 7])
    mapping["factors"].append({"parameter": "a2", "tolerances": [0.00005, 0.0001], "unit": "m"})
    result = run_study(_study(mapping, ROOT))
    assert result.design.inner_duplicate_runs == 8
    variance = result.analysis("position").anova
    assert ZERO_ERROR_WARNING in variance.warnings
    assert all(math.isnan(row.f) and math.isnan(row.p) for row in variance.term_rows)
    assert variance.lenth is not None  # significance by Lenth's method, not by F = inf
    lines = findings(result)
    assert any("repeats 8 of its 16 cases" in line for line in lines)
    assert any("error is zero to rounding" in line for line in lines)
    aliased = {alias.effect for alias in result.design.inner_aliases}
    for term in variance.significant():
        if term in aliased:
            assert any(line.startswith(f"{term} is aliased with") for line in lines)


def test_named_array_larger_than_the_smallest_keeps_interactions_clear():
    # The smallest array for six factors and two interactions is L16; on a named L32 the interactions were refused
    # as aliased before (the interaction-aware assignment was used only on the smallest array).
    mapping = _ur5(array="L32", interactions=[["theta1", "theta2"], ["theta2", "theta3"]])
    resolved = load_study(_study(mapping, ROOT))
    placement = resolved.inner_placement
    assert resolved.inner.array.name == "L32(2^31)" and placement.method == "exact"
    assert placement.resolution is not None and placement.resolution >= 5 and placement.aliases == ()
