"""Imports flow one way through the stages (DESIGN.md): a stage may import an earlier one, never a later one."""

import ast
from pathlib import Path

import pytest

SOURCE = Path(__file__).resolve().parents[1] / "src" / "robotol"
STAGES = ["kinematics", "design", "evaluate", "analysis", "optimize", "study", "report", "paper", "cli"]
BASE_MODULES = {"errors", "_version", "atomic", "files", "locate", "toml_text", "options", "_lazy", "compat", "display"}
BASE_MODULES |= {"strict_json"}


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


def _python_files(directory: Path):
    return sorted(path for path in directory.rglob("*.py"))


def _module_references(path: Path) -> list[tuple[str, tuple[str, ...]]]:
    """(module, imported names) of every absolute import, and every ``"robotol...."`` string used as a value
    (the lazy name maps of ``robotol`` and ``robotol.study``); docstrings are prose and do not count."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    references = []
    docstrings = {
        id(node.body[0].value)
        for node in ast.walk(tree)
        if isinstance(node, ast.Module | ast.ClassDef | ast.FunctionDef | ast.AsyncFunctionDef)
        and node.body
        and isinstance(node.body[0], ast.Expr)
        and isinstance(node.body[0].value, ast.Constant)
    }
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            references += [(alias.name, ()) for alias in node.names]
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            references.append((node.module, tuple(alias.name for alias in node.names)))
        elif (
            isinstance(node, ast.Constant)
            and isinstance(node.value, str)
            and node.value.startswith("robotol.")
            and id(node) not in docstrings
        ):
            references.append((node.value, ()))
    return references


def test_nothing_outside_the_paper_and_the_cli_imports_the_paper():
    for path in _python_files(SOURCE):
        part = path.relative_to(SOURCE).parts[0]
        if part in {"paper", "cli"}:
            continue
        for module, _ in _module_references(path):
            assert module != "robotol.paper" and not module.startswith("robotol.paper."), f"{path} uses {module}"


def _public_names(package: str) -> set[str]:
    """The names a stage package (or ``robotol``) offers: its ``__all__``, else its ``import X as X`` re-exports."""
    init = SOURCE.joinpath(*package.split(".")[1:], "__init__.py")
    tree = ast.parse(init.read_text(encoding="utf-8"))
    for node in tree.body:
        if isinstance(node, ast.Assign) and any(getattr(target, "id", "") == "__all__" for target in node.targets):
            module = __import__(package, fromlist=["__all__"])
            return set(module.__all__)
    return {
        alias.asname
        for node in tree.body
        if isinstance(node, ast.ImportFrom)
        for alias in node.names
        if alias.asname == alias.name
    }


def test_the_paper_uses_only_the_public_api():
    # A client of the library: stage packages and robotol itself by their public names, the base modules, itself.
    allowed_base = {f"robotol.{name}" for name in BASE_MODULES}
    packages = {"robotol", *(f"robotol.{stage}" for stage in STAGES if stage not in {"paper", "cli"})}
    for path in _python_files(SOURCE / "paper"):
        for module, names in _module_references(path):
            if not module.startswith("robotol") or module.startswith("robotol.paper") or module in allowed_base:
                continue
            assert module in packages, f"{path} imports the internal module {module}"
            hidden = set(names) - _public_names(module)
            assert not hidden, f"{path} imports {sorted(hidden)} from {module}, which does not offer them"


def test_the_checks_catch_a_violation(tmp_path):
    # The reference finder sees imports inside functions and the lazy maps' strings, not docstrings.
    sample = tmp_path / "sample.py"
    sample.write_text(
        '"""Uses robotol.paper.report in prose."""\n'
        "def f():\n    from robotol.paper.table4 import as_published_sn\n"
        'NAMES = {"x": "robotol.paper"}\n',
        encoding="utf-8",
    )
    assert [module for module, _ in _module_references(sample)] == ["robotol.paper.table4", "robotol.paper"]
    assert "load_study" in _public_names("robotol.study") and "anova" in _public_names("robotol.analysis")
    assert "_level_means" not in _public_names("robotol.analysis")
