"""The pipeline of a study: resolve, run every estimator on every response, analyse, collect a typed result.

Public names: ``run_study(path_or_config, *, progress=None, executor=None) -> StudyResult``,
``planned_evaluations(resolved)``, ``memory_budget(resolved) -> bytes``, ``load_study(path_or_config) ->
ResolvedStudy``, ``ProgressCallback``.
"""

from __future__ import annotations

import concurrent.futures
import os
from collections.abc import Callable
from pathlib import Path

import numpy as np

from robotol._version import __version__
from robotol.analysis import anova, guard_zero_error, percent_improvement, predict, response_table
from robotol.analysis.direct_tightening import direct_tightening
from robotol.design.factors import ToleranceCases
from robotol.design.inner import InnerDesign
from robotol.errors import RobotolError
from robotol.evaluate.analytic import analytic_estimate
from robotol.evaluate.analytic_yield import analytic_yield
from robotol.evaluate.budget import DEFAULT_MEMORY_BYTES
from robotol.evaluate.distributions import second_moment
from robotol.evaluate.montecarlo import montecarlo_estimate
from robotol.evaluate.population import PopulationStatistics
from robotol.evaluate.results import AnalyticEstimate, MonteCarloEstimate, TaguchiEstimate
from robotol.evaluate.taguchi import taguchi_estimate
from robotol.kinematics.compiled import COMPILE_AFTER, load_compiled_chain
from robotol.options import PoseAggregate
from robotol.study.config.loader import StudyFile, read_study, study_from_config
from robotol.study.config.schema import StudyConfig
from robotol.study.distribution import deviation_distribution, first_order_distribution
from robotol.study.optimization import (
    optimization_problem,
    optimize_evaluations,
    run_optimization,
    taguchi_importance,
)
from robotol.study.resolve import ResolvedStudy, resolve_study
from robotol.study.result import (
    DesignSummary,
    DeviationSpread,
    FactorSummary,
    PoseSummary,
    SNEstimate,
    StudyAnalysis,
    StudyResult,
    aggregate_sn,
)
from robotol.study.spec_result import SpecResult, spec_response
from robotol.study.workspace import workspace_summary

ProgressCallback = Callable[[int, int], None]
"""Called as ``progress(done, total)`` in kinematics evaluations (forward kinematics or Jacobians)."""


def load_study(path_or_config: str | os.PathLike[str] | StudyConfig | StudyFile | ResolvedStudy) -> ResolvedStudy:
    """Read (if a path), validate and resolve a study (``[optimize]`` included); every problem is a one-line
    ``StudyFileError``.

    A study that is already resolved is returned as it is, so a caller that resolved it once (to size a worker
    pool, say) does not resolve it again.
    """
    if isinstance(path_or_config, ResolvedStudy):
        return path_or_config
    if isinstance(path_or_config, StudyFile):
        study = path_or_config
    elif isinstance(path_or_config, StudyConfig):
        study = study_from_config(path_or_config)
    elif isinstance(path_or_config, str | os.PathLike):
        study = read_study(Path(path_or_config))
    else:
        raise RobotolError(f"run_study takes a study file path or a StudyConfig; got {type(path_or_config).__name__}")
    resolved = resolve_study(study)
    # An [optimize] target that cannot apply (a unit that is not the response's, a yield without a [spec] limit)
    # is refused here, so robotol validate finds it too, not only the run.
    optimization_problem(resolved)
    return resolved


def memory_budget(resolved: ResolvedStudy) -> int:
    """The working-memory budget (bytes) every estimator's ``memory_bytes`` gets: ``[run] memory_mib`` or the
    estimators' default."""
    section = resolved.study.config.run
    if section is None or section.memory_mib is None:
        return DEFAULT_MEMORY_BYTES
    return section.memory_mib * 2**20


def gains_from_compiled_chain(resolved: ResolvedStudy, planned: int) -> bool:
    """Whether a study's run gains from the compiled DH chain: a DH robot and at least
    :data:`robotol.kinematics.compiled.COMPILE_AFTER` planned evaluations."""
    return planned >= COMPILE_AFTER and resolved.robot.convention != "urdf"


def prepare_compiled_chain(resolved: ResolvedStudy, planned: int) -> None:
    """Load the compiled DH chain in this process (when numba is installed and ``ROBOTOL_COMPILED`` is not 0) if
    the study gains from it (:func:`gains_from_compiled_chain`). The numbers are the same either way; the run is
    faster."""
    if gains_from_compiled_chain(resolved, planned):
        load_compiled_chain()


def planned_evaluations(resolved: ResolvedStudy) -> int:
    """The kinematics evaluations a run of ``resolved`` will make (for progress bars)."""
    cases = resolved.inner.cases
    poses = resolved.poses.count
    config = resolved.study.config
    per_response = 0
    if "taguchi" in resolved.estimators:
        per_response += cases * resolved.noise.runs * poses
    montecarlo = config.estimators.montecarlo
    if "montecarlo" in resolved.estimators and montecarlo is not None:
        per_response += cases * montecarlo.samples * poses
    if "analytic" in resolved.estimators:
        per_response += poses
    return per_response * len(resolved.responses) + optimize_evaluations(resolved)


class _Progress:
    """Accumulates the progress of successive estimators into one (done, total) stream."""

    def __init__(self, callback: ProgressCallback | None, total: int) -> None:
        self.callback = callback
        self.total = total
        self.done = 0

    def advance(self, count: int) -> None:
        self.done += count
        if self.callback is not None:
            self.callback(min(self.done, self.total), self.total)

    def partial(self, scale: int) -> Callable[[int, int], None]:
        """A callback for one estimator reporting ``(done, total)`` of its own units, scaled to evaluations."""
        start = self.done

        def report(done: int, total: int) -> None:
            if self.callback is not None:
                self.callback(min(start + done * scale, self.total), self.total)

        return report


def _estimate(
    resolved: ResolvedStudy,
    estimator: str,
    response: str,
    progress: _Progress,
    cases: InnerDesign | ToleranceCases | None = None,
    populations: dict[str, PopulationStatistics] | None = None,
    executor: concurrent.futures.Executor | None = None,
) -> SNEstimate:
    """One estimator's S/N of ``response`` at the inner design's cases (or at the given tolerance ``cases``).

    With ``populations`` given and a ``[spec]`` limit on ``response``, the Monte Carlo pass also counts the
    population against it and stores the statistics there under ``response``.
    """
    config = resolved.study.config
    metric = config.responses.orientation_metric
    robot, poses = resolved.robot, resolved.poses
    cases = resolved.inner if cases is None else cases
    sn_low = sn_high = None
    result: TaguchiEstimate | MonteCarloEstimate | AnalyticEstimate
    if estimator == "taguchi":
        result = taguchi_estimate(
            robot,
            cases,
            poses,
            noise=resolved.noise,
            response=response,
            orientation_metric=metric,
            memory_bytes=memory_budget(resolved),
            executor=executor,
        )
        columns = ", ".join(str(column) for column in resolved.noise.one_based_columns)
        settings = (
            f"outer array {resolved.noise.array.name}, columns {columns}, {resolved.noise.levels}-level noise, "
            f"{resolved.noise.runs} runs per case"
        )
        # The outer array's own levels: E[m^2] is 1 for -t, +t and 2/3 for -t, 0, +t (each column balanced).
        spread = DeviationSpread(
            kind="two-level" if resolved.noise.levels == 2 else "three-level",
            k=None,
            second_moment=float(np.mean(np.square(resolved.noise.multipliers))),
        )
        progress.advance(result.evaluations)
    elif estimator == "montecarlo":
        section = config.estimators.montecarlo
        assert section is not None, "the Monte Carlo estimator runs only for a study with [estimators.montecarlo]"
        limit = resolved.spec_limit(response) if populations is not None else None
        result = montecarlo_estimate(
            robot,
            cases,
            poses,
            samples=section.samples,
            distribution=section.distribution,
            k=section.k,
            seed=section.seed,
            common_random_numbers=section.common_random_numbers,
            response=response,
            orientation_metric=metric,
            confidence=section.confidence,
            memory_bytes=memory_budget(resolved),
            progress=progress.partial(1),
            limit=None if limit is None else limit.limit,
            spec_poses=None if limit is None else limit.spec_poses,
            executor=executor,
        )
        if limit is not None and populations is not None and result.population is not None:
            populations[response] = result.population
        sn_low, sn_high = result.sn_low, result.sn_high
        draws = "common random numbers" if section.common_random_numbers else "independent draws per case"
        settings = (
            f"{section.samples} samples per case, {_spread(section.distribution, section.k)}, {draws}, "
            f"seed {section.seed}, {section.confidence:.0%} interval"
        )
        spread = _distribution_spread(section.distribution, section.k)
        progress.done += result.evaluations
    else:
        # Also without [estimators.analytic]: the tightening screen evaluates sets analytically (a common scale of
        # every deviation does not change how it ranks them).
        deviations = first_order_distribution(config)
        distribution, k = deviations.distribution, deviations.k
        result = analytic_estimate(
            robot,
            cases,
            poses,
            distribution=distribution,
            k=k,
            response=response,
            orientation_metric=metric,
            memory_bytes=memory_budget(resolved),
        )
        settings = f"first-order propagation, deviations {_spread(distribution, k)}"
        spread = _distribution_spread(distribution, k)
        progress.advance(result.evaluations)
    return SNEstimate(
        estimator=estimator,
        response=response,
        unit=result.unit,
        orientation_metric=result.orientation_metric,
        sn=np.asarray(result.sn),
        mean_square=np.asarray(result.mean_square),
        sn_low=None if sn_low is None else np.asarray(sn_low),
        sn_high=None if sn_high is None else np.asarray(sn_high),
        evaluations=int(result.evaluations),
        evaluation_kind=result.evaluation_kind,
        settings=settings,
        spread=spread,
    )


def _spread(distribution: str, k: float) -> str:
    """The deviations' distribution in words, for an estimator's settings."""
    return "uniform on +-tolerance" if distribution == "uniform" else f"{distribution}, sigma = tolerance / {k:g}"


def _distribution_spread(distribution: str, k: float) -> DeviationSpread:
    """A Monte Carlo or analytic estimator's deviations, with E[m^2] from :func:`robotol.evaluate.second_moment`."""
    uses_k = distribution != "uniform"
    return DeviationSpread(
        kind=distribution, k=float(k) if uses_k else None, second_moment=second_moment(distribution, k)
    )


class _DirectSets:
    """Evaluates tolerance sets of one response directly (for the tightening choices), each set once per estimator."""

    def __init__(self, resolved: ResolvedStudy, response: str, aggregate: PoseAggregate, executor=None) -> None:
        self.executor = executor
        self.resolved = resolved
        self.response = response
        self.aggregate = aggregate

    def __call__(self, estimator: str, levels: np.ndarray) -> tuple[np.ndarray, int]:
        factors = self.resolved.factors
        tolerances = np.column_stack(
            [np.asarray(factor.tolerances)[levels[:, column]] for column, factor in enumerate(factors)]
        )
        cases = ToleranceCases(tuple(factor.parameter for factor in factors), tolerances)
        estimate = _estimate(self.resolved, estimator, self.response, _Progress(None, 0), cases, executor=self.executor)
        return aggregate_sn(estimate.sn, estimate.mean_square, self.aggregate), estimate.evaluations


def _analyse(
    resolved: ResolvedStudy, estimate: SNEstimate, estimates: tuple[SNEstimate, ...], executor=None
) -> StudyAnalysis:
    config = resolved.study.config
    plan = resolved.analysis_plan(estimate.response)
    analysis = plan.settings
    levels = resolved.inner.levels
    names = resolved.factor_names
    sn = estimate.aggregate(analysis.aggregate)
    if not np.all(np.isfinite(sn)):
        bad = int(np.flatnonzero(~np.isfinite(sn))[0]) + 1
        raise resolved.study.error(
            ("responses", "measure"),
            f"the {estimate.response} S/N of case {bad} ({estimate.estimator}) is not finite: the {estimate.response} "
            "error is exactly zero there (no factor moves it); remove that response or add a factor that affects it",
        )
    interactions = [list(pair) for pair in plan.interactions]
    table = response_table(levels, sn, names)
    variance = anova(levels, sn, names, interactions, pool=list(analysis.pool), auto_pool=analysis.auto_pool)
    variance = guard_zero_error(variance, sn)
    improvement = percent_improvement(sn, plan.reference_case)
    terms = list(variance.significant_terms())
    if not terms:
        terms = [row.term for row in variance.term_rows if not row.pooled and row.term is not None]
    best = np.array([line.best_level for line in table.factors], dtype=int)
    prediction = predict(levels, sn, names, terms, best)
    montecarlo = config.estimators.montecarlo
    same_response = [item for item in estimates if item.response == estimate.response]
    tightening, basis = direct_tightening(
        resolved.factors,
        levels,
        {item.estimator: item.aggregate(analysis.aggregate) for item in same_response},
        chooser=estimate.estimator,
        estimators=resolved.estimators,
        evaluate=_DirectSets(resolved, estimate.response, analysis.aggregate, executor),
        montecarlo_cost=None if montecarlo is None else montecarlo.samples * resolved.poses.count,
        predict=lambda settings: predict(levels, sn, names, terms, settings).predicted,
        best_levels=best,
        tie_tolerance=analysis.tie_tolerance_db,
    )
    return StudyAnalysis(
        response=estimate.response,
        estimator=estimate.estimator,
        aggregate=analysis.aggregate,
        sn=np.asarray(sn),
        response_table=table,
        anova=variance,
        improvement=improvement,
        tightening=tightening,
        prediction=prediction,
        tightening_basis=basis,
    )


def _summaries(resolved: ResolvedStudy) -> tuple[tuple[FactorSummary, ...], PoseSummary, DesignSummary]:
    robot = resolved.robot
    factors = tuple(
        FactorSummary(
            name=factor.name,
            parameter=factor.parameter,
            unit="deg" if factor.is_angle else robot.length_unit,
            tolerances=tuple(float(value) for value in factor.user_tolerances),
        )
        for factor in resolved.factors
    )
    joints = np.array(resolved.poses.joints, dtype=float)
    revolute = ~robot.prismatic
    joints[:, revolute] = np.degrees(joints[:, revolute])
    poses = PoseSummary(
        names=tuple(resolved.poses.names),
        sources=resolved.pose_sources,
        joints=joints,
        position=np.array(resolved.poses.position),
        rpy_deg=resolved.nominal_rpy_deg,
        rpy_inflation=resolved.rpy_inflation,
    )
    tolerances = np.array(resolved.inner.tolerances, dtype=float)
    for column, factor in enumerate(resolved.factors):
        if factor.is_angle:
            tolerances[:, column] = np.degrees(tolerances[:, column])
    design = DesignSummary(
        inner_array=resolved.inner.array.name,
        inner_columns=tuple(resolved.inner.one_based_columns),
        levels=np.array(resolved.inner.levels, dtype=int),
        tolerances=tolerances,
        outer_array=resolved.noise.array.name,
        outer_columns=tuple(resolved.noise.one_based_columns),
        outer_levels=int(resolved.noise.levels),
        outer_runs=int(resolved.noise.runs),
        **_alias_summary(resolved),
    )
    return factors, poses, design


def _alias_summary(resolved: ResolvedStudy) -> dict:
    """DesignSummary's alias fields from the resolved inner placement (robotol.design.resolution)."""
    placement = resolved.inner_placement
    if placement is None:
        return {}
    return {
        "inner_aliases": placement.aliases,
        "inner_resolution": placement.resolution,
        "inner_duplicate_runs": placement.duplicate_runs,
        "inner_placement": placement.method,
    }


def run_study(
    path_or_config: str | os.PathLike[str] | StudyConfig | StudyFile | ResolvedStudy,
    *,
    progress: ProgressCallback | None = None,
    executor: concurrent.futures.Executor | None = None,
) -> StudyResult:
    """Run a whole study: every estimator on every response, the analysis of each, and ``[optimize]``.

    Parameters
    ----------
    path_or_config : path, StudyConfig, StudyFile or ResolvedStudy
        A study file, or a config built in Python (relative robot files resolve against the working directory),
        or a study :func:`load_study` already resolved.
    progress : callable, optional
        Called as ``progress(done, total)``, in kinematics evaluations, as the work proceeds.
    executor : concurrent.futures.Executor, optional
        Where the kinematics tasks run: a ``ProcessPoolExecutor``, a dask.distributed ``Client.get_executor()``,
        any standard executor. The results are bit-identical to the serial run (:mod:`robotol.evaluate.engine`).

    Raises
    ------
    RobotolError
        Any problem of the study (one line, naming the file, key and value).
    """
    resolved = load_study(path_or_config)
    # The optimisation problem is built first: a target that cannot apply is refused before the long run.
    problem = optimization_problem(resolved)
    planned = planned_evaluations(resolved)
    tracker = _Progress(progress, planned)
    if executor is None or isinstance(executor, concurrent.futures.ProcessPoolExecutor):
        # Here, and before a process pool forks its workers, which then inherit it. (Remote workers load it
        # themselves: robotol.evaluate.worker.)
        prepare_compiled_chain(resolved, planned)
    populations: dict[str, PopulationStatistics] = {}
    estimates = tuple(
        _estimate(resolved, estimator, response, tracker, populations=populations, executor=executor)
        for response in resolved.responses
        for estimator in resolved.estimators
    )
    analyses = tuple(_analyse(resolved, estimate, estimates, executor) for estimate in estimates)
    optimization = None
    if problem is not None:
        importance = taguchi_importance(
            resolved,
            problem,
            estimates,
            analyses,
            lambda response: _estimate(resolved, "taguchi", response, tracker, executor=executor),
        )
        optimization = run_optimization(
            resolved,
            problem,
            importance,
            memory_bytes=memory_budget(resolved),
            progress=tracker.partial(1),
            executor=executor,
        )
        tracker.advance(_optimization_evaluations(optimization))
    factors, poses, design = _summaries(resolved)
    config = resolved.study.config
    montecarlo = config.estimators.montecarlo
    return StudyResult(
        config=config,
        origin=resolved.study.origin,
        sha256=resolved.study.sha256,
        robotol_version=__version__,
        seed=None if montecarlo is None else montecarlo.seed,
        robot_name=resolved.robot.name,
        robot_source=resolved.robot.source,
        length_unit=resolved.robot.length_unit,
        factors=factors,
        poses=poses,
        design=design,
        estimates=estimates,
        analyses=analyses,
        primary_estimator=resolved.analysis_estimator,
        spec=_spec(resolved, populations),
        workspace=workspace_summary(resolved, estimates) if resolved.pose_sets else None,
        identifiability=resolved.identifiability,
        optimization=optimization,
    )


def _optimization_evaluations(optimization) -> int:
    """The kinematics evaluations of the confirmation and the Sobol indices (for progress)."""
    confirmation = 0 if optimization.confirmation is None else optimization.confirmation.evaluations
    sobol = 0 if optimization.sobol is None else optimization.sobol.evaluations
    return confirmation + sobol


def _spec(resolved: ResolvedStudy, populations: dict[str, PopulationStatistics]) -> SpecResult | None:
    """The cases' yield against ``[spec]``: the Monte Carlo populations beside the first-order yield per pose.

    The first-order yield uses the Monte Carlo deviations' distribution and k, so the two figures are comparable.
    """
    if not resolved.spec_limits:
        return None
    deviations = deviation_distribution(resolved.study.config)
    responses = []
    for limit in resolved.spec_limits:
        first_order = analytic_yield(
            resolved.robot,
            resolved.inner,
            resolved.poses,
            limit.limit,
            distribution=deviations.distribution,
            k=deviations.k,
            response=limit.response,
            orientation_metric=resolved.study.config.responses.orientation_metric,
        )
        responses.append(spec_response(limit, populations[limit.response], first_order, resolved.poses.names))
    return SpecResult(tuple(responses))
