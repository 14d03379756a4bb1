"""results.json: the codec of a study's results (:class:`~robotol.study.result.StudyResult` and every type in it).

One encoder and one decoder for every result type. A type's dict form is, by default, its dataclass fields by
name, each encoded the same way (nested results, tuples as lists, arrays as nested lists, numbers under the one
policy of :mod:`robotol.strict_json`: NaN -> ``null``, +-inf -> ``"inf"``/``"-inf"``); it is read back guided by
the field's type hints (``np.ndarray`` fields become read-only float arrays, ``X | None`` may be ``null``, a
missing field takes its default so files of older versions still load). A type whose file form differs from its
fields registers its own pair with :func:`register_codec` (the study configuration: its TOML mapping; the spec
result: keyed by response, quantiles by level).

Adding a field to a result type is therefore one line in the class: give it a default (``None`` for an optional
part) so that older files load, and make its type a dataclass of such values (its hints resolvable at run time), or
register its codec here. A field typed as a union of several classes (``A | B``) cannot be told apart from its
data: register a codec for the class that holds it, or give the union one class.

Public names: ``RESULT_FORMAT``, ``to_dict(value)``, ``from_dict(kind, data)``, ``register_codec(kind, to_dict,
from_dict)``, ``result_to_json_data(result)``, ``result_from_json_data(data)``, ``result_json_text(result)``,
``save_results(result, path)``, ``load_results(path)``.
"""

from __future__ import annotations

import dataclasses
import enum
import json
import os
import types
import typing
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from robotol.analysis.anova import AnovaResult
from robotol.analysis.response import ResponseTable
from robotol.atomic import write_text_atomic
from robotol.errors import RobotolError, StudyFileError
from robotol.evaluate.montecarlo import BLOCK_SAMPLES
from robotol.strict_json import json_float, json_floats, json_key, json_text, json_value
from robotol.study.config.schema import StudyConfig
from robotol.study.result import StudyResult
from robotol.study.spec_result import PoseYield, SpecCase, SpecResponse, SpecResult

RESULT_FORMAT = "robotol-study-result/1"

_CODECS: dict[type, tuple[Callable[[Any], Any], Callable[[Any], Any]]] = {}


def register_codec(kind: type, to_dict: Callable[[Any], Any], from_dict: Callable[[Any], Any]) -> None:
    """Give ``kind`` its own file form: ``to_dict(value)`` returns JSON data, ``from_dict(data)`` the value."""
    _CODECS[kind] = (to_dict, from_dict)


def to_dict(value: Any) -> Any:
    """``value`` (a result, or any part of one) as strict-JSON data; see the module docstring for the form."""
    codec = _CODECS.get(type(value))
    if codec is not None:
        return json_value(codec[0](value))
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return {field.name: to_dict(getattr(value, field.name)) for field in dataclasses.fields(value)}
    if isinstance(value, list | tuple):
        return [to_dict(item) for item in value]
    if isinstance(value, Mapping):
        return {json_key(key): to_dict(item) for key, item in value.items()}
    return json_value(value)


def _array(value: Any) -> np.ndarray:
    array = np.array(value)
    if array.dtype == object or array.dtype.kind not in "biuf":
        array = np.array(json_floats(value), dtype=float)
    array.setflags(write=False)
    return array


def from_dict(kind: Any, data: Any) -> Any:
    """The value of type ``kind`` (a class or a type hint) that :func:`to_dict` wrote as ``data``."""
    origin = typing.get_origin(kind)
    if origin in (typing.Union, types.UnionType):
        members = [member for member in typing.get_args(kind) if member is not type(None)]
        if data is None:
            if type(None) in typing.get_args(kind):
                return None
            return from_dict(members[0], data)
        return from_dict(members[0], data) if len(members) == 1 else data
    codec = _CODECS.get(kind) if isinstance(kind, type) else None
    if codec is not None:
        return codec[1](data)
    if isinstance(kind, type) and dataclasses.is_dataclass(kind):
        hints = _field_hints(kind)
        fields = {field.name for field in dataclasses.fields(kind) if field.init}
        return kind(**{name: from_dict(hints[name], data[name]) for name in fields if name in data})
    if isinstance(kind, type) and issubclass(kind, enum.Enum):
        return kind(data)
    if kind is np.ndarray:
        return _array(data)
    if kind is float:
        return json_float(data)
    if kind is int and isinstance(data, str):
        return data
    if origin in (dict, Mapping) or kind is dict:
        arguments = typing.get_args(kind)
        value_kind = arguments[1] if len(arguments) == 2 else Any
        return {key: from_dict(value_kind, item) for key, item in data.items()}
    if origin in (tuple, Sequence, list) or kind is tuple:
        arguments = typing.get_args(kind)
        item_kind = arguments[0] if arguments else Any
        return tuple(from_dict(item_kind, item) for item in data)
    return data


def _field_hints(kind: type) -> dict[str, Any]:
    """The resolved type hints of a dataclass's fields (with the names result.py imports only for type checking)."""
    if kind is StudyResult:
        from robotol.optimize.run import OptimizationResult

        return typing.get_type_hints(kind, localns={"OptimizationResult": OptimizationResult})
    return typing.get_type_hints(kind)


def _spec_response_to_dict(spec: SpecResponse) -> dict[str, Any]:
    keys = spec.quantile_keys()

    def quantiles(values: tuple[float, ...], maximum: float) -> dict[str, Any]:
        return {**{key: float(value) for key, value in zip(keys, values, strict=True)}, "max": float(maximum)}

    cases = []
    for case in spec.cases:
        per_pose = {
            pose.pose: {
                "yield": float(pose.yield_fraction),
                "yield_low": float(pose.yield_low),
                "yield_high": float(pose.yield_high),
                "analytic_yield": float(pose.analytic_yield),
                "quantiles": quantiles(pose.quantiles, pose.maximum),
                "capability": float(pose.capability),
            }
            for pose in case.per_pose
        }
        cases.append(
            {
                "case": case.case,
                "yield": float(case.yield_fraction),
                "yield_low": float(case.yield_low),
                "yield_high": float(case.yield_high),
                "samples": case.samples,
                "ppm_out": float(case.ppm_out),
                "per_pose": per_pose,
                "quantiles": quantiles(case.quantiles, case.maximum),
                "worst_pose_quantiles": quantiles(case.worst_pose_quantiles, case.worst_pose_maximum),
                "capability": float(case.capability),
                "analytic_worst_pose_yield": float(case.analytic_worst_pose_yield),
                "histogram": {
                    "counts": list(case.histogram),
                    "below": case.histogram_below,
                    "above": case.histogram_above,
                },
            }
        )
    return {
        "limit": spec.limit,
        "unit": spec.unit,
        "poses": list(spec.poses),
        "confidence": spec.confidence,
        "quantile_method": spec.quantile_method,
        "quantile_resolution": spec.quantile_resolution,
        "capability_definition": spec.capability_definition,
        "histogram_edges": list(spec.histogram_edges),
        "cases": cases,
    }


def _yield_interval(entry: dict[str, Any]) -> dict[str, float]:
    return {key: json_float(entry[name]) for key, name in _YIELD_KEYS.items()}


_YIELD_KEYS = {"yield_fraction": "yield", "yield_low": "yield_low", "yield_high": "yield_high"}


def _spec_response_from_dict(response: str, data: dict[str, Any]) -> SpecResponse:
    levels = tuple(float(key) for key in data["cases"][0]["quantiles"] if key != "max") if data["cases"] else ()
    keys = tuple(f"{level:g}" for level in levels)

    def quantiles(entry: dict[str, Any]) -> tuple[tuple[float, ...], float]:
        return tuple(json_float(entry[key]) for key in keys), json_float(entry["max"])

    cases = []
    for case in data["cases"]:
        per_pose = []
        for pose, entry in case["per_pose"].items():
            values, maximum = quantiles(entry["quantiles"])
            per_pose.append(
                PoseYield(
                    pose=pose,
                    **_yield_interval(entry),
                    analytic_yield=json_float(entry["analytic_yield"]),
                    quantiles=values,
                    maximum=maximum,
                    capability=json_float(entry["capability"]),
                )
            )
        values, maximum = quantiles(case["quantiles"])
        worst, worst_maximum = quantiles(case["worst_pose_quantiles"])
        cases.append(
            SpecCase(
                case=int(case["case"]),
                **_yield_interval(case),
                samples=int(case["samples"]),
                ppm_out=json_float(case["ppm_out"]),
                per_pose=tuple(per_pose),
                quantiles=values,
                maximum=maximum,
                worst_pose_quantiles=worst,
                worst_pose_maximum=worst_maximum,
                capability=json_float(case["capability"]),
                analytic_worst_pose_yield=json_float(case["analytic_worst_pose_yield"]),
                histogram=tuple(int(value) for value in case["histogram"]["counts"]),
                histogram_below=int(case["histogram"]["below"]),
                histogram_above=int(case["histogram"]["above"]),
            )
        )
    return SpecResponse(
        response=response,
        limit=float(data["limit"]),
        unit=str(data["unit"]),
        poses=tuple(data["poses"]),
        confidence=float(data["confidence"]),
        quantile_levels=levels,
        quantile_method=str(data["quantile_method"]),
        quantile_resolution=float(data["quantile_resolution"]),
        capability_definition=str(data["capability_definition"]),
        histogram_edges=tuple(float(value) for value in data["histogram_edges"]),
        cases=tuple(cases),
    )


def _spec_to_dict(spec: SpecResult) -> dict[str, Any]:
    """The results.json ``"spec"`` object, keyed by response."""
    return {item.response: _spec_response_to_dict(item) for item in spec.responses}


def _spec_from_dict(data: dict[str, Any]) -> SpecResult:
    return SpecResult(tuple(_spec_response_from_dict(name, entry) for name, entry in data.items()))


register_codec(StudyConfig, StudyConfig.to_mapping, StudyConfig.from_mapping)
register_codec(SpecResult, _spec_to_dict, _spec_from_dict)
# The column-oriented tables keep their row-per-entry layout in results.json.
register_codec(AnovaResult, AnovaResult.to_dict, AnovaResult.from_dict)
register_codec(ResponseTable, ResponseTable.to_dict, ResponseTable.from_dict)


def result_to_json_data(result: StudyResult) -> dict[str, Any]:
    """The result as strict-JSON data: NaN becomes ``null``, infinities the strings ``"inf"`` / ``"-inf"``."""
    data = to_dict(result)
    if result.optimization is None:
        # Results of studies without [optimize] keep the content they always had.
        del data["optimization"]
    summary = {
        "format": RESULT_FORMAT,
        "robotol_version": result.robotol_version,
        "seed": result.seed,
        # The random-number block: with the seed it fixes every Monte Carlo number, whatever the workers.
        "block_samples": None if result.seed is None else BLOCK_SAMPLES,
        "study_sha256": result.sha256,
        "evaluations": result.evaluation_counts(),
    }
    return {**summary, **data}


def result_from_json_data(data: dict[str, Any]) -> StudyResult:
    """Rebuild a :class:`StudyResult` from :func:`result_to_json_data` output."""
    if not isinstance(data, dict) or data.get("format") != RESULT_FORMAT:
        found = data.get("format") if isinstance(data, dict) else type(data).__name__
        raise StudyFileError(f"not a robotol study result (format {found!r}; expected {RESULT_FORMAT!r})")
    try:
        return from_dict(StudyResult, data)
    except (KeyError, TypeError, ValueError) as error:
        if isinstance(error, RobotolError):
            raise
        raise StudyFileError(f"malformed study result: {type(error).__name__}: {error}") from None


def result_json_text(result: StudyResult) -> str:
    """The text of a results file: :func:`result_to_json_data` as indented strict JSON, ending with a newline."""
    return json_text(result_to_json_data(result))


def save_results(result: StudyResult, path: str | os.PathLike[str]) -> Path:
    """Write ``result`` as strict JSON (atomically); :func:`load_results` reads it back."""
    return write_text_atomic(path, result_json_text(result))


def load_results(path: str | os.PathLike[str]) -> StudyResult:
    """Read a result written by :func:`save_results`."""
    try:
        text = Path(path).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as error:
        raise StudyFileError(f"{path}: cannot read the results file: {error}") from None
    try:
        data = json.loads(text)
    except json.JSONDecodeError as error:
        raise StudyFileError(f"{path}: malformed JSON at line {error.lineno}: {error.msg}") from None
    return result_from_json_data(data)
