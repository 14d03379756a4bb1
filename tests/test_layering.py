"""Imports flow one way through the stages (DESIGN.md): a stage may import an earlier one, never a later one."""

import ast
from pathlib import Path

import pytest

SOURCE = Path(__file__).resolve().parents[1] / "src" / "robotol"
STAGES = ["kinematics", "design", "evaluate", "analysis", "optimize", "study", "paper", "report", "cli"]
BASE_MODULES = {"errors", "_version", "atomic", "files", "locate", "toml_text"}


def _imported_robotol_modules(path: Path) -> set[str]:
    tree = ast.parse(path.read_text(encoding="utf-8"))
    names = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names.add(node.module)
    return {name.split(".")[1] for name in names if name.startswith("robotol.") and name.count(".") >= 1}


def _stage_files():
    for stage in STAGES:
        directory = SOURCE / stage
        for path in sorted(directory.rglob("*.py")) if directory.is_dir() else []:
            yield stage, path
    for path in sorted(SOURCE.glob("*.py")):
        if path.stem in BASE_MODULES:
            yield "base", path


@pytest.mark.parametrize(("stage", "path"), list(_stage_files()), ids=lambda value: str(value))
def test_imports_go_one_way(stage, path):
    imported = _imported_robotol_modules(path)
    if stage == "base":
        assert imported <= BASE_MODULES, f"{path} imports {imported - BASE_MODULES}"
        return
    rank = STAGES.index(stage)
    for name in imported:
        if name in BASE_MODULES:
            continue
        assert name in STAGES, f"{path} imports unknown robotol module {name}"
        assert STAGES.index(name) <= rank, f"{path} ({stage}) imports the later stage {name}"


def test_every_stage_exists():
    for stage in STAGES:
        assert (SOURCE / stage).is_dir(), stage
