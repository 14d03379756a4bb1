"""The inner design's alias structure in words: the report's design lines and the findings it warrants.

Public names: ``alias_lines(result)``, ``design_findings(result)``, ``lenth_reason(anova)``.
"""

from __future__ import annotations

from robotol.analysis import AnovaResult
from robotol.study.result import StudyResult

_PLACEMENT = {
    "exact": "placed by the exact search for the fewest aliasings (robotol.design.resolution)",
    "greedy": "placed greedily (too many column subsets for the exact search)",
    "assignment": "placed by the assignment search on this array (non-regular: aliasing not minimised)",
    "given": "columns as given in design.inner.columns",
    "smallest": "the smallest fitting array (choose_array)",
    "full-factorial": "full factorial",
}


def _roman(resolution: int | None) -> str:
    return {3: "III", 4: "IV", 5: "V"}.get(resolution, f"{resolution}") if resolution is not None else ""


def lenth_reason(anova: AnovaResult) -> str:
    """Why an ANOVA is judged by Lenth's method: a saturated design, or an error that is exactly zero."""
    return "Zero error (no F test)" if anova.zero_error else "Saturated design"


def alias_lines(result: StudyResult) -> list[str]:
    """Lines for the design section: how the columns were chosen, resolution, repeated runs, the aliases."""
    design = result.design
    if not design.inner_placement:
        return []
    parts = [_PLACEMENT.get(design.inner_placement, design.inner_placement)]
    if design.inner_resolution is not None:
        parts.append(f"resolution {_roman(design.inner_resolution)}")
    parts.append(
        f"{design.inner_duplicate_runs} repeated cases" if design.inner_duplicate_runs else "every case distinct"
    )
    lines = ["Inner placement: " + "; ".join(parts)]
    if design.inner_aliases:
        aliased = "; ".join(f"{alias.effect} = {', '.join(alias.aliased_with)}" for alias in design.inner_aliases)
        lines.append(f"Aliases (unrequested two-factor interactions confounded with each effect): {aliased}")
    else:
        lines.append("Aliases: no main effect or requested interaction is aliased with a two-factor interaction")
    return lines


def design_findings(result: StudyResult) -> list[str]:
    """Warnings about the inner design and significant effects that may be an aliased interaction's."""
    design = result.design
    lines = []
    if design.inner_duplicate_runs:
        lines.append(
            f"The inner design repeats {design.inner_duplicate_runs} of its {design.cases} cases: the repeats add no "
            "information and their scatter, the ANOVA's pure error, is zero in a simulation, which inflates F; "
            "remove design.inner.columns to let robotol place the factors."
        )
    main_aliased = [alias for alias in design.inner_aliases if len(alias.factors) == 1]
    if design.inner_placement == "given" and main_aliased:
        lines.append(
            "The given design.inner.columns alias main effects with two-factor interactions ("
            + "; ".join(f"{alias.effect} with {', '.join(alias.aliased_with)}" for alias in main_aliased)
            + "): remove the columns key to get a placement without that (resolution IV) where the array allows."
        )
    aliases = {alias.factors: alias.aliased_with for alias in design.inner_aliases}
    for response in result.responses:
        analysis = result.analysis(response)
        if analysis.anova.zero_error:
            judged = analysis.anova.significance_method == "lenth"
            lines.append(
                f"{response.capitalize()} ANOVA: the error is zero to rounding, so no F test is possible; "
                + ("significance is judged by Lenth's method." if judged else "none given.")
            )
        # Main effects only: a requested interaction's aliases (2fi with 2fi) are in the design section already.
        for term in analysis.anova.significant_terms():
            partners_of = aliases.get(term.factors) if term.is_main_effect else None
            if partners_of:
                partners = ", ".join(partners_of)
                which = "that interaction's" if len(partners_of) == 1 else "those interactions'"
                lines.append(f"{term.name} is aliased with {partners}: its {response} effect may be {which}.")
    return lines
