"""Every result a user gets back shows itself in a notebook: a short ``repr`` titled by its type, an HTML view with
its table, a ``to_frame()`` with plain column names and units in ``attrs["units"]``; and its arrays are read-only."""

import dataclasses
import re
import sys
from pathlib import Path

import numpy as np
import pytest

pandas = pytest.importorskip("pandas")

from robotol.design import full_factorial_design, noise_plan, tolerance_factor  # noqa: E402
from robotol.display import MAX_REPR_LINES, Displayed  # noqa: E402
from robotol.evaluate import analytic_estimate, joint_poses, montecarlo_estimate, taguchi_estimate  # noqa: E402
from robotol.kinematics import load_robot  # noqa: E402
from robotol.study import run_study, study_from_text  # noqa: E402
from robotol.study.iso9283 import run_iso9283  # noqa: E402
from robotol.study.optimization import optimize_study  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
# The study and yield-target samples of the stages' own tests, shared rather than copied.
sys.path[:0] = [str(ROOT / "tests" / "study"), str(ROOT / "tests" / "optimize")]
import test_workspace  # noqa: E402
import test_yield_target  # noqa: E402

from study_samples import SMALL_STUDY  # noqa: E402

SPEC = '[spec]\nposition = { max = 0.6, unit = "mm" }\n'
WORKSPACE = test_workspace.PLANAR + test_workspace.JOINT_GRID


def _study(text, tmp_path):
    return study_from_text(text, origin="study.toml", base_directory=tmp_path)


@pytest.fixture(scope="module")
def results(tmp_path_factory):
    """One instance of every displayed result type, by type name."""
    directory = tmp_path_factory.mktemp("display")
    found: dict[str, object] = {}

    def add(item):
        found.setdefault(type(item).__name__, item)

    study = run_study(_study(SMALL_STUDY + SPEC, directory))
    for item in (study, study.design, study.poses, study.factors[0], study.estimates[0], study.analyses[0]):
        add(item)
    analysis = study.analyses[0]
    for item in (analysis.improvement, analysis.prediction, study.identifiability, study.spec):
        add(item)
    add(study.spec.responses[0])
    workspace = run_study(_study(WORKSPACE, directory)).workspace
    for item in (workspace, workspace.responses[0], workspace.pose_sets[0]):
        add(item)
    puma = (ROOT / "examples" / "puma560_iso9283.toml").read_text(encoding="utf-8")
    iso = run_iso9283(_study(puma.replace("robots = 2000", "robots = 32"), directory))
    for item in (iso, iso.units, iso.statistics):
        add(item)
    text = (ROOT / "examples" / "two_link_optimize.toml").read_text(encoding="utf-8")
    text = text.replace("samples = 200000", "samples = 2000").replace("samples = 4096", "samples = 256")
    optimization = optimize_study(_study(text, directory))
    for item in (
        optimization,
        optimization.allocation,
        optimization.allocation.pareto,
        optimization.confirmation,
        optimization.sobol,
        optimization.ranking,
    ):
        add(item)
    robot = load_robot("planar2")
    poses = joint_poses(robot, [[0.0, 0.0], [0.5, 1.0]])
    inner = full_factorial_design([tolerance_factor("a1", [0.01, 0.02]), tolerance_factor("theta1", [0.1, 0.2])])
    noise = noise_plan(2, array="L4", columns=[0, 1])
    for item in (
        poses,
        inner,
        noise,
        taguchi_estimate(robot, inner, poses, noise=noise),
        analytic_estimate(robot, inner, poses),
    ):
        add(item)
    sampled = montecarlo_estimate(robot, inner, poses, samples=200, seed=1, limit=0.05)
    add(sampled)
    add(sampled.population)
    answer = test_yield_target._two_pose_result("worst-pose")
    add(answer.yield_allocation)
    add(answer.yield_confirmation)
    return found


TYPES = [
    "StudyResult", "DesignSummary", "PoseSummary", "FactorSummary", "SNEstimate", "StudyAnalysis", "Improvement",
    "Prediction", "Identifiability", "SpecResult", "SpecResponse", "WorkspaceSummary", "WorkspaceResponse",
    "PoseSetSummary", "Iso9283StudyResult", "Iso9283Units", "Iso9283Statistics", "OptimizationResult",
    "Allocation", "ParetoFront", "MonteCarloConfirmation", "SobolIndices", "RankAgreement", "NominalPoses",
    "InnerDesign", "NoisePlan", "TaguchiEstimate", "MonteCarloEstimate", "AnalyticEstimate",
    "PopulationStatistics", "YieldAllocation", "YieldConfirmation",
]  # fmt: skip


@pytest.mark.parametrize("name", TYPES)
def test_repr_is_short_and_titled(results, name):
    item = results[name]
    assert isinstance(item, Displayed)
    lines = repr(item).splitlines()
    assert 1 <= len(lines) <= MAX_REPR_LINES
    assert lines[0].startswith(name)
    assert "object at 0x" not in repr(item) and "array(" not in repr(item)


@pytest.mark.parametrize("name", TYPES)
def test_html_view_holds_the_frame(results, name):
    text = results[name]._repr_html_()
    assert text.startswith(f"<p><strong>{name}") and "<table" in text


@pytest.mark.parametrize("name", TYPES)
def test_frame_has_plain_columns_and_units_apart(results, name):
    frame = results[name].to_frame()
    assert isinstance(frame, pandas.DataFrame) and len(frame) > 0
    for column in frame.columns:
        # Plain names: no unit in brackets, no spaces around which a user would have to quote the name.
        assert isinstance(column, str) and not re.search(r"[()\[\]\s]", column), column
    assert set(frame.attrs["units"]) <= set(frame.columns)


def _arrays(item, path="result"):
    """Every (path, ndarray) held by a result, down through the results it holds."""
    for field in dataclasses.fields(item):
        value = getattr(item, field.name)
        values = value if isinstance(value, tuple) else (value,)
        for index, member in enumerate(values):
            where = f"{path}.{field.name}" + (f"[{index}]" if isinstance(value, tuple) else "")
            if isinstance(member, np.ndarray):
                yield where, member
            elif isinstance(member, Displayed) and dataclasses.is_dataclass(member):
                yield from _arrays(member, where)


# Results whose fields are numbers, strings and tuples only.
WITHOUT_ARRAYS = {"FactorSummary", "SpecResult", "SpecResponse", "Identifiability"}


@pytest.mark.parametrize("name", TYPES)
def test_arrays_are_read_only(results, name):
    arrays = [(where, array) for where, array in _arrays(results[name]) if array.size]
    assert bool(arrays) is (name not in WITHOUT_ARRAYS)
    for where, array in arrays:
        with pytest.raises(ValueError, match="read-only"):
            array.flat[0] = array.flat[0]
        assert not array.flags.writeable, where


def test_a_result_copies_a_callers_writable_array():
    from robotol.optimize.allocation import ParetoFront

    cost = np.array([1.0, 2.0])
    front = ParetoFront(cost=cost, sn_db=np.array([3.0, 4.0]), tolerances=np.ones((2, 1)))
    cost[0] = 9.0
    assert front.cost[0] == 1.0 and cost.flags.writeable


def test_study_repr_names_robot_design_poses_best_cases_and_what_next(results):
    text = repr(results["StudyResult"])
    first = text.splitlines()[0]
    assert "'small'" in first and "planar2 (cm)" in first and "L16(2^4)" in first and "2 poses" in first
    assert "position (taguchi S/N, mean over poses): best case 1" in text
    assert "orientation (taguchi S/N, mean over poses): best case" in text
    assert "position spec: best case" in text
    assert ".to_frame()" in text.splitlines()[-1]


@pytest.mark.parametrize("path", ["paper_two_link.toml", "paper_rhino.toml", "planar3_inline.toml"])
def test_repr_of_the_example_studies_is_under_twenty_lines(path):
    lines = repr(run_study(ROOT / "examples" / path)).splitlines()
    assert len(lines) < 20 and "... (" not in lines[-1]


def test_every_type_and_public_name_is_on_the_python_api_page():
    import robotol

    page = (ROOT / "docs" / "python-api.md").read_text(encoding="utf-8")
    for name in [*TYPES, *robotol.__all__]:
        assert f"`{name}" in page, name
