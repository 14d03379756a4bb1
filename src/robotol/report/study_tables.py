"""The result of a study as named tables of raw (unrounded) values with units in the column headers.

These tables feed the report's CSV, Markdown and HTML (which alone round and format), and :func:`report_frames`
gives them as pandas frames. Every column states its unit; unit-free columns (counts, names, F, p) say so by having
none. (The tidy frame of a result, one row per response, estimator and case, is :meth:`StudyResult.to_frame`.)

Public names: ``Column``, ``ResultTable``, ``result_tables(result) -> tuple[ResultTable, ...]``,
``report_frames(result) -> dict[str, DataFrame]``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from robotol.analysis import percent_improvement
from robotol.analysis.direct_tightening import TightenedSet
from robotol.display import require_pandas
from robotol.errors import RobotolError
from robotol.study.result import StudyAnalysis, StudyResult

ColumnKind = str  # "text", "int", "bool", "db", "percent", "value", "statistic", "probability"


@dataclass(frozen=True)
class Column:
    """A column: ``name``, ``unit`` (``""`` if unit-free) and ``kind`` (how the report formats it)."""

    name: str
    unit: str = ""
    kind: ColumnKind = "value"

    @property
    def header(self) -> str:
        """``"name (unit)"``, or the name alone without a unit."""
        return f"{self.name} ({self.unit})" if self.unit else self.name


@dataclass(frozen=True)
class ResultTable:
    """A table: file-safe ``name``, human ``title``, ``columns``, ``rows`` (tuples of raw values), ``note``."""

    name: str
    title: str
    columns: tuple[Column, ...]
    rows: tuple[tuple[Any, ...], ...]
    note: str = ""


def _number(value: Any) -> Any:
    if isinstance(value, np.generic):
        return value.item()
    return value


def factors_table(result: StudyResult) -> ResultTable:
    """Each factor's parameter and candidate tolerances."""
    levels = max(len(factor.tolerances) for factor in result.factors)
    columns = (
        Column("factor", kind="text"),
        Column("parameter", kind="text"),
        Column("unit", kind="text"),
        *(Column(f"tolerance level {level + 1}", kind="value") for level in range(levels)),
    )
    rows = tuple(
        (
            factor.name,
            factor.parameter,
            factor.unit,
            *factor.tolerances,
            *([None] * (levels - len(factor.tolerances))),
        )
        for factor in result.factors
    )
    return ResultTable("factors", "Factors and their candidate tolerances", columns, rows)


def poses_table(result: StudyResult) -> ResultTable:
    """The nominal poses: joints (degrees / length unit), position (length unit), RPY (degrees)."""
    poses = result.poses
    joints = poses.joints.shape[1]
    unit = result.length_unit
    columns = (
        Column("pose", kind="text"),
        Column("given as", kind="text"),
        *(Column(f"joint {index + 1}", "deg or " + unit, "value") for index in range(joints)),
        Column("x", unit),
        Column("y", unit),
        Column("z", unit),
        Column("roll phi", "deg"),
        Column("pitch Gamma", "deg"),
        Column("yaw psi", "deg"),
    )
    rows = tuple(
        (
            name,
            source,
            *(_number(value) for value in poses.joints[index]),
            *(_number(value) for value in poses.position[index]),
            *(_number(value) for value in poses.rpy_deg[index]),
        )
        for index, (name, source) in enumerate(zip(poses.names, poses.sources, strict=True))
    )
    return ResultTable(
        "poses",
        "Nominal poses",
        columns,
        rows,
        note="Joint values are degrees for revolute joints and the robot's length unit for prismatic ones.",
    )


def cases_table(result: StudyResult) -> ResultTable:
    """One row per tolerance case: the tolerances and every estimator's S/N of every response."""
    aggregates = {response: result.analysis_settings(response).aggregate for response in result.responses}
    columns = [Column("case", kind="int")]
    columns += [Column(f"{factor.name} tolerance", factor.unit) for factor in result.factors]
    for estimate in result.estimates:
        columns.append(Column(f"{estimate.response} S/N {estimate.estimator}", "dB", "db"))
    specs = result.spec.responses if result.spec is not None else ()
    columns += [Column(f"{spec.response} yield", "%", "percent") for spec in specs]
    rows = []
    for case in range(result.design.cases):
        row: list[Any] = [case + 1]
        row += [_number(value) for value in result.design.tolerances[case]]
        row += [_number(estimate.aggregate(aggregates[estimate.response])[case]) for estimate in result.estimates]
        row += [100.0 * spec.cases[case].yield_fraction for spec in specs]
        rows.append(tuple(row))
    several = result.poses.joints.shape[0] > 1
    how = " and ".join(f"'{aggregate}' ({response})" for response, aggregate in aggregates.items())
    if len(set(aggregates.values())) == 1:
        how = f"'{next(iter(aggregates.values()))}'"
    note = f"S/N aggregated over the {result.poses.joints.shape[0]} poses by {how}." if several else ""
    for spec in specs:
        note += (" " if note else "") + (
            f"{spec.response.capitalize()} yield: Monte Carlo robots within {spec.limit:g} {spec.unit} at every "
            "spec pose at once."
        )
    return ResultTable("cases", "Tolerance cases and their S/N", tuple(columns), tuple(rows), note=note)


def spec_table(result: StudyResult, response: str) -> ResultTable:
    """One row per case: the yield against the response's ``[spec]`` limit, its interval, quantiles, capability."""
    spec = result.spec.response(response) if result.spec is not None else None
    if spec is None:
        raise RobotolError(f"the study has no {response} spec")
    level = f"{spec.confidence:.0%}"
    columns = [
        Column("case", kind="int"),
        Column("yield", "%", "percent"),
        Column(f"yield low ({level})", "%", "percent"),
        Column(f"yield high ({level})", "%", "percent"),
        Column("out of spec", "ppm"),
        Column("first-order yield at the worst pose", "%", "percent"),
    ]
    columns += [Column(f"worst-pose q{key}", spec.unit) for key in spec.quantile_keys()]
    columns += [Column("worst-pose max", spec.unit), Column("Cpu")]
    rows = []
    for case in spec.cases:
        rows.append(
            (
                case.case,
                100.0 * case.yield_fraction,
                100.0 * case.yield_low,
                100.0 * case.yield_high,
                case.ppm_out,
                100.0 * case.analytic_worst_pose_yield,
                *case.worst_pose_quantiles,
                case.worst_pose_maximum,
                case.capability,
            )
        )
    resolution = (
        "exact (the whole population)"
        if spec.quantile_method == "exact"
        else f"from a histogram, upper bounds within {100 * spec.quantile_resolution:.2f} %"
    )
    note = (
        f"{spec.cases[0].samples if spec.cases else 0} Monte Carlo robots per case, limit {spec.limit:g} {spec.unit} "
        f"at {'every pose' if len(spec.poses) == len(result.poses.names) else 'the poses ' + ', '.join(spec.poses)}; "
        f"yield = the fraction within it at all these poses at once, Clopper-Pearson {level} interval; the "
        "first-order yield is the lowest per-pose Gaussian value (an upper bound on the all-pose yield); worst-pose "
        f"quantiles of max over the spec poses of the error, {resolution}; {spec.capability_definition}."
    )
    title = f"{response.capitalize()} yield against {spec.limit:g} {spec.unit}"
    return ResultTable(f"spec_{response}", title, tuple(columns), tuple(rows), note=note)


def sn_per_pose_table(result: StudyResult) -> ResultTable:
    """Long form: the S/N of every response, estimator, case and pose, with the RMS error and any interval."""
    columns = (
        Column("response", kind="text"),
        Column("estimator", kind="text"),
        Column("case", kind="int"),
        Column("pose", kind="text"),
        Column("S/N", "dB", "db"),
        Column("S/N low", "dB", "db"),
        Column("S/N high", "dB", "db"),
        Column("RMS error", kind="value"),
        Column("RMS error unit", kind="text"),
    )
    rows = []
    for estimate in result.estimates:
        for case in range(estimate.sn.shape[0]):
            for pose, name in enumerate(result.poses.names):
                rows.append(
                    (
                        estimate.response,
                        estimate.estimator,
                        case + 1,
                        name,
                        _number(estimate.sn[case, pose]),
                        None if estimate.sn_low is None else _number(estimate.sn_low[case, pose]),
                        None if estimate.sn_high is None else _number(estimate.sn_high[case, pose]),
                        float(np.sqrt(estimate.mean_square[case, pose])),
                        estimate.unit,
                    )
                )
    return ResultTable(
        "sn_per_pose",
        "S/N per case and pose",
        columns,
        tuple(rows),
        note="S/N low/high: the Monte Carlo confidence interval (other estimators have none).",
    )


def _suffix(analysis: StudyAnalysis) -> str:
    return f"{analysis.response}_{analysis.estimator}"


def response_table(analysis: StudyAnalysis) -> ResultTable:
    """Mean S/N per level of each factor, delta and rank."""
    levels = max(line.sn_means.shape[0] for line in analysis.response_table.factors)
    columns = (
        Column("factor", kind="text"),
        *(Column(f"level {level + 1} mean S/N", "dB", "db") for level in range(levels)),
        Column("delta", "dB", "db"),
        Column("rank", kind="int"),
        Column("best level", kind="int"),
    )
    rows = tuple(
        (
            line.factor,
            *(_number(value) for value in line.sn_means),
            *([None] * (levels - line.sn_means.shape[0])),
            line.delta,
            line.rank,
            line.best_level + 1,
        )
        for line in analysis.response_table.factors
    )
    return ResultTable(
        f"response_table_{_suffix(analysis)}",
        f"Response table, {analysis.response} S/N ({analysis.estimator}, {analysis.aggregate} over poses)",
        columns,
        rows,
        note="Level 1 is each factor's first candidate tolerance.",
    )


def anova_table(analysis: StudyAnalysis) -> ResultTable:
    """The ANOVA of the analysed S/N."""
    columns = (
        Column("source", kind="text"),
        Column("DF", kind="int"),
        Column("SS", "dB^2", "value"),
        Column("MS", "dB^2", "value"),
        Column("F", kind="statistic"),
        Column("p", kind="probability"),
        Column("contribution", "%", "percent"),
        Column("pooled", kind="bool"),
    )
    rows = tuple(
        (row.source, row.df, row.ss, row.ms, row.f, row.p, row.contribution_percent, row.pooled)
        for row in analysis.anova.rows
    )
    notes = [analysis.anova.pooling_rule, *analysis.anova.warnings]
    error = analysis.anova.error
    if error.df > 0:
        notes.append(
            "Contribution = pure SS (SS - DF x MS_error) / total SS, so a term whose MS is below the error MS "
            "(smaller than the noise) gets a negative contribution, kept as it is so that the column adds up to 100 %."
        )
    return ResultTable(
        f"anova_{_suffix(analysis)}",
        f"ANOVA, {analysis.response} S/N ({analysis.estimator}, {analysis.aggregate} over poses)",
        columns,
        rows,
        note=_sentences(notes),
    )


def _sentences(notes: list[str]) -> str:
    """Notes as sentences: each capitalised and ended with a full stop ("No pooling. Contribution = ...")."""
    parts = []
    for note in notes:
        text = note.strip()
        if text:
            text = text[0].upper() + text[1:]
            parts.append(text if text.endswith((".", "!", "?")) else text + ".")
    return " ".join(parts)


def improvements_table(analysis: StudyAnalysis, *, db_ratio: bool = False) -> ResultTable:
    """Each case's improvement over the reference case: the RMS reduction, and the paper's form if ``db_ratio``."""
    improvement = analysis.improvement
    paper = (Column("paper improvement", "%", "percent"),) if db_ratio else ()
    columns = (
        Column("case", kind="int"),
        Column("S/N", "dB", "db"),
        *paper,
        Column("RMS error reduction", "%", "percent"),
    )
    rows = tuple(
        (
            case + 1,
            _number(improvement.sn[case]),
            *((_number(improvement.paper_percent[case]),) if db_ratio else ()),
            _number(improvement.rms_reduction_percent[case]),
        )
        for case in range(improvement.sn.shape[0])
    )
    rms_note = "RMS error reduction = (1 - rms / rms_ref) x 100."
    return ResultTable(
        f"improvements_{_suffix(analysis)}",
        f"Improvement over case {improvement.reference + 1}, {analysis.response} ({analysis.estimator})",
        columns,
        rows,
        note="Paper improvement = (S/N - S/N_ref) / S/N_ref x 100 (a ratio of dB, unit dependent); " + rms_note
        if db_ratio
        else rms_note,
    )


def _set_source(item: TightenedSet) -> str:
    if not item.direct:
        return f"case {item.case + 1}" if item.case is not None else "design"
    return "direct" if item.case is None else f"direct (= case {item.case + 1})"


def tightening_table(analysis: StudyAnalysis, factor_count: int, *, db_ratio: bool = False) -> ResultTable:
    """The all-loose reference and the best sets of k = 1, 2, ... factors tightened, one row per set (ties share k).

    The paper's improvement (a ratio of dB values) is a column only if ``db_ratio``.
    """
    paper = (Column("paper improvement", "%", "percent"),) if db_ratio else ()
    basis = analysis.tightening_basis
    if basis is None:
        # A result written before the direct evaluation existed: the cases alone.
        columns = (
            Column("factors tightened", kind="int"),
            Column("best cases", kind="text"),
            Column("tighten", kind="text"),
            Column("S/N", "dB", "db"),
            *paper,
            Column("RMS error reduction", "%", "percent"),
        )
        rows = tuple(
            (
                choice.tightened_count,
                " or ".join(str(case + 1) for case in choice.cases),
                " or ".join(", ".join(names) for names in choice.factors),
                choice.sn,
                *((choice.paper_percent,) if db_ratio else ()),
                choice.rms_reduction_percent,
            )
            for choice in analysis.tightening
        )
        return ResultTable(
            f"tightening_{_suffix(analysis)}",
            f"Best tightening choices, {analysis.response} ({analysis.estimator})",
            columns,
            rows,
            note=f"From case {analysis.improvement.reference + 1} (the reference); {factor_count} factors.",
        )
    chooser = basis.estimators.index(basis.chosen_by)
    columns = (
        Column("factors tightened", kind="int"),
        Column("tighten", kind="text"),
        Column("S/N from", kind="text"),
        Column(f"S/N {basis.chosen_by}", "dB", "db"),
        *(Column(f"S/N {name}", "dB", "db") for name in basis.estimators if name != basis.chosen_by),
        Column("additive model S/N", "dB", "db"),
        *paper,
        Column("RMS error reduction", "%", "percent"),
    )
    reference_sn = basis.reference.sn[chooser]
    sets = [(0, basis.reference)] + [
        (choice.tightened_count, item) for choice in analysis.tightening for item in choice.sets
    ]
    set_rows = []
    for count, item in sets:
        value = item.sn[chooser]
        improvement = percent_improvement(np.array([reference_sn, value]), 0)
        set_rows.append(
            (
                count,
                ", ".join(item.tightened) or "none (all loose)",
                _set_source(item),
                value,
                *(item.sn[index] for index, name in enumerate(basis.estimators) if name != basis.chosen_by),
                item.predicted_sn,
                *((float(improvement.paper_percent[1]),) if db_ratio else ()),
                float(improvement.rms_reduction_percent[1]),
            )
        )
    return ResultTable(
        f"tightening_{_suffix(analysis)}",
        f"Best tightening choices, {analysis.response} ({analysis.estimator})",
        columns,
        tuple(set_rows),
        note=(
            f"Tightened: at the tightest candidate tolerance, every other factor at its loosest; improvements "
            f"against the all-loose set (row 0); sets tied with the best (within tie_tolerance_db) share its k. "
            f"Method: {basis.description}. 'direct': evaluated for this set, not a case of the inner design. "
            "Additive model: the prediction of the significant terms fitted on the design's cases."
        ),
    )


def evaluations_table(result: StudyResult) -> ResultTable:
    """Kinematics evaluations per estimator and response."""
    columns = (
        Column("response", kind="text"),
        Column("estimator", kind="text"),
        Column("evaluations", kind="int"),
        Column("kind", kind="text"),
        Column("settings", kind="text"),
    )
    rows = tuple(
        (item.response, item.estimator, item.evaluations, item.evaluation_kind, item.settings)
        for item in result.estimates
    )
    return ResultTable("evaluations", "Kinematics evaluations", columns, rows)


def result_tables(result: StudyResult) -> tuple[ResultTable, ...]:
    """Every table of the result, in report order."""
    tables = [factors_table(result), poses_table(result), cases_table(result)]
    if result.poses.joints.shape[0] > 1 or any(item.sn_low is not None for item in result.estimates):
        tables.append(sn_per_pose_table(result))
    for analysis in result.analyses:
        tables.append(response_table(analysis))
        tables.append(anova_table(analysis))
        db_ratio = result.config.analysis.improvement == "db_ratio"
        tables.append(improvements_table(analysis, db_ratio=db_ratio))
        tables.append(tightening_table(analysis, len(result.factors), db_ratio=db_ratio))
    if result.spec is not None:
        tables += [spec_table(result, spec.response) for spec in result.spec.responses]
    tables.append(evaluations_table(result))
    # Imported here: the workspace tables build on this module's Column and ResultTable.
    from robotol.report.workspace_tables import workspace_tables

    tables += workspace_tables(result)
    return tuple(tables)


def report_frames(result: StudyResult) -> dict[str, Any]:
    """The report's tables (:func:`result_tables`) as pandas DataFrames by table name, headers ``"name (unit)"``.

    Raises
    ------
    RobotolError
        When pandas is not installed.
    """
    pandas = require_pandas("report_frames")
    return {
        table.name: pandas.DataFrame(
            [list(row) for row in table.rows], columns=[column.header for column in table.columns]
        )
        for table in result_tables(result)
    }
