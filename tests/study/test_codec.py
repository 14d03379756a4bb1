"""The study results codec: save_results/load_results round trip, the infinity policy, old files, new fields."""

from __future__ import annotations

import dataclasses
import enum
import json
import math
from pathlib import Path

import numpy as np
import pytest

from robotol.errors import StudyFileError
from robotol.study import load_results, run_study, save_results
from robotol.study.codec import from_dict, result_json_text, result_to_json_data, to_dict
from robotol.study.result import SNEstimate, StudyResult


@pytest.fixture(scope="module")
def small_result(tmp_path_factory: pytest.TempPathFactory) -> StudyResult:
    from study_samples import SMALL_STUDY

    path = tmp_path_factory.mktemp("codec") / "small.toml"
    path.write_text(SMALL_STUDY, encoding="utf-8")
    return run_study(path)


def _with_extremes(result: StudyResult) -> StudyResult:
    """The result with +inf, -inf and NaN in the first estimate's S/N (a zero error, an empty pose, no value)."""
    first = result.estimates[0]
    sn = np.array(first.sn)
    sn[0, 0], sn[1, 0], sn[2, 0] = math.inf, -math.inf, math.nan
    estimates = (dataclasses.replace(first, sn=sn), *result.estimates[1:])
    return dataclasses.replace(result, estimates=estimates)


def test_save_and_load_round_trip_to_the_same_bytes(small_result: StudyResult, tmp_path: Path) -> None:
    path = save_results(small_result, tmp_path / "results.json")
    loaded = load_results(path)
    assert result_json_text(loaded) == path.read_text(encoding="utf-8")
    assert loaded.config == small_result.config
    for before, after in zip(small_result.estimates, loaded.estimates, strict=True):
        np.testing.assert_array_equal(before.sn, after.sn)
        np.testing.assert_array_equal(before.mean_square, after.mean_square)
        assert not after.sn.flags.writeable
    for before, after in zip(small_result.analyses, loaded.analyses, strict=True):
        assert to_dict(after) == to_dict(before)
        np.testing.assert_array_equal(before.sn, after.sn)


def test_infinities_are_strings_and_nan_is_null(small_result: StudyResult, tmp_path: Path) -> None:
    result = _with_extremes(small_result)
    text = result_json_text(result)
    data = json.loads(text)
    assert data["estimates"][0]["sn"][0][0] == "inf"
    assert data["estimates"][0]["sn"][1][0] == "-inf"
    assert data["estimates"][0]["sn"][2][0] is None
    assert "Infinity" not in text and "NaN" not in text
    path = save_results(result, tmp_path / "results.json")
    loaded = load_results(path).estimates[0].sn
    assert loaded[0, 0] == math.inf and loaded[1, 0] == -math.inf and math.isnan(loaded[2, 0])
    np.testing.assert_array_equal(loaded[3:], np.asarray(small_result.estimates[0].sn)[3:])


def test_a_file_without_a_newer_optional_field_still_loads(small_result: StudyResult) -> None:
    data = result_to_json_data(small_result)
    del data["identifiability"], data["workspace"], data["spec"]
    loaded = from_dict(StudyResult, json.loads(json.dumps(data)))
    assert loaded.identifiability is None and loaded.workspace is None and loaded.spec is None


def test_not_a_results_file_is_one_line(tmp_path: Path) -> None:
    path = tmp_path / "results.json"
    path.write_text('{"format": "something else"}', encoding="utf-8")
    with pytest.raises(StudyFileError, match="not a robotol study result"):
        load_results(path)
    path.write_text("{", encoding="utf-8")
    with pytest.raises(StudyFileError, match="malformed JSON at line 1"):
        load_results(path)


class Grade(enum.Enum):
    FINE = "fine"
    COARSE = "coarse"


@dataclasses.dataclass(frozen=True)
class Part:
    name: str
    values: np.ndarray
    grade: Grade
    limits: dict[str, float]


@dataclasses.dataclass(frozen=True)
class Extended:
    estimate: SNEstimate
    parts: tuple[Part, ...]
    optional: Part | None = None


def test_a_new_result_type_round_trips_through_the_generic_codec(small_result: StudyResult) -> None:
    part = Part("a", np.array([1.0, math.inf, math.nan]), Grade.COARSE, {"x": math.inf, "y": 0.5})
    value = Extended(small_result.estimates[0], (part,), part)
    data = json.loads(json.dumps(to_dict(value), allow_nan=False))
    assert data["parts"][0] == {
        "name": "a",
        "values": [1.0, "inf", None],
        "grade": "coarse",
        "limits": data["parts"][0]["limits"],
    }
    back = from_dict(Extended, data)
    assert back.parts[0].grade is Grade.COARSE and back.optional is not None
    assert back.parts[0].limits == {"x": math.inf, "y": 0.5}
    np.testing.assert_array_equal(back.parts[0].values, part.values)
    np.testing.assert_array_equal(back.estimate.sn, small_result.estimates[0].sn)
    assert from_dict(Extended, {k: v for k, v in data.items() if k != "optional"}).optional is None
