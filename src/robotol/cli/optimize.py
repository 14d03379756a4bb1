"""``robotol optimize study.toml [--format json]``: the cheapest tolerances that meet the study's target.

Runs the study (:func:`robotol.study.run_study`, the pipeline ``robotol run`` also uses) and shows its ``[optimize]``
part, ``StudyResult.optimization``: allocation on the first-order model, a Monte Carlo confirmation, the Pareto
front of cost against S/N, and the Sobol cross-check (ranked against the run's Taguchi ANOVA). Progress goes to
stderr as in ``robotol run``.
Tolerances are printed in user units (degrees for angles, the robot's length unit for lengths).

Exit status 2 with a one-line message for a study without an ``[optimize]`` section, for a target that no
allowed tolerance set meets (the message names the target and the best achievable value), and for a continuous
search that did not converge (its design is never reported as the optimum).

JSON keys: ``tolerances`` {parameter: value}, ``cost``, ``sn_db``, ``rms_error``, ``feasible``,
``confirmed_by_montecarlo`` {``sn_db``, ``samples``, ...}, ``pareto`` [{``cost``, ``sn_db``, ``tolerances``}],
and beside them ``units``, ``names``, ``response``, ``error_unit``, ``target``, ``method``, ``binding_pose``
(``null`` for ``aggregate = "pooled"``), ``largest_error_pose``, ``converged``, ``constraint_active``,
``pose_sn_db``, ``best_sn_db``, ``widenable``, ``widening_limits``, ``contribution``, ``contribution_of``,
``sobol`` and ``ranking``.
"""

from __future__ import annotations

import argparse

from robotol.cli._engine import add_engine_options, study_executor
from robotol.cli._output import add_format_option, print_json
from robotol.errors import InfeasibleTargetError, RobotolError


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``optimize`` subcommand."""
    parser = subparsers.add_parser(
        "optimize",
        help="cheapest tolerances meeting the study's accuracy target ([optimize] section)",
        description="Allocate the cheapest tolerances that meet the [optimize] target of a study file, confirm the "
        "result by Monte Carlo, and give the Pareto front of cost against S/N and a Sobol cross-check.",
    )
    parser.add_argument("study", metavar="study.toml", help="a study file with an [optimize] section")
    add_engine_options(parser)
    add_format_option(parser)
    parser.set_defaults(handler=_run)


def _run(arguments: argparse.Namespace) -> int:
    from robotol.report import progress_for
    from robotol.report.optimize_text import (
        infeasible_message,
        optimization_document,
        optimization_text,
        unconverged_message,
    )
    from robotol.study import load_study, planned_evaluations, read_study
    from robotol.study.optimization import optimize_study
    from robotol.study.pipeline import gains_from_compiled_chain

    # Resolved once: the worker-pool sizing and the run share it.
    resolved = load_study(read_study(arguments.study))
    progress = progress_for()
    try:
        planned = planned_evaluations(resolved)
        compiled = gains_from_compiled_chain(resolved, planned)
        with study_executor(arguments, planned, compiled_chain=compiled) as executor:
            result = optimize_study(resolved, progress=progress, executor=executor)
    finally:
        # Also on Ctrl-C: the bar's line is ended before the interruption is reported.
        progress.close()
    if not result.feasible:
        raise InfeasibleTargetError(infeasible_message(result))
    if not result.allocation.converged:
        raise RobotolError(unconverged_message(result))
    data = optimization_document(result)
    if arguments.format == "json":
        print_json(data)
    else:
        print(optimization_text(result, data))
    return 0
