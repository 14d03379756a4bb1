"""Run the paper's two case studies through the ordinary study pipeline and compare them with the printed values.

The studies are the study files shipped in ``robotol/paper/studies`` (``two_link.toml``, ``rhino.toml``), run by
:func:`robotol.study.run_study` exactly as ``robotol run`` would. This module only adds what the comparison needs
beyond them: ANOVAs with the printed tables' terms, the text's percentages, the as-published recomputation of
Table 4, and two extra Monte Carlo runs of the two-link study (sigma = tol / 3 and uniform) for the "3 sigma"
anomaly.

Public names: ``STUDY_FILES``, ``DEFAULT_SEED``, ``REPRODUCES_WITHIN``, ``study_path``, ``reproduce_paper``.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from robotol._version import __version__
from robotol.analysis import anova, percent_improvement
from robotol.design import ToleranceCases
from robotol.errors import StudyFileError, UnknownNameError
from robotol.evaluate import error_covariances, montecarlo_estimate, quadratic_form_yield
from robotol.paper import DEFAULT_SEED, anomalies
from robotol.paper.comparison import (
    AnovaTableComparison,
    CaseTableComparison,
    ChoiceComparison,
    EvaluationComparison,
    ImprovementComparison,
    PaperComparison,
)
from robotol.paper.printed import (
    ANOVA_TABLES,
    CASE_TABLES,
    EVALUATIONS,
    IMPROVEMENTS,
    PrintedAnovaTable,
    PrintedCaseTable,
    PrintedImprovement,
)
from robotol.paper.table4 import table4_as_published
from robotol.study import ResolvedStudy, StudyConfig, StudyResult, load_study, read_study, run_study

STUDY_FILES: dict[str, str] = {"two_link": "two_link.toml", "rhino": "rhino.toml"}
"""The Monte Carlo seed ``robotol paper`` uses unless told otherwise. With 10,000 samples a seed moves every S/N by
up to about 0.1 dB (the 95 % interval is +-0.115 dB); seed 0 keeps both printed Monte Carlo columns within 0.1 dB,
as the estimator's own test (tests/evaluate/test_montecarlo.py) does with the same seed."""

REPRODUCES_WITHIN = 0.02
"""Percentage points within which a printed percentage counts as reproduced: two units of its last printed digit,
the amount Table 3's irregularities (up to 0.0065 dB on a 31.4 dB reference) move a percentage."""

_STUDIES_DIRECTORY = Path(__file__).resolve().parent / "studies"


def study_path(study: str) -> Path:
    """The shipped study file of ``study`` ("two_link" or "rhino")."""
    if study not in STUDY_FILES:
        raise UnknownNameError(f"unknown paper study {study!r}; valid: {', '.join(STUDY_FILES)}")
    return _STUDIES_DIRECTORY / STUDY_FILES[study]


def _with_montecarlo(config: StudyConfig, **changes) -> StudyConfig:
    # The same study with only its Monte Carlo estimator, changed as given (the analysis follows that estimator).
    mapping = config.to_mapping()
    montecarlo = mapping.get("estimators", {}).get("montecarlo")
    if montecarlo is None:
        raise StudyFileError(f"the paper study {config.study.name!r} has no [estimators.montecarlo] table")
    mapping["estimators"] = {"montecarlo": {**montecarlo, **changes}}
    mapping["analysis"] = {key: value for key, value in mapping.get("analysis", {}).items() if key != "estimator"}
    return StudyConfig.from_mapping(mapping)


def _resolve(study: str, seed: int | None) -> ResolvedStudy:
    """The shipped study ``study`` resolved, with its Monte Carlo seed replaced by ``seed`` (unless ``None``).

    Resolved once: the run and the as-published Table 4 and "3 sigma" recomputations share it.
    """
    path = study_path(study)
    if seed is None:
        return load_study(path)
    full = read_study(path).config.to_mapping()
    full["estimators"]["montecarlo"]["seed"] = seed
    return load_study(StudyConfig.from_mapping(full))


def _check_cases(result: StudyResult, printed: PrintedCaseTable) -> None:
    # The comparison is row for row: the study must list the paper's factors and cases in the paper's order.
    names = result.factor_names
    if names != printed.factors:
        raise StudyFileError(
            f"paper study {result.origin}: factors {', '.join(names)}; Table {printed.table} needs "
            f"{', '.join(printed.factors)}"
        )
    if not np.allclose(result.design.tolerances, printed.tolerances, rtol=1e-9, atol=1e-12):
        raise StudyFileError(
            f"paper study {result.origin}: its tolerance cases are not those of Table {printed.table} in its order"
        )


def _case_table(result: StudyResult, printed: PrintedCaseTable, as_published: np.ndarray | None) -> CaseTableComparison:
    _check_cases(result, printed)
    taguchi = result.estimate(printed.response, "taguchi")
    montecarlo = result.estimate(printed.response, "montecarlo")
    analytic = result.estimate(printed.response, "analytic")
    # The paper's studies have a single pose: its S/N is the per-pose value.
    low = montecarlo.sn_low[:, 0] if montecarlo.sn_low is not None else np.full(printed.cases, np.nan)
    high = montecarlo.sn_high[:, 0] if montecarlo.sn_high is not None else np.full(printed.cases, np.nan)
    samples = montecarlo.evaluations // (printed.cases * montecarlo.sn.shape[1])
    return CaseTableComparison(
        printed=printed,
        taguchi_sn=taguchi.sn[:, 0],
        montecarlo_sn=montecarlo.sn[:, 0],
        analytic_sn=analytic.sn[:, 0],
        montecarlo_interval=np.stack([low, high], axis=1),
        montecarlo_samples=int(samples),
        as_published_sn=as_published,
    )


def _printed_factors(source: str) -> tuple[str, ...]:
    """The factor names of a printed source of variance: the paper writes an interaction "theta2 x theta4"."""
    return tuple(source.split(" x "))


def _anova_table(printed: PrintedAnovaTable, cases: CaseTableComparison) -> AnovaTableComparison:
    factors = cases.printed.factors
    terms = [_printed_factors(source) for source in printed.sources if source != "Error"]
    interactions = [term for term in terms if len(term) > 1]
    pool = [name for name in factors if (name,) not in terms]
    levels = (cases.printed.tolerances > cases.printed.tolerances.min(axis=0)).astype(int)
    result = anova(levels, cases.taguchi_sn, factors, interactions, pool=pool)
    rows = [result.row(term) for term in terms] + [result.error]
    return AnovaTableComparison(
        printed=printed,
        sources=printed.sources,
        df=tuple(row.df for row in rows),
        ss=np.array([row.ss for row in rows]),
        ms=np.array([row.ms for row in rows]),
        f=np.array([row.f for row in rows]),
        p=np.array([row.p for row in rows]),
        contribution_percent=np.array([row.contribution_percent for row in rows]),
        data=f"robotol's Taguchi S/N of Table {cases.table}"
        + (f", {', '.join(pool)} pooled into error" if pool else "")
        + (", the other interactions as error" if len(factors) > 1 else ""),
    )


def _improvement(printed: PrintedImprovement, cases: CaseTableComparison) -> ImprovementComparison:
    reference = printed.reference - 1
    taguchi = percent_improvement(cases.taguchi_sn, reference)
    montecarlo = percent_improvement(cases.montecarlo_sn, reference)
    # The paper applied its formula to the S/N as printed ("(22.38 - 19.05)/19.05"): the same arithmetic on robotol's
    # values rounded to the table's decimals shows whether a percentage reproduces.
    rounded = percent_improvement(np.round(cases.taguchi_sn, cases.printed.decimals), reference)
    index = printed.case - 1
    percent = float(taguchi.paper_percent[index])
    at_printed_precision = float(rounded.paper_percent[index])
    reproduces = bool(
        min(abs(percent - printed.percent), abs(at_printed_precision - printed.percent)) <= REPRODUCES_WITHIN
    )
    as_published = None
    if cases.as_published_sn is not None:
        as_published = float(percent_improvement(cases.as_published_sn, reference).paper_percent[index])
    return ImprovementComparison(
        printed=printed,
        percent=percent,
        percent_at_printed_precision=at_printed_precision,
        montecarlo_percent=float(montecarlo.paper_percent[index]),
        rms_reduction_percent=float(taguchi.rms_reduction_percent[index]),
        reproduces=reproduces,
        as_published_percent=as_published,
    )


def _choices(result: StudyResult, printed_choices: list[PrintedImprovement]) -> tuple[ChoiceComparison, ...]:
    analysis = next(item for item in result.analyses if item.response == "position" and item.estimator == "taguchi")
    by_count = {choice.tightened_count: choice for choice in analysis.tightening}
    comparisons = []
    for printed in printed_choices:
        computed = by_count[int(printed.choice or 0)]
        agrees = {case + 1 for case in computed.cases} == set(printed.equivalent_cases)
        comparisons.append(ChoiceComparison(printed=printed, computed=computed, agrees=agrees))
    return tuple(comparisons)


def _montecarlo_variant(config: StudyConfig, executor=None, **changes) -> np.ndarray:
    result = run_study(_with_montecarlo(config, **changes), executor=executor)
    return result.estimate("position", "montecarlo").sn[:, 0]


def _three_sigma_yield(resolved: ResolvedStudy, executor=None) -> anomalies.ThreeSigmaYield:
    """The paper's Monte Carlo robots (sigma = tolerance) at the tightest case against the tolerance-derived error.

    The tolerance-derived error is sqrt(trace(J Sigma J^T)) with sigma = tolerance, i.e. sqrt(sum (t_i |J_i|)^2):
    what the text's "3 sigma" makes the error's 3 sigma. The same draws as the paper's column (seed, samples).
    """
    tightest = int(np.argmin(np.sum(resolved.inner.levels, axis=1)))
    cases = ToleranceCases(resolved.inner.parameters, np.asarray(resolved.inner.tolerances)[tightest : tightest + 1])
    section = resolved.study.config.estimators.montecarlo
    covariance = error_covariances(resolved.robot, cases, resolved.poses, distribution="normal", k=1.0)[0, 0]
    error = math.sqrt(float(np.trace(covariance)))
    sampled = montecarlo_estimate(
        resolved.robot,
        cases,
        resolved.poses,
        samples=section.samples,
        seed=section.seed,
        limit=error,
        executor=executor,
    ).population
    assert sampled is not None  # a Monte Carlo run given a limit counts its population
    return anomalies.ThreeSigmaYield(
        case=tightest + 1,
        error=error,
        unit=resolved.robot.length_unit,
        samples=section.samples,
        yield_fraction=float(sampled.yield_all[0]),
        yield_low=float(sampled.yield_all_low[0]),
        yield_high=float(sampled.yield_all_high[0]),
        first_order_yield=float(quadratic_form_yield(covariance, error)),
        three_sigma_yield=float(quadratic_form_yield(covariance / 9.0, error)),
    )


def reproduce_paper(seed: int | None = DEFAULT_SEED, *, executor=None) -> PaperComparison:
    """Run both paper studies and compare every table, percentage, count and anomaly with the paper.

    Parameters
    ----------
    seed : int or None
        The Monte Carlo seed of both studies (``None``: the seed written in each study file; default
        ``DEFAULT_SEED``).
    executor : concurrent.futures.Executor, optional
        Where the kinematics tasks run (:mod:`robotol.evaluate.engine`); the numbers do not depend on it.

    Returns
    -------
    PaperComparison

    Raises
    ------
    StudyFileError
        A seed that is not an integer in [0, 2^63), or a shipped study file that does not match the paper.
    """
    if seed is not None and (isinstance(seed, bool) or not isinstance(seed, int) or not 0 <= seed < 2**63):
        raise StudyFileError(f"Monte Carlo seed {seed!r}: expected an integer from 0 to 2^63 - 1")
    two_link_study, rhino_study = _resolve("two_link", seed), _resolve("rhino", seed)
    two_link = run_study(two_link_study, executor=executor)
    rhino = run_study(rhino_study, executor=executor)
    as_published = table4_as_published(
        rhino_study.robot, rhino_study.inner, rhino_study.poses, noise=rhino_study.noise
    )[:, 0]
    case_tables = {
        "1": _case_table(two_link, CASE_TABLES["1"], None),
        "3": _case_table(rhino, CASE_TABLES["3"], None),
        "4": _case_table(rhino, CASE_TABLES["4"], np.asarray(as_published)),
    }
    anova_tables = {
        "2": _anova_table(ANOVA_TABLES["2"], case_tables["1"]),
        "5": _anova_table(ANOVA_TABLES["5"], case_tables["3"]),
        "6": _anova_table(ANOVA_TABLES["6"], case_tables["4"]),
    }
    improvements = tuple(_improvement(item, case_tables[item.table]) for item in IMPROVEMENTS)
    choices = _choices(two_link, [item for item in IMPROVEMENTS if item.choice is not None])
    rhino_taguchi = rhino.estimate("position", "taguchi")
    rhino_montecarlo = rhino.estimate("position", "montecarlo")
    rhino_analytic = rhino.estimate("position", "analytic")
    evaluations = EvaluationComparison(
        taguchi=rhino_taguchi.evaluations,
        montecarlo=rhino_montecarlo.evaluations,
        analytic=rhino_analytic.evaluations,
        printed=EVALUATIONS,
    )
    config = two_link.config
    sigma_third = _montecarlo_variant(config, executor, distribution="normal", k=3.0)
    uniform = _montecarlo_variant(config, executor, distribution="uniform", k=1.0)
    by_case = {(item.printed.table, item.printed.case): item for item in improvements}
    found = (
        anomalies.table1_case13(case_tables["1"], by_case[("1", 13)]),
        anomalies.table2_link_symmetry(case_tables["1"], anova_tables["2"]),
        anomalies.table3_irregularities(case_tables["3"]),
        anomalies.table4_running_sum(case_tables["4"], by_case[("4", 18)]),
        anomalies.table5_f_value(anova_tables["5"]),
        anomalies.table6_unreproducible(case_tables["4"], anova_tables["6"]),
        anomalies.three_sigma_wording(
            case_tables["1"], sigma_third, uniform, _three_sigma_yield(two_link_study, executor)
        ),
    )
    used_seed = seed if seed is not None else int(two_link.seed if two_link.seed is not None else 0)
    return PaperComparison(
        seed=used_seed,
        robotol_version=__version__,
        case_tables=case_tables,
        anova_tables=anova_tables,
        improvements=improvements,
        choices=choices,
        evaluations=evaluations,
        anomalies=found,
        studies={"two_link": two_link, "rhino": rhino},
        study_files={name: str(study_path(name)) for name in STUDY_FILES},
    )
