"""docs/code-map.md stays true: a section per subpackage (and a mention of each nested package), every module it
names exists where it says, and every section allows exactly the imports the layering test allows."""

import re
from pathlib import Path

import pytest

from test_layering import BASE_MODULES, STAGES

ROOT = Path(__file__).resolve().parents[1]
SOURCE = ROOT / "src" / "robotol"
MAP = ROOT / "docs" / "code-map.md"
BASE = "Base modules"


def _sections(text: str) -> dict[str, str]:
    """Section body by heading: ``## `name/` `` gives ``name``, ``## Base modules`` gives ``BASE``."""
    sections: dict[str, str] = {}
    for block in re.split(r"^## ", text, flags=re.MULTILINE)[1:]:
        heading, _, body = block.partition("\n")
        match = re.fullmatch(r"`(\w+)/`", heading.strip())
        sections[match.group(1) if match else heading.strip()] = body
    return sections


def _modules_named(body: str) -> set[str]:
    return set(re.findall(r"`([\w/]+\.py)`", body))


def _allowed_imports(body: str) -> tuple[bool, set[str]]:
    """(whether the base modules are allowed, the stages named) in the section's ``**May import:**`` paragraph."""
    match = re.search(r"\*\*May import:\*\*(.*?)(?:\n\n|\Z)", body, flags=re.DOTALL)
    assert match, "no **May import:** paragraph"
    return "base modules" in match.group(1), set(re.findall(r"`(\w+)`", match.group(1)))


def _subpackages() -> list[str]:
    return sorted(path.parent.name for path in SOURCE.glob("*/__init__.py"))


SECTIONS = _sections(MAP.read_text(encoding="utf-8"))


def test_the_map_is_linked_from_the_readme():
    assert "(docs/code-map.md)" in (ROOT / "README.md").read_text(encoding="utf-8")


def test_every_subpackage_has_a_section_and_every_section_a_subpackage():
    assert set(_subpackages()) == set(SECTIONS) - {BASE}
    # The stages of the layering test are the subpackages (none is missing from either).
    assert set(STAGES) == set(_subpackages())


@pytest.mark.parametrize("package", _subpackages())
def test_nested_packages_are_described_in_their_parent(package):
    nested = sorted(path.parent.relative_to(SOURCE / package) for path in (SOURCE / package).rglob("*/__init__.py"))
    for path in nested:
        assert f"`{path.as_posix()}/`" in SECTIONS[package], f"{package}/{path}/ is not in docs/code-map.md"


@pytest.mark.parametrize("package", _subpackages())
def test_every_module_named_exists(package):
    files = {path.relative_to(SOURCE / package).as_posix() for path in (SOURCE / package).rglob("*.py")}
    for name in _modules_named(SECTIONS[package]):
        # A bare name may sit in a nested package (the map groups modules by what they do, not by folder).
        found = name in files if "/" in name else any(file.rpartition("/")[2] == name for file in files)
        assert found, f"docs/code-map.md names {package}/{name}, which does not exist"


def test_every_base_module_named_exists_and_every_base_module_is_named():
    named = _modules_named(SECTIONS[BASE])
    for name in named:
        assert (SOURCE / name).is_file(), f"docs/code-map.md names the base module {name}, which does not exist"
    assert {path.name for path in SOURCE.glob("*.py")} <= named
    assert {f"{name}.py" for name in BASE_MODULES} <= named


@pytest.mark.parametrize("package", _subpackages())
def test_each_section_allows_the_imports_the_layering_test_allows(package):
    base, stages = _allowed_imports(SECTIONS[package])
    assert base and stages == set(STAGES[: STAGES.index(package)])


def test_the_base_modules_may_import_only_one_another():
    base, stages = _allowed_imports(SECTIONS[BASE])
    assert base and not stages


def test_the_checks_catch_a_wrong_map():
    text = "## `kinematics/`\nNames `nowhere.py`.\n\n**May import:** base modules, `design`.\n"
    sections = _sections(text)
    assert _modules_named(sections["kinematics"]) == {"nowhere.py"}
    assert _allowed_imports(sections["kinematics"]) == (True, {"design"})
