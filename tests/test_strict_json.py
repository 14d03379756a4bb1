"""One strict-JSON encoder and one number policy for every JSON robotol writes."""

from __future__ import annotations

import ast
import enum
import json
import math
from pathlib import Path

import numpy as np
import pytest

import robotol.strict_json as strict_json
from robotol.strict_json import json_float, json_floats, json_text, json_value

SOURCE = Path(strict_json.__file__).resolve().parent


class Colour(enum.Enum):
    RED = "red"


def test_the_number_policy() -> None:
    data = {"nan": math.nan, "inf": math.inf, "minus": -math.inf, "x": 0.1, "n": 3, "flag": True, "none": None}
    assert json_value(data) == {
        "nan": None,
        "inf": "inf",
        "minus": "-inf",
        "x": 0.1,
        "n": 3,
        "flag": True,
        "none": None,
    }
    assert json_float(None) != json_float(None)  # NaN
    assert json_float("inf") == math.inf and json_float("-inf") == -math.inf and json_float(2) == 2.0
    assert json_floats([[1, None], ["inf", 0.5]])[1] == [math.inf, 0.5]


def test_numpy_values_tuples_enums_and_keys() -> None:
    value = {1: np.array([[1.0, np.nan], [np.inf, 2.0]]), "s": np.float64(0.25), "i": np.int64(7), "b": np.bool_(1)}
    value["t"] = (Colour.RED, (1, 2))
    assert json_value(value) == {
        "1": [[1.0, None], ["inf", 2.0]],
        "s": 0.25,
        "i": 7,
        "b": True,
        "t": ["red", [1, 2]],
    }
    assert all(type(item) is float for item in json_value(np.array([1.5, 2.5])))
    assert json_value({True: 1, None: 2}) == json.loads(json.dumps({True: 1, None: 2}))


def test_full_precision_and_strictness() -> None:
    text = json_text({"third": 1 / 3, "values": [math.inf, math.nan]})
    assert text == '{\n  "third": 0.3333333333333333,\n  "values": [\n    "inf",\n    null\n  ]\n}\n'
    with pytest.raises(TypeError, match="object is not JSON data"):
        json_value(object())


def test_print_json_writes_infinities_as_results_json_does(capsys: pytest.CaptureFixture[str]) -> None:
    from robotol.cli._output import print_json

    print_json({"limit": math.inf, "f": math.nan, "low": -math.inf})
    assert json.loads(capsys.readouterr().out) == {"limit": "inf", "f": None, "low": "-inf"}


def test_the_paper_results_take_the_same_policy() -> None:
    from robotol.paper.results_json import _number

    assert (_number(math.inf), _number(math.nan), _number(np.float64(2.5))) == ("inf", None, 2.5)


def test_no_other_module_encodes_json_itself() -> None:
    """json.dumps (and its allow_nan) appear only in strict_json.py; the starter file quotes a TOML string with it."""
    found = []
    for path in sorted(SOURCE.rglob("*.py")):
        if path == Path(strict_json.__file__).resolve() or path.name == "starter.py":
            continue
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if (
                isinstance(node, ast.Attribute)
                and node.attr in ("dumps", "dump")
                and getattr(node.value, "id", "") == "json"
            ):
                found.append(f"{path.relative_to(SOURCE)}:{node.lineno}")
    assert not found, found
