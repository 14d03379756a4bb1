"""The ``[optimize]`` stage of the study pipeline: the problem a resolved study poses, and its solution.

:func:`optimization_problem` turns the section into cost models, a target and the solver settings (every problem
with them is a one-line ``StudyFileError``, raised before the estimators run); :func:`run_optimization` solves it
with :func:`robotol.optimize.run.optimize_tolerances`, ranking the Sobol indices against the ANOVA the run already
made of the Taguchi S/N (or, when the run's analysis differs from the target's aggregate, an ANOVA of the run's
Taguchi estimate; the Taguchi estimate is made here only when the run has none of the optimised response).
The deviations are the study's first-order ones (:func:`robotol.study.distribution.first_order_distribution`).

Public names: ``OptimizationProblem``, ``optimization_problem(resolved)``, ``optimize_evaluations(resolved)``,
``taguchi_importance(resolved, problem, estimates, analyses, estimate_taguchi)``,
``run_optimization(resolved, problem, anova_importance, ...)``; ``optimize_study(study)``: a study run through
:func:`robotol.study.run_study` (the one pipeline), viewed as its ``StudyResult.optimization``.
"""

from __future__ import annotations

import concurrent.futures
import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from robotol.errors import StudyFileError
from robotol.optimize.costs import FactorCost
from robotol.optimize.model import Target
from robotol.study.config.optimize_section import OptimizeSection
from robotol.study.distribution import first_order_distribution
from robotol.study.resolve import ResolvedStudy
from robotol.study.result import SNEstimate, StudyAnalysis

if TYPE_CHECKING:
    from robotol.optimize.run import OptimizationResult, OptimizationSettings
    from robotol.optimize.yield_target import YieldTarget


@dataclass(frozen=True)
class OptimizationProblem:
    """What ``[optimize]`` asks of a resolved study, in API units.

    Attributes
    ----------
    section : OptimizeSection
    costs : tuple of FactorCost
        One per factor, in the study's factor order.
    target : Target
        The S/N floor or RMS ceiling (a placeholder the yield search replaces when ``yield_target`` is given).
    yield_target : YieldTarget or None
    settings : OptimizationSettings
    """

    section: OptimizeSection
    costs: tuple[FactorCost, ...]
    target: Target
    yield_target: YieldTarget | None
    settings: OptimizationSettings


def optimization_problem(resolved: ResolvedStudy) -> OptimizationProblem | None:
    """The problem of the study's ``[optimize]`` section (``None`` without one); raises ``StudyFileError``."""
    from robotol.optimize.run import OptimizationSettings

    study = resolved.study
    section = study.config.optimize
    if section is None:
        return None
    costs = section.factor_costs(resolved.factors, origin=study.origin)
    response_unit = resolved.robot.length_unit if section.response == "position" else "deg"
    yield_target = None
    if section.target.min_yield is not None:
        yield_target = _yield_target(section, resolved)
        target = Target("max_rms_error", 1.0, "worst")  # replaced by the yield search's RMS ceilings
    else:
        target = _target(section, response_unit, study)
    deviations = first_order_distribution(study.config)
    settings = OptimizationSettings(
        method=section.method,
        max_combinations=section.max_combinations,
        starts=section.starts,
        pareto_points=section.pareto_points,
        seed=section.montecarlo.seed,
        response=section.response,
        orientation_metric=study.config.responses.orientation_metric,
        distribution=deviations.distribution,
        k=deviations.k,
        confirmation_samples=section.montecarlo.samples,
        confirmation_seed=section.montecarlo.seed,
        sobol_samples=section.sobol.samples if section.sobol.enabled else 0,
        sobol_seed=section.sobol.seed,
    )
    return OptimizationProblem(
        section=section, costs=tuple(costs), target=target, yield_target=yield_target, settings=settings
    )


def _target(section: OptimizeSection, response_unit: str, study) -> Target:
    target = section.target
    if target.min_sn_db is not None:
        return Target("min_sn_db", target.min_sn_db, section.aggregate)
    if target.unit != response_unit:
        raise study.error(
            ("optimize", "target", "unit"),
            f"got {target.unit!r}; the {section.response} error of this study is in {response_unit!r} "
            "(units are not converted)",
        )
    assert target.max_rms_error is not None, "the target section holds exactly one target; min_yield goes elsewhere"
    return Target("max_rms_error", target.max_rms_error, section.aggregate)


def _yield_target(section: OptimizeSection, resolved: ResolvedStudy) -> YieldTarget:
    """The ``min_yield`` target against the study's ``[spec]`` limit on the optimised response."""
    from robotol.optimize.yield_target import YieldTarget

    study = resolved.study
    limit = resolved.spec_limit(section.response)
    if limit is None:
        raise study.error(
            ("optimize", "target", "min_yield"),
            f"a yield target needs a [spec] limit on the {section.response} error, e.g. "
            '[spec] position = { max = 0.1, unit = "mm" }',
        )
    if section.aggregate != "worst":
        raise study.error(
            ("optimize", "aggregate"),
            'a yield target is per pose: use aggregate = "worst" (and target.at for every pose at once)',
        )
    assert section.target.min_yield is not None, "called only for a min_yield target"
    return YieldTarget(
        min_yield=section.target.min_yield,
        limit=limit.limit,
        spec_poses=limit.spec_poses,
        reading=section.target.at or "worst-pose",
        shown_limit=limit.maximum,
        shown_unit=limit.unit,
    )


def _needs_taguchi_estimate(resolved: ResolvedStudy) -> bool:
    """Whether the Sobol ranking needs a Taguchi estimate the run does not make (of another response)."""
    section = resolved.study.config.optimize
    if section is None or not section.sobol.enabled:
        return False
    return not ("taguchi" in resolved.estimators and section.response in resolved.responses)


def optimize_evaluations(resolved: ResolvedStudy) -> int:
    """Roughly the kinematics evaluations of the ``[optimize]`` stage of a resolved study (0 without one): the
    Monte Carlo confirmation and the Sobol samples at every pose, and a Taguchi estimate the run does not make."""
    section = resolved.study.config.optimize
    if section is None:
        return 0
    sobol = section.sobol.samples * (len(resolved.factors) + 2) if section.sobol.enabled else 0
    taguchi = resolved.inner.cases * resolved.noise.runs if _needs_taguchi_estimate(resolved) else 0
    return (section.montecarlo.samples + sobol + taguchi) * resolved.poses.count


def run_optimization(
    resolved: ResolvedStudy,
    problem: OptimizationProblem,
    anova_importance: np.ndarray | None,
    *,
    memory_bytes: int,
    progress: Callable[[int, int], None] | None = None,
    executor: concurrent.futures.Executor | None = None,
) -> OptimizationResult:
    """Solve ``problem`` on the resolved study.

    Parameters
    ----------
    resolved : ResolvedStudy
    problem : OptimizationProblem
    anova_importance : ndarray (F,) or None
        :func:`taguchi_importance` of the run (``None`` without the Sobol cross-check).
    memory_bytes : int
        The study's working-memory budget (``[run] memory_mib``).
    progress : callable, optional
        ``progress(done, total)`` of the Monte Carlo confirmation.
    executor : concurrent.futures.Executor, optional
    """
    from robotol.optimize.run import optimize_tolerances

    return optimize_tolerances(
        resolved.robot,
        resolved.poses,
        resolved.factors,
        problem.costs,
        problem.target,
        problem.settings,
        progress=progress,
        yield_target=problem.yield_target,
        executor=executor,
        anova_importance=anova_importance,
        memory_bytes=memory_bytes,
    )


def taguchi_importance(
    resolved: ResolvedStudy,
    problem: OptimizationProblem,
    estimates: Sequence[SNEstimate],
    analyses: Sequence[StudyAnalysis],
    estimate_taguchi: Callable[[str], SNEstimate],
) -> np.ndarray | None:
    """Main-effect SS (F,) of the Taguchi S/N of the optimised response, aggregated over poses as the target
    (``None`` without the Sobol cross-check, which is all it serves).

    The run's own ANOVA when it analysed that S/N (pooling and interactions do not change a main effect's SS in a
    balanced design), else a main-effects ANOVA of the run's Taguchi estimate; ``estimate_taguchi(response)``
    makes one only when the run has none of that response.
    """
    from robotol.analysis import anova
    from robotol.analysis.sensitivity import anova_importance

    if problem.settings.sobol_samples == 0:
        return None
    section = problem.section
    names = resolved.factor_names
    for analysis in analyses:
        if (analysis.response, analysis.estimator, analysis.aggregate) == (
            section.response,
            "taguchi",
            section.aggregate,
        ):
            return anova_importance(analysis.anova, names)
    estimate = next(
        (item for item in estimates if (item.response, item.estimator) == (section.response, "taguchi")), None
    )
    if estimate is None:
        estimate = estimate_taguchi(section.response)
    return anova_importance(anova(resolved.inner.levels, estimate.aggregate(section.aggregate), names), names)


def optimize_study(study, *, progress=None, executor=None) -> OptimizationResult:
    """Run a study that has an ``[optimize]`` section and return its optimisation.

    A view of :func:`robotol.study.run_study`: the whole study runs once (its estimators and analyses, whose
    Taguchi ANOVA the Sobol cross-check reuses) and this returns ``StudyResult.optimization``; call ``run_study``
    to keep the rest.

    Parameters
    ----------
    study : str, PathLike, StudyFile or ResolvedStudy
        A study file path, or a study already read (:func:`robotol.study.config.loader.read_study`) or resolved
        (:func:`robotol.study.load_study`).
    progress : callable, optional
        ``progress(done, total)`` of the run, in kinematics evaluations.
    executor : concurrent.futures.Executor, optional
        Where the kinematics tasks run (a process pool, a dask client's executor); the results do not depend on it.

    Raises
    ------
    StudyFileError
        A study without an ``[optimize]`` section, or one inconsistent with the rest of the study.
    """
    # Imported here: the pipeline imports this module, so a module-level import would be circular.
    from robotol.study.config.loader import StudyFile, read_study
    from robotol.study.pipeline import run_study

    if not isinstance(study, str | os.PathLike | StudyFile | ResolvedStudy):
        raise StudyFileError(
            f"optimize_study takes a study file path or a StudyFile (or a ResolvedStudy); got {type(study).__name__}"
        )
    if isinstance(study, str | os.PathLike):
        study = read_study(study)
    loaded = study.study if isinstance(study, ResolvedStudy) else study
    if loaded.config.optimize is None:
        raise StudyFileError(f"{loaded.origin}: has no [optimize] section; add one to optimise tolerances")
    optimization = run_study(study, progress=progress, executor=executor).optimization
    if optimization is None:  # run_study runs every [optimize] section: a broken invariant, not bad input
        raise RuntimeError(f"{loaded.origin}: run_study returned no optimisation for an [optimize] section")
    return optimization
