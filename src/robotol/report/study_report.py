"""The report of one study run: findings first, then the tables and figures behind them; and the output files.

Public names: ``study_document(result, figures=None) -> Document``, ``findings(result) -> tuple[str, ...]``,
``spec_findings(result)``, ``spec_sentence(spec, case, every_pose)``, ``chosen_case(result, response)``,
``write_study_report(result, directory, *, force=False) -> Path``, ``REPORT_FILES``.
"""

from __future__ import annotations

import dataclasses
import math
import os
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from robotol.analysis.direct_tightening import DirectTighteningChoice, TightenedSet, TighteningBasis
from robotol.analysis.roundoff import ROUND_OFF, at_round_off
from robotol.atomic import atomic_directory
from robotol.report.design_text import alias_lines, design_findings, lenth_reason
from robotol.report.document import (
    Block,
    Bullets,
    Document,
    FigureBlock,
    Heading,
    Paragraph,
    TableBlock,
    render_html,
    render_markdown,
)
from robotol.report.figures import Figure, study_figures
from robotol.report.format import format_number
from robotol.report.metric_text import rpy_warning_lines
from robotol.report.optimize_text import optimization_lines
from robotol.report.pareto import pareto_figure
from robotol.report.study_tables import (
    ResultTable,
    anova_table,
    cases_table,
    evaluations_table,
    factors_table,
    improvements_table,
    poses_table,
    response_table,
    result_tables,
    spec_table,
    tightening_table,
)
from robotol.report.tables import csv_text
from robotol.report.workspace_figures import workspace_figures
from robotol.report.workspace_text import workspace_blocks, workspace_findings
from robotol.study.resolve import factor_labels
from robotol.study.result import DeviationSpread, SNEstimate, StudyAnalysis, StudyResult, result_json_text
from robotol.study.rpy_check import inflated_rpy_poses
from robotol.study.spec_result import SpecCase, SpecResponse

REPORT_FILES = ("results.json", "report.md", "report.html")
FIGURE_DIRECTORY = "figures"


def _unit_of(result: StudyResult, response: str) -> str:
    return result.estimate(response, result.estimators[0]).unit


def _response_findings(result: StudyResult, analysis: StudyAnalysis) -> list[str]:
    lines = []
    unit = _unit_of(result, analysis.response)
    # Only terms above the noise are "largest": a pure-SS contribution at or below zero (MS below the error MS)
    # stays in the ANOVA table as it is, explained there, and is never printed here as "-0.0 %"; nor is a term
    # whose SS is round-off (a factor with no effect at all).
    total = analysis.anova.total.ss
    ranked = sorted(
        (
            row
            for row in analysis.anova.term_rows
            if not row.pooled
            and np.isfinite(row.contribution_percent)
            and row.contribution_percent > 0.0
            and not at_round_off(row.ss, total)
        ),
        key=lambda row: -row.contribution_percent,
    )
    top = ", ".join(f"{row.source} {_contribution_text(row.contribution_percent)}" for row in ranked[:4])
    significant = analysis.anova.significant()
    judged = "by Lenth's method" if analysis.anova.significance_method == "lenth" else "at p < 0.05"
    lines.append(
        f"{analysis.response.capitalize()} ({analysis.estimator} S/N, {analysis.aggregate} over poses): largest "
        f"contributions {top or 'none'}; significant {judged}: {', '.join(significant) or 'none'}."
    )
    basis = analysis.tightening_basis
    reference = analysis.improvement.reference
    rms = 10.0 ** (-analysis.sn[reference] / 20.0)
    if basis is None or basis.method == "design":
        lines.append(
            f"Reference case {reference + 1}: S/N {analysis.sn[reference]:.3f} dB, RMS {analysis.response} error "
            f"{format_number(float(rms))} {unit}."
        )
    else:
        lines.append(
            f"Improvement table against case {reference + 1} of the array (S/N {analysis.sn[reference]:.3f} dB, RMS "
            f"{analysis.response} error {format_number(float(rms))} {unit}); the tightening choices below are "
            "against the all-loose set instead."
        )
    if basis is None:
        for choice in analysis.tightening[:3]:
            cases = " or ".join(str(case + 1) for case in choice.cases)
            which = " or ".join(", ".join(names) for names in choice.factors)
            lines.append(
                f"Tighten {choice.tightened_count}: {which} (case {cases}): S/N {choice.sn:.3f} dB, RMS error "
                f"{choice.rms_reduction_percent:.1f} % lower{_paper_measure(result, choice)}."
            )
    else:
        lines += _tightening_findings(result, analysis, basis, unit)
    # A factor with no first-order effect is not "cheap to widen": its tolerance does not matter (said once, in
    # the identifiability finding).
    no_effect = set() if result.identifiability is None else set(result.identifiability.no_effect)
    # Main effects only, told apart by the term (a factor named "dx2" or "wrist.x" is not an interaction).
    significant_terms = set(analysis.anova.significant_terms())
    insignificant = [
        row.source
        for row in analysis.anova.term_rows
        if row.term is not None
        and row.term.is_main_effect
        and row.term not in significant_terms
        and result.factors[row.term.factors[0]].parameter not in no_effect
    ]
    if insignificant and significant:
        lines.append(
            f"Candidates to widen (not significant): {', '.join(insignificant)}; confirm with a run at the wider "
            "tolerance."
        )
    return lines


def _contribution_text(percent: float) -> str:
    """A positive percent contribution to one decimal; below 0.05 it reads "< 0.1 %", never "0.0 %"."""
    return "< 0.1 %" if percent < 0.05 else f"{percent:.1f} %"


def _where(item: TightenedSet) -> str:
    """Where a set's S/N comes from, in words."""
    if not item.direct:
        return f"case {item.case + 1}" if item.case is not None else "a case of the design"
    return "evaluated directly" + (f", = case {item.case + 1} of the array" if item.case is not None else "")


def _where_tied(sets: Sequence[TightenedSet]) -> str:
    """Where tied sets' S/N come from: one phrase, naming which of them (counted from 1) are also cases of the array."""
    if len(sets) == 1 or not all(item.direct for item in sets):
        return "; ".join(dict.fromkeys(_where(item) for item in sets))
    in_design = [
        f"set {index + 1} = case {item.case + 1} of the array"
        for index, item in enumerate(sets)
        if item.case is not None
    ]
    return "evaluated directly" + (f"; {', '.join(in_design)}" if in_design else "")


def _other_sn(basis: TighteningBasis, item: TightenedSet) -> str:
    parts = [
        f"{name} {value:.3f}"
        for name, value in zip(basis.estimators, item.sn, strict=True)
        if name != basis.chosen_by and value is not None
    ]
    return f"; {', '.join(parts)} dB" if parts else ""


MAX_TIGHTENING_FINDINGS = 8


def _paper_measure(result: StudyResult, choice: DirectTighteningChoice) -> str:
    """`` (paper's measure X %)`` when the study asks for the paper's ratio of dB values, else nothing."""
    if result.config.analysis.improvement != "db_ratio":
        return ""
    return f" (paper's measure {choice.paper_percent:.2f} %)"


def _chosen_sn(basis: TighteningBasis, item: TightenedSet) -> float:
    value = item.sn[basis.estimators.index(basis.chosen_by)]
    assert value is not None  # the estimator that chooses evaluates every set it compares
    return value


def _tightening_findings(result: StudyResult, analysis: StudyAnalysis, basis: TighteningBasis, unit: str) -> list[str]:
    reference = basis.reference
    reference_sn = _chosen_sn(basis, reference)
    lines = [
        f"Tightening choices: {basis.description}. All loose ({_where(reference)}): S/N {reference_sn:.3f} dB "
        f"({basis.chosen_by}{_other_sn(basis, reference)}), RMS {analysis.response} error "
        f"{format_number(float(10.0 ** (-reference_sn / 20.0)))} {unit}."
    ]
    direct = basis.method != "design"
    shown = analysis.tightening[:MAX_TIGHTENING_FINDINGS]
    for choice in shown:
        which = " or ".join(", ".join(names) for names in choice.factors)
        best = choice.sets[0]
        if direct:
            where = _where_tied(choice.sets)
            detail = (
                f"S/N {choice.sn:.3f} dB ({basis.chosen_by}{_other_sn(basis, best)}; additive model "
                f"{best.predicted_sn:.3f} dB)"
            )
        else:
            where = "case " + " or ".join(str(case + 1) for case in choice.cases)
            detail = f"S/N {choice.sn:.3f} dB"
        lines.append(
            f"Tighten {choice.tightened_count}: {which} ({where}): {detail}, RMS error "
            f"{choice.rms_reduction_percent:.1f} % lower than all loose{_paper_measure(result, choice)}."
        )
    if len(analysis.tightening) > len(shown):
        lines.append(f"Tighten {len(shown) + 1} .. {len(analysis.tightening)}: see the tightening table.")
    best = basis.best_levels
    observed = _chosen_sn(basis, best)
    lines.append(
        f"Confirmation at the best level of every factor ({', '.join(best.tightened) or 'none'} tightened): additive "
        f"model {best.predicted_sn:.3f} dB against {observed:.3f} dB {basis.chosen_by} "
        f"({'evaluated directly' if best.direct else 'observed at ' + _where(best)})."
    )
    return lines


def _spread_text(spread: DeviationSpread) -> str:
    """An estimator's deviations d of a factor of tolerance t, and their second moment E[d^2], in words."""
    if spread.kind == "two-level":
        return "the outer array's two levels -t, +t, E[d^2] = t^2"
    if spread.kind == "three-level":
        return "the outer array's three levels -t, 0, +t, E[d^2] = 2t^2/3"
    if spread.kind == "uniform":
        return "uniform on +-t, E[d^2] = t^2/3"
    assert spread.k is not None  # a normal or truncated normal spread has its k
    k = format_number(float(spread.k))
    if spread.kind == "normal":
        return f"normal sigma = t/{k}, E[d^2] = " + ("t^2" if spread.k == 1.0 else f"t^2/{k}^2")
    return f"truncated normal sigma = t/{k} cut at +-t, E[d^2] = {format_number(spread.second_moment)} t^2"


def _comparison(response: str, other: SNEstimate, primary: SNEstimate) -> str:
    """How far ``other``'s S/N is from ``primary``'s, and how much of it their deviations' second moments explain.

    For an error linear in the deviations the mean square is proportional to E[d^2], so S/N_other - S/N_primary
    is expected to be 10 log10(E_primary / E_other); only what remains compares the estimators themselves.
    """
    difference = other.sn - primary.sn
    head = (
        f"{response.capitalize()}: {other.estimator} and {primary.estimator} S/N differ by at most "
        f"{float(np.max(np.abs(difference))):.3f} dB over all cases and poses"
    )
    if other.spread is None or primary.spread is None:
        return head + "."
    ratio = primary.spread.second_moment / other.spread.second_moment
    if abs(ratio - 1.0) <= 1e-9:
        return head + "."
    expected = 10.0 * np.log10(ratio)
    remainder = float(np.max(np.abs(difference - expected)))
    sampled = "montecarlo" in (other.estimator, primary.estimator)
    cause = "nonlinearity and Monte Carlo sampling" if sampled else "nonlinearity"
    return (
        f"{head}, of which {abs(expected):.3f} dB is expected because they measure different deviations "
        f"({other.estimator}: {_spread_text(other.spread)}; {primary.estimator}: {_spread_text(primary.spread)}; "
        f"so {other.estimator}'s S/N is 10 log10({format_number(ratio)}) = {abs(expected):.3f} dB "
        f"{'higher' if expected > 0 else 'lower'}); the remainder, at most {remainder:.3f} dB, is {cause}."
    )


def _rpy_warnings(result: StudyResult) -> list[str]:
    poses = result.poses
    return rpy_warning_lines(inflated_rpy_poses(poses.names, poses.rpy_deg, poses.rpy_inflation))


def chosen_case(result: StudyResult, response: str) -> int | None:
    """The case (1-based) of the design at the analysis's best level of every factor, if the design has it."""
    settings = np.asarray(result.analysis(response).prediction.settings[0])
    matches = np.flatnonzero(np.all(result.design.levels == settings, axis=1))
    return int(matches[0]) + 1 if matches.size else None


def spec_sentence(spec: SpecResponse, case: SpecCase, every_pose: bool) -> str:
    """``case 5: 99.2 % of robots within 0.1 mm at every pose, 95 % interval [99.0, 99.4] %``."""
    where = "at every pose" if every_pose else f"at {', '.join(spec.poses)}"
    return (
        f"case {case.case}: {_percent(case.yield_fraction)} % of robots within {spec.limit:g} {spec.unit} {where}, "
        f"{100 * spec.confidence:g} % interval [{_percent(case.yield_low)}, {_percent(case.yield_high)}] %"
    )


def _percent(fraction: float) -> str:
    """A yield in percent with enough digits to tell 99.99 % from 100 % (never rounded up to 100)."""
    value = 100.0 * fraction
    for digits in (1, 2, 3, 4):
        text = f"{value:.{digits}f}"
        if float(text) < 100.0 or fraction >= 1.0:
            return text
    return f"{value:.4f}"


def spec_findings(result: StudyResult) -> list[str]:
    """The yield of the best case and of the chosen case (the analysis's best levels) against each spec limit."""
    lines: list[str] = []
    if result.spec is None:
        return lines
    for spec in result.spec.responses:
        every_pose = len(spec.poses) == len(result.poses.names)
        best = spec.best_case()
        analysed = spec.response if spec.response in result.responses else result.responses[0]
        chosen = chosen_case(result, analysed)
        also = " (also the best level of every factor)" if chosen == best.case else ""
        lines.append(
            f"{spec.response.capitalize()} spec, best case{also}: {spec_sentence(spec, best, every_pose)} "
            f"({best.samples} robots; first order at the worst pose {_percent(best.analytic_worst_pose_yield)} %; "
            f"Cpu {best.capability:.2f})."
        )
        if chosen is not None and chosen != best.case:
            lines.append(
                f"{spec.response.capitalize()} spec, chosen case (the best level of every factor): "
                f"{spec_sentence(spec, spec.case_of(chosen), every_pose)}."
            )
    return lines


def findings(result: StudyResult) -> tuple[str, ...]:
    """The headline findings, one sentence each, from the primary estimator's analyses."""
    lines = _rpy_warnings(result)
    for response in result.responses:
        lines += _response_findings(result, result.analysis(response))
    lines += spec_findings(result)
    lines += design_findings(result)
    lines += workspace_findings(result)
    if result.identifiability is not None:
        lines += result.identifiability.lines(factor_labels(result.factors))
    if len(result.estimators) > 1:
        for response in result.responses:
            estimator = result.primary_estimator_of(response)
            primary = result.estimate(response, estimator)
            for other in result.estimators:
                if other != estimator:
                    lines.append(_comparison(response, result.estimate(response, other), primary))
    return tuple(lines)


def _overview(result: StudyResult) -> Bullets:
    config = result.config
    design = result.design
    inner_columns = ", ".join(str(column) for column in design.inner_columns)
    outer_columns = ", ".join(str(column) for column in design.outer_columns)
    items = [
        f"Study file: {result.origin} (SHA-256 {result.sha256 or 'n/a'})",
        f"robotol {result.robotol_version}; Monte Carlo seed: {result.seed if result.seed is not None else 'n/a'}",
        f"Robot: {result.robot_name}, lengths in {result.length_unit}"
        + (f"; source: {result.robot_source}" if result.robot_source else ""),
        f"Poses: {len(result.poses.names)}; factors: {len(result.factors)}; cases: {design.cases}",
        f"Inner design: {design.inner_array}, columns {inner_columns}",
        *alias_lines(result),
        f"Outer design: {design.outer_array}, columns {outer_columns}, {design.outer_levels}-level noise, "
        f"{design.outer_runs} runs",
        f"Responses: {', '.join(result.responses)} (orientation metric: {config.responses.orientation_metric}); "
        f"S/N smaller-the-better, -10 log10(mean y^2), dB",
        "Estimators: "
        + ", ".join(result.estimators)
        + "; analysis: "
        + "; ".join(
            f"{response} on {result.primary_estimator_of(response)}, "
            f"{result.analysis_settings(response).aggregate} over poses"
            for response in result.responses
        ),
    ]
    return Bullets(tuple(items))


def _anova_shown(analysis: StudyAnalysis) -> ResultTable:
    """The ANOVA table as the report shows it: SS, MS and F of a term whose SS is round-off next to the total SS
    (a factor with no effect at all: SS 1e-28 dB^2) are 0, and so is a contribution at round-off of 100 %.
    The CSV and results.json keep the computed values."""
    table = anova_table(analysis)
    total = analysis.anova.total.ss
    rows, zeroed = [], False
    for row, kind in zip(table.rows, analysis.anova.kind, strict=True):
        source, df, ss, ms, f_value, p_value, contribution, pooled = row
        if kind != "total" and bool(at_round_off(ss, total)) and ss != 0.0:
            ss, ms, zeroed = 0.0, 0.0, True
            f_value = 0.0 if math.isfinite(f_value) else f_value
        if math.isfinite(contribution) and bool(at_round_off(contribution, 100.0)):
            contribution = 0.0
        rows.append((source, df, ss, ms, f_value, p_value, contribution, pooled))
    note = table.note
    if zeroed:
        note += (
            f" SS below {ROUND_OFF:g} of the total SS are round-off and shown as 0 (with their MS and F); the CSV "
            "keeps the computed values."
        )
    return dataclasses.replace(table, rows=tuple(rows), note=note.strip())


def _analysis_blocks(result: StudyResult, analysis: StudyAnalysis, figures: dict[str, Figure]) -> list[Block]:
    blocks: list[Block] = [TableBlock(response_table(analysis))]
    key = f"main_effects_{analysis.response}_{analysis.estimator}"
    if key in figures:
        blocks.append(FigureBlock(figures[key]))
    blocks.append(TableBlock(_anova_shown(analysis)))
    key = f"anova_{analysis.response}_{analysis.estimator}"
    if key in figures:
        blocks.append(FigureBlock(figures[key]))
    lenth = analysis.anova.lenth
    if analysis.anova.significance_method == "lenth" and lenth is not None:
        if math.isfinite(lenth.pseudo_standard_error):
            judged = (
                f"Lenth's pseudo standard error {format_number(lenth.pseudo_standard_error)} dB, "
                f"margin of error {format_number(lenth.margin_of_error)} dB"
            )
        else:
            judged = "Lenth's method has no noise to estimate"
        note = f" ({lenth.note})" if lenth.note else ""
        blocks.append(
            Paragraph(
                f"{lenth_reason(analysis.anova)}: {judged}{note}; significant: "
                f"{', '.join(analysis.anova.significant()) or 'none'}."
            )
        )
    db_ratio = result.config.analysis.improvement == "db_ratio"
    blocks.append(TableBlock(tightening_table(analysis, len(result.factors), db_ratio=db_ratio)))
    prediction = analysis.prediction
    observed = prediction.observed[0]
    observed_text = f"{observed:.3f} dB observed" if np.isfinite(observed) else "no case of the design at those levels"
    basis = analysis.tightening_basis
    if not np.isfinite(observed) and basis is not None and basis.best_levels.direct:
        value = basis.best_levels.sn[basis.estimators.index(basis.chosen_by)]
        observed_text = f"{value:.3f} dB by direct evaluation (the confirmation run; not a case of the design)"
    levels = ", ".join(
        f"{name} level {level + 1}" for name, level in zip(result.factor_names, prediction.settings[0], strict=True)
    )
    blocks.append(
        Paragraph(
            f"Prediction at the best levels ({levels}) from the terms {', '.join(prediction.terms) or 'none'}: "
            f"{prediction.predicted[0]:.3f} dB predicted, {observed_text}."
        )
    )
    blocks.append(TableBlock(improvements_table(analysis, db_ratio=db_ratio)))
    return blocks


def study_document(result: StudyResult, figures: tuple[Figure, ...] | None = None) -> Document:
    """The report of ``result`` as a :class:`Document` (figures drawn if not given)."""
    drawn = _report_figures(result) if figures is None else figures
    by_name = {figure.name: figure for figure in drawn}
    blocks: list[Block] = []
    if result.config.study.description:
        blocks.append(Paragraph(result.config.study.description))
    blocks.append(_overview(result))
    blocks += [Heading("Findings"), Bullets(findings(result))]
    blocks += [Heading("Factors and poses"), TableBlock(factors_table(result)), TableBlock(poses_table(result))]
    blocks += [Heading("S/N per case"), TableBlock(cases_table(result))]
    for response in result.responses:
        key = f"sn_per_case_{response}"
        if key in by_name:
            blocks.append(FigureBlock(by_name[key]))
    if result.spec is not None:
        blocks.append(Heading("Against the spec"))
        for spec in result.spec.responses:
            blocks.append(TableBlock(spec_table(result, spec.response)))
            for key in (f"yield_{spec.response}", f"spec_distribution_{spec.response}"):
                if key in by_name:
                    blocks.append(FigureBlock(by_name[key]))
    for response in result.responses:
        primary = result.analysis(response)
        blocks.append(Heading(f"Analysis of the {response} S/N ({primary.estimator})"))
        blocks += _analysis_blocks(result, primary, by_name)
        for analysis in result.analyses:
            if analysis.response == response and analysis is not primary:
                blocks.append(Heading(f"ANOVA of the {response} S/N by {analysis.estimator}", level=3))
                blocks.append(TableBlock(_anova_shown(analysis)))
    if len(result.poses.names) > 1:
        blocks.append(Heading("S/N per pose"))
        blocks.append(
            Paragraph(
                "Every case's S/N at every pose (all estimators, with Monte Carlo intervals) is in sn_per_pose.csv."
            )
        )
        for response in result.responses:
            key = f"sn_per_pose_{response}_{result.primary_estimator_of(response)}"
            if key in by_name:
                blocks.append(FigureBlock(by_name[key]))
    blocks += workspace_blocks(result, by_name)
    if result.optimization is not None:
        blocks += [Heading("Cheapest tolerances ([optimize])"), Bullets(optimization_lines(result.optimization))]
        if "pareto" in by_name:
            blocks.append(FigureBlock(by_name["pareto"]))
    blocks += [Heading("Kinematics evaluations"), TableBlock(evaluations_table(result))]
    return Document(f"robotol study: {result.config.study.name}", tuple(blocks))


def _report_figures(result: StudyResult) -> tuple[Figure, ...]:
    """Every figure of the report: the study's, the workspace's, and the Pareto front of a feasible optimisation."""
    figures = study_figures(result) + workspace_figures(result)
    optimization = result.optimization
    if optimization is not None and optimization.feasible and optimization.allocation.converged:
        figures += (pareto_figure(optimization),)
    return figures


def write_study_report(
    result: StudyResult,
    directory: str | os.PathLike[str],
    *,
    force: bool = False,
    extra_files: dict[str, bytes] | None = None,
) -> Path:
    """Write the whole report into ``directory`` atomically: it appears complete or not at all.

    Files: ``results.json``, one CSV per table, ``figures/*.png``, ``report.md`` and a self-contained
    ``report.html``; ``extra_files`` (relative path -> bytes) are written into the same staging directory, so
    they appear together with the rest or not at all. An existing non-empty directory is refused unless
    ``force`` (then replaced on success).

    Raises
    ------
    OutputError
        If the directory cannot be written safely.
    """
    figures = _report_figures(result)
    document = study_document(result, figures)
    with atomic_directory(directory, force=force) as staging:
        (staging / "results.json").write_text(result_json_text(result), encoding="utf-8")
        for table in result_tables(result):
            (staging / f"{table.name}.csv").write_text(csv_text(table), encoding="utf-8")
        figure_directory = staging / FIGURE_DIRECTORY
        figure_directory.mkdir()
        for figure in figures:
            (figure_directory / f"{figure.name}.png").write_bytes(figure.png)
        (staging / "report.md").write_text(render_markdown(document, FIGURE_DIRECTORY), encoding="utf-8")
        (staging / "report.html").write_text(render_html(document), encoding="utf-8")
        for name, content in (extra_files or {}).items():
            path = staging / name
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_bytes(content)
    return Path(directory)
