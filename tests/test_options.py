"""Option vocabularies are defined once, in robotol.options, and every boundary takes them from there."""

from __future__ import annotations

import ast
import typing
from pathlib import Path

import pytest

import robotol.options as options
from robotol.errors import UnknownNameError

SOURCE = Path(options.__file__).resolve().parent
VOCABULARIES = {
    name: value
    for name, value in vars(options).items()
    if name.isupper() and isinstance(value, tuple) and len(value) >= 2 and all(isinstance(v, str) for v in value)
}


def _string_collections(tree: ast.AST):
    """Every tuple, list or set display and every ``Literal[...]`` made only of two or more string constants."""
    for node in ast.walk(tree):
        elements = None
        if isinstance(node, ast.Tuple | ast.List | ast.Set):
            elements = node.elts
        elif (
            isinstance(node, ast.Subscript) and getattr(node.value, "id", getattr(node.value, "attr", "")) == "Literal"
        ):
            elements = node.slice.elts if isinstance(node.slice, ast.Tuple) else [node.slice]
        if (
            elements
            and len(elements) >= 2
            and all(isinstance(item, ast.Constant) and isinstance(item.value, str) for item in elements)
        ):
            yield node.lineno, frozenset(item.value for item in elements)


def test_no_vocabulary_is_written_out_again_outside_the_options_module() -> None:
    wanted = {frozenset(values): name for name, values in VOCABULARIES.items()}
    copies = []
    for path in sorted(SOURCE.rglob("*.py")):
        if path.name == "options.py" and path.parent == SOURCE:
            continue
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for line, values in _string_collections(tree):
            if values in wanted:
                copies.append(f"{path.relative_to(SOURCE)}:{line} repeats options.{wanted[values]}")
    assert not copies, "\n".join(copies)


def test_every_value_tuple_is_the_values_of_its_literal() -> None:
    literals = {name: value for name, value in vars(options).items() if typing.get_origin(value) is typing.Literal}
    tuples = {typing.get_args(value): name for name, value in literals.items()}
    for name, values in VOCABULARIES.items():
        assert values in tuples, f"options.{name} is not get_args of a Literal of the module"


def test_checked_choice_lists_the_valid_choices() -> None:
    assert options.checked_choice("aggregate", "worst", options.POSE_AGGREGATES) == "worst"
    with pytest.raises(
        UnknownNameError, match=r"^unknown distribution 'gauss'; valid: normal, uniform, truncated-normal$"
    ):
        options.checked_choice("distribution", "gauss", options.DISTRIBUTIONS)
    with pytest.raises(UnknownNameError, match="valid: taguchi, montecarlo, analytic"):
        options.checked_choice("estimator", None, options.ESTIMATORS)  # type: ignore[arg-type]


def test_the_study_schema_and_the_python_api_take_the_same_vocabulary() -> None:
    from robotol.evaluate.distributions import check_distribution
    from robotol.study.config.optimize_section import OptimizeSection
    from robotol.study.config.schema import AnalysisSection, MonteCarloSection, ResponsesSection

    assert MonteCarloSection.model_fields["distribution"].annotation is options.Distribution
    assert ResponsesSection.model_fields["orientation_metric"].annotation is options.OrientationMetric
    assert ResponsesSection.model_fields["measure"].annotation is options.Measure
    assert AnalysisSection.model_fields["aggregate"].annotation is options.PoseAggregate
    assert AnalysisSection.model_fields["improvement"].annotation is options.ImprovementMeasure
    assert OptimizeSection.model_fields["aggregate"].annotation is options.TargetAggregate
    assert OptimizeSection.model_fields["method"].annotation is options.AllocationMethod
    with pytest.raises(UnknownNameError, match="valid: normal, uniform, truncated-normal"):
        check_distribution("gauss", 1.0)


def test_the_command_line_offers_the_same_choices() -> None:
    import argparse

    from robotol.cli._output import add_format_option

    parser = argparse.ArgumentParser()
    add_format_option(parser)
    (action,) = [action for action in parser._actions if action.dest == "format"]
    assert tuple(action.choices) == options.OUTPUT_FORMATS
