"""What each entry point imports: the heavy libraries load when a command needs them, not with the package.

Checked in a fresh interpreter (``sys.modules`` after the import), so the test process's own imports do not count.
"""

import json
import subprocess
import sys

import pytest

# scipy.stats, scipy.optimize and matplotlib each take 0.35-0.5 s to import.
HEAVY = ("scipy.stats", "scipy.optimize", "matplotlib")


def _loaded(code: str, modules: tuple[str, ...]) -> list[str]:
    """The ``modules`` (or their submodules) imported by running ``code`` in a new interpreter."""
    prefixes = tuple(f"{module}." for module in modules)
    script = (
        f"{code}\nimport json, sys\n"
        f"print(json.dumps(sorted(m for m in sys.modules if m in {modules!r} or m.startswith({prefixes!r}))))"
    )
    completed = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, check=True)
    return json.loads(completed.stdout.splitlines()[-1])


@pytest.mark.parametrize(
    "code",
    [
        "import robotol",
        "import robotol.cli",
        # What `robotol --help` and an unknown subcommand do: every subcommand's parser.
        "import robotol.cli; robotol.cli.build_parser()",
    ],
)
def test_the_package_and_the_command_line_parser_import_no_heavy_library(code):
    assert _loaded(code, HEAVY) == []


def test_help_and_a_missing_study_file_need_neither_numpy_nor_pydantic(tmp_path):
    missing = str(tmp_path / "missing.toml")
    code = (
        "import robotol.cli\n"
        "robotol.cli.build_parser()\n"
        f"assert robotol.cli.main(['validate', {missing!r}]) == 2\n"
        f"assert robotol.cli.main(['run', {missing!r}, '--out', {str(tmp_path / 'out')!r}]) == 2\n"
    )
    assert _loaded(code, ("numpy", "pydantic", *HEAVY)) == []


def test_the_pipeline_and_the_paper_reproduction_import_neither_scipy_stats_nor_scipy_optimize():
    # The F distribution comes from scipy.special; least squares and minimize are imported by the functions that
    # call them (inverse kinematics of Cartesian targets, the allocation), matplotlib by the first figure.
    code = "import robotol.analysis, robotol.study.pipeline, robotol.report, robotol.paper.reproduce"
    assert _loaded(code, HEAVY) == []


def test_the_names_resolved_on_first_use_are_the_documented_ones():
    import robotol.paper
    import robotol.report
    import robotol.study

    for package in (robotol.study, robotol.report, robotol.paper):
        for name in package.__all__:
            assert getattr(package, name) is not None, f"{package.__name__}.{name}"


def test_the_starter_text_needs_neither_the_report_machinery_nor_the_study_stage():
    # What `robotol init` imports: the starter text and the robot it describes, not the document model, the
    # figures or the study result (about a second of imports).
    code = "import robotol.cli.init; from robotol.report import starter_study; starter_study('planar2')"
    assert _loaded(code, ("robotol.study", "robotol.report.document", "robotol.report.figures", *HEAVY)) == []
