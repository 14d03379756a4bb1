"""The result of ``robotol optimize`` for people and programs: its JSON document (user units) and terminal text.

Tolerances are in user units: degrees for angles, the robot's length unit for lengths.

Public names: ``optimization_document(result) -> dict`` (the JSON document; keys in :mod:`robotol.cli.optimize`),
``optimization_text(result, document) -> str``, ``infeasible_message(result) -> str`` (the one-line error for a
target that no allowed tolerance set meets: the target and the best achievable value), ``unconverged_message(result)
-> str`` (the one-line error for a continuous search that did not converge), ``optimization_lines(result) ->
tuple[str, ...]`` (the short account of the study report's section on ``[optimize]``).
"""

from __future__ import annotations

import math
from typing import Any

from robotol.optimize.run import OptimizationResult
from robotol.optimize.yield_target import YieldAllocation
from robotol.report.format import format_number


def _by_factor(result: OptimizationResult, values) -> dict[str, float]:
    return {factor.parameter: float(value) for factor, value in zip(result.factors, values, strict=True)}


def _yield_target_text(result: OptimizationResult, found: YieldAllocation) -> str:
    target = found.target
    where = "at the worst spec pose" if target.reading == "worst-pose" else "at every spec pose at once"
    return (
        f"min_yield = {target.min_yield:g} ({result.allocation.response} error within {target.shown_limit:g} "
        f"{target.shown_unit} {where}, first order)"
    )


def _target_text(result: OptimizationResult) -> str:
    if result.yield_allocation is not None:
        return _yield_target_text(result, result.yield_allocation)
    target = result.allocation.target
    where = "at every pose" if target.aggregate == "worst" else "of the mean square pooled over the poses"
    if target.kind == "min_sn_db":
        return f"min_sn_db = {target.value:g} dB ({result.allocation.response} S/N {where})"
    return f"max_rms_error = {target.value:g} {result.allocation.unit} ({result.allocation.response} error {where})"


def infeasible_message(result: OptimizationResult) -> str:
    """The one-line message for a target no allowed tolerance set meets (best achievable: every tolerance tightest)."""
    allocation = result.allocation
    if result.yield_allocation is not None:
        return (
            f"target {_target_text(result)} cannot be met: the best achievable first-order yield is "
            f"{result.yield_allocation.best_yield:.6g} with every tolerance at its tightest"
        )
    best_rms = 10.0 ** (-allocation.best_sn_db / 20.0)
    return (
        f"target {_target_text(result)} cannot be met: the best achievable is {allocation.best_sn_db:.4g} dB "
        f"(RMS error {best_rms:.4g} {allocation.unit}) with every tolerance at its tightest"
    )


def unconverged_message(result: OptimizationResult) -> str:
    """The one-line message for a continuous search none of whose starts converged to the design it found."""
    allocation = result.allocation
    return (
        f"the continuous search for target {_target_text(result)} did not converge ({allocation.solver_message}): "
        f"its best design (cost {format_number(allocation.cost)}) meets the target but is not shown to be the "
        'cheapest; check the cost coefficients\' scale, or give grades and use method = "exhaustive"'
    )


def _share_of(result: OptimizationResult) -> str:
    """What the share column is a share of."""
    if result.allocation.target.aggregate == "worst":
        return "the binding pose's mean square"
    return "the mean square pooled over the poses"


def optimization_document(result: OptimizationResult) -> dict[str, Any]:
    """The JSON document of an optimisation result (user units)."""
    allocation = result.allocation
    poses_names = result.pose_names
    units = result.tolerance_units
    confirmation = result.confirmation
    data: dict[str, Any] = {
        "tolerances": result.user_tolerances,
        "cost": allocation.cost,
        "sn_db": allocation.sn_db,
        "rms_error": allocation.rms_error,
        "feasible": allocation.feasible,
        "confirmed_by_montecarlo": None
        if confirmation is None
        else {
            "sn_db": confirmation.sn_db,
            "samples": confirmation.samples,
            "rms_error": confirmation.rms_error,
            "meets_target": confirmation.meets_target,
            "pose_sn_db": dict(zip(poses_names, confirmation.pose_sn_db.tolist(), strict=True)),
            "pose_sn_interval": {
                name: [low, high]
                for name, low, high in zip(
                    poses_names, confirmation.pose_sn_low.tolist(), confirmation.pose_sn_high.tolist(), strict=True
                )
            },
            "distribution": result.settings.distribution,
            "k": result.settings.k,
            "seed": confirmation.seed,
            "evaluations": confirmation.evaluations,
        },
        "pareto": [
            {"cost": float(cost), "sn_db": float(sn), "tolerances": result.in_user_units(tolerances)}
            for cost, sn, tolerances in zip(
                allocation.pareto.cost, allocation.pareto.sn_db, allocation.pareto.tolerances, strict=True
            )
        ],
        "units": units,
        "names": {factor.parameter: factor.name for factor in result.factors},
        "response": allocation.response,
        "error_unit": allocation.unit,
        "target": {
            "kind": allocation.target.kind,
            "value": allocation.target.value,
            "aggregate": allocation.target.aggregate,
            "sn_db": allocation.target.sn_db,
            "rms_error": allocation.target.rms_error,
        },
        "method": allocation.method,
        "evaluated": allocation.evaluated,
        "binding_pose": poses_names[allocation.limiting_pose] if allocation.target.aggregate == "worst" else None,
        "largest_error_pose": poses_names[allocation.limiting_pose],
        "converged": allocation.converged,
        "constraint_active": allocation.constraint_active,
        "pose_sn_db": dict(zip(poses_names, allocation.pose_sn_db.tolist(), strict=True)),
        "best_sn_db": allocation.best_sn_db,
        "widenable": list(allocation.widenable),
        "no_effect": list(allocation.no_effect),
        "widening_limits": result.in_user_units(allocation.widening_limits),
        "contribution": _by_factor(result, allocation.contribution),
        "contribution_of": _share_of(result),
    }
    if result.yield_allocation is not None:
        data["yield"] = _yield_document(result, result.yield_allocation)
    if result.sobol is not None:
        data["sobol"] = {
            "first_order": _by_factor(result, result.sobol.first_order_mean),
            "total": _by_factor(result, result.sobol.total_mean),
            "samples": result.sobol.samples,
            "evaluations": result.sobol.evaluations,
            "seed": result.settings.sobol_seed,
        }
    if result.ranking is not None:
        ranking = result.ranking
        data["ranking"] = {
            "anova_ss": _by_factor(result, ranking.anova),
            "sobol_rank": {name: int(rank) for name, rank in zip(ranking.parameters, ranking.sobol_rank, strict=True)},
            "anova_rank": {name: int(rank) for name, rank in zip(ranking.parameters, ranking.anova_rank, strict=True)},
            "kendall_tau": ranking.tau,
            "p_value": ranking.p_value,
            "most_significant_sobol": ranking.most_significant_sobol,
            "most_significant_anova": ranking.most_significant_anova,
            "agree_on_most_significant": ranking.agree_on_most_significant,
        }
    return data


def _yield_document(result: OptimizationResult, found: YieldAllocation) -> dict[str, Any]:
    target = found.target
    confirmation = result.yield_confirmation
    spec_names = [name for name, used in zip(result.pose_names, target.spec_poses, strict=True) if used]
    return {
        "min_yield": target.min_yield,
        "at": target.reading,
        "limit": target.shown_limit,
        "unit": target.shown_unit,
        "poses": spec_names,
        "first_order_yield": found.first_order_yield,
        "first_order_pose_yield": {name: float(found.pose_yield[result.pose_names.index(name)]) for name in spec_names},
        "best_first_order_yield": found.best_yield,
        "rms_ceiling": found.rms_ceiling,
        "allocations_solved": found.allocations,
        "montecarlo": None
        if confirmation is None
        else {
            "yield": confirmation.yield_fraction,
            "yield_low": confirmation.yield_low,
            "yield_high": confirmation.yield_high,
            "every_pose_yield": confirmation.every_pose_yield,
            "pose_yield": {name: float(confirmation.pose_yield[result.pose_names.index(name)]) for name in spec_names},
            "samples": confirmation.samples,
            "confidence": confirmation.confidence,
            "status": confirmation.status,
        },
    }


def _yield_lines(result: OptimizationResult, found: YieldAllocation) -> list[str]:
    target = found.target
    lines = [
        f"yield (first order): {found.first_order_yield:.6g} "
        f"({'worst spec pose' if target.reading == 'worst-pose' else 'every spec pose at once, Bonferroni bound'}); "
        f"the cheapest set on the mean-square optimal path ({found.allocations} allocations searched)",
    ]
    confirmation = result.yield_confirmation
    if confirmation is not None:
        level = f"{100 * confirmation.confidence:g} %"
        judged = "worst spec pose" if target.reading == "worst-pose" else "every spec pose at once"
        head = (
            f"yield (Monte Carlo, {confirmation.samples} robots, {judged}): {confirmation.yield_fraction:.6g}, "
            f"{level} interval [{confirmation.yield_low:.6g}, {confirmation.yield_high:.6g}]"
        )
        if confirmation.status == "confirmed":
            lines.append(head + f": confirms min_yield {target.min_yield:g}")
        elif confirmation.status == "consistent":
            lines.append(
                head + f": contains min_yield {target.min_yield:g}, so neither confirmed nor refuted at this sample "
                "count (more [optimize.montecarlo] samples narrow it)"
            )
        else:
            lines.append(
                head + f": MISSES min_yield {target.min_yield:g} (the whole interval lies below it): the first-order "
                "yield is optimistic here; tighten the target or use the Monte Carlo yield"
            )
    return lines


_POSE_AGGREGATE = {"worst": "worst over poses", "pooled": "pooled over poses"}


def _method_text(result: OptimizationResult) -> str:
    allocation = result.allocation
    if allocation.method == "continuous":
        return f"continuous ({allocation.evaluated} tolerance sets evaluated)"
    # Say plainly that only the grades were searched: nothing between them was tried.
    return f"exhaustive over the grades only ({allocation.evaluated} tolerance sets evaluated)"


def optimization_text(result: OptimizationResult, data: dict[str, Any]) -> str:
    """Target, method, the tolerance table, cost, S/N (first order and Monte Carlo), Pareto front, Sobol, ranking."""
    allocation = result.allocation
    lines = [
        f"target: {_target_text(result)}",
        f"method: {_method_text(result)}",
        "",
        f"{'factor':<10} {'name':<8} {'tolerance':>12} {'unit':<5} {'share':>7} {'widen to':>12}  widenable",
    ]
    for factor in result.factors:
        parameter = factor.parameter
        limit = data["widening_limits"][parameter]
        advice = (
            "yes" if parameter in allocation.widenable else "no effect" if parameter in allocation.no_effect else ""
        )
        lines.append(
            f"{parameter:<10} {factor.name:<8} {format_number(data['tolerances'][parameter]):>12} "
            f"{data['units'][parameter]:<5} {format_number(100.0 * data['contribution'][parameter], 3):>6}% "
            f"{'any' if math.isinf(limit) else format_number(limit):>12}  "
            f"{advice}"
        )
    pose = data["largest_error_pose"]
    where = f"binding pose {pose}" if allocation.target.aggregate == "worst" else f"largest error at pose {pose}"
    lines += [
        f"(share: of {data['contribution_of']})",
        "",
        f"cost: {format_number(allocation.cost)}",
        f"S/N (first order): {format_number(allocation.sn_db)} dB, RMS error {format_number(allocation.rms_error)} "
        f"{allocation.unit}; {where}",
    ]
    if result.yield_allocation is not None:
        lines += _yield_lines(result, result.yield_allocation)
    if result.confirmation is not None:
        confirmation = result.confirmation
        lines.append(
            f"S/N (Monte Carlo, {confirmation.samples} samples per pose): {format_number(confirmation.sn_db)} dB, "
            f"RMS error {format_number(confirmation.rms_error)} {allocation.unit}"
            + (
                ""
                if confirmation.meets_target or result.yield_allocation is not None
                else "  (does not meet the target: the first-order optimum lies on the target, so the Monte Carlo "
                "sampling error and the error's nonlinearity can put it on either side)"
            )
        )
    lines.append(
        f"Pareto front: {allocation.pareto.points} designs from cost {format_number(allocation.pareto.cost[0])} "
        f"({format_number(allocation.pareto.sn_db[0])} dB) to {format_number(allocation.pareto.cost[-1])} "
        f"({format_number(allocation.pareto.sn_db[-1])} dB)"
    )
    if result.sobol is not None:
        totals = ", ".join(f"{name} {format_number(value, 3)}" for name, value in data["sobol"]["total"].items())
        lines.append(f"Sobol total indices: {totals}")
    if result.ranking is not None:
        ranking = result.ranking
        lines.append(
            f"rank agreement with the Taguchi ANOVA (its S/N {_POSE_AGGREGATE[result.allocation.target.aggregate]}, "
            f"as the target): Kendall tau {format_number(ranking.tau, 3)}; most significant "
            f"{ranking.most_significant_sobol} (Sobol), {ranking.most_significant_anova} (ANOVA)"
        )
    return "\n".join(lines)


def optimization_lines(result: OptimizationResult) -> tuple[str, ...]:
    """The study report's account of an optimisation: target, method, the tolerances, cost and S/N, or why none.

    An infeasible target or an unconverged search is stated with the one-line message ``robotol optimize`` exits
    with; the chosen tolerances are then not an answer and are not listed.
    """
    lines = [f"Target: {_target_text(result)}.", f"Method: {_method_text(result)}."]
    if not result.feasible:
        return (*lines, f"No answer: {infeasible_message(result)}.")
    allocation = result.allocation
    if not allocation.converged:
        return (*lines, f"No answer: {unconverged_message(result)}.")
    units = result.tolerance_units
    chosen = result.user_tolerances
    names = {factor.parameter: factor.name for factor in result.factors}
    tolerances = ", ".join(
        f"{parameter}{'' if names[parameter] == parameter else f' ({names[parameter]})'} "
        f"{format_number(value)} {units[parameter]}"
        for parameter, value in chosen.items()
    )
    lines += [
        f"Cheapest tolerances: {tolerances}; cost {format_number(allocation.cost)}.",
        f"S/N (first order): {format_number(allocation.sn_db)} dB, RMS error {format_number(allocation.rms_error)} "
        f"{allocation.unit}.",
    ]
    if result.yield_allocation is not None:
        lines += [line[:1].upper() + line[1:] + "." for line in _yield_lines(result, result.yield_allocation)]
    if result.confirmation is not None:
        confirmation = result.confirmation
        verdict = (
            ""
            if result.yield_allocation is not None
            else ("; meets the target" if confirmation.meets_target else "; does not meet the target")
        )
        lines.append(
            f"S/N (Monte Carlo, {confirmation.samples} samples per pose): {format_number(confirmation.sn_db)} dB"
            f"{verdict}."
        )
    if allocation.widenable:
        widenable = ", ".join(allocation.widenable)
        lines.append(f"Could be widened at no loss: {widenable} (robotol optimize says how far).")
    lines.append("robotol optimize shows the whole result (shares, widening limits, Sobol indices and their ranking).")
    return tuple(lines)
