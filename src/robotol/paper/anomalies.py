"""The paper's anomalies (docs/paper.md, anomalies 1-7), each with evidence computed from robotol's results.

Every function takes the comparison pieces built by :mod:`robotol.paper.reproduce` and returns an
:class:`~robotol.paper.comparison.Anomaly` whose numbers are computed here, from robotol's S/N values and ANOVAs
and the printed values; the prose only states what the numbers show. No number of the evidence is a constant
except the paper's printed values.

Public names: ``table1_case13``, ``table2_link_symmetry``, ``table3_irregularities``, ``table4_running_sum``,
``table5_f_value``, ``table6_unreproducible``, ``three_sigma_wording``, ``ANOMALY_COUNT``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from robotol.analysis import AnovaResult, anova
from robotol.paper.comparison import (
    Anomaly,
    AnovaTableComparison,
    CaseTableComparison,
    ImprovementComparison,
    Quantity,
    Series,
)
from robotol.paper.printed import TABLE_2, PrintedCaseTable

ANOMALY_COUNT = 7
SS_UNIT = "dB^2"  # sums of squares of S/N values in dB

# 20 log10 2: doubling every tolerance doubles every first-order error, so the S/N falls by this much.
_DOUBLING_DB = 20.0 * math.log10(2.0)


def _levels(printed: PrintedCaseTable) -> np.ndarray:
    # 0 = tight, 1 = loose: the two tolerances of each factor, read from the printed table itself.
    return (printed.tolerances > printed.tolerances.min(axis=0)).astype(int)


def _case_index(printed: PrintedCaseTable) -> tuple[str, ...]:
    return tuple(str(case) for case in printed.case_numbers)


def _percent(value: float, reference: float) -> float:
    return (value - reference) / reference * 100.0


def _main_effects(printed: PrintedCaseTable, values: np.ndarray, **options) -> AnovaResult:
    return anova(_levels(printed), np.asarray(values, dtype=float), printed.factors, **options)


def _first_order_fit_residual(tolerances: np.ndarray, sn: np.ndarray) -> np.ndarray:
    """S/N minus the best fit of ``-10 log10(sum_i c_i t_i^2)`` (dB), shape (cases,).

    The fit is linear least squares on the mean squares ``10^(-sn/10)`` against the squared tolerances, the form any
    first-order geometry gives a strength-2 outer array.
    """
    mean_square = 10.0 ** (-np.asarray(sn, dtype=float) / 10.0)
    design = np.asarray(tolerances, dtype=float) ** 2
    coefficients, *_ = np.linalg.lstsq(design / mean_square[:, None], np.ones_like(mean_square), rcond=None)
    fitted = design @ coefficients
    return -10.0 * np.log10(mean_square) + 10.0 * np.log10(fitted)


def table1_case13(table1: CaseTableComparison, case13: ImprovementComparison) -> Anomaly:
    """Item 1: Table 1 case 13's Taguchi S/N (printed 23.32) and the 22.41 % built on it; cases 8 and 12."""
    printed = table1.printed
    index = 12
    others = np.delete(np.abs(table1.taguchi_difference), index)
    boundary = 19.295  # the value at which 19.29 / 19.30 rounding flips (printed 19.29 for cases 8 and 12)
    quantities = [
        Quantity(
            "case13_taguchi", "case 13 Taguchi S/N", float(table1.taguchi_sn[index]), printed.taguchi_sn[index], "dB"
        ),
        Quantity(
            "case13_montecarlo",
            "case 13 Monte Carlo S/N",
            float(table1.montecarlo_sn[index]),
            printed.montecarlo_sn[index],
            "dB",
        ),
        Quantity(
            "case13_difference",
            "case 13: robotol Taguchi - printed Taguchi",
            float(table1.taguchi_difference[index]),
            None,
            "dB",
        ),
        Quantity(
            "other_cases_max_difference",
            "largest |robotol Taguchi - printed Taguchi| over the other 15 cases",
            float(others.max()),
            None,
            "dB",
        ),
        Quantity(
            "improvement_from_printed_23_32",
            "the paper's formula on the printed 23.32 and 19.05",
            _percent(printed.taguchi_sn[index], printed.taguchi_sn[15]),
            case13.printed.percent,
            "%",
        ),
        Quantity(
            "improvement_case13",
            "Choice 2 (case 13) from robotol's Taguchi S/N",
            case13.percent,
            case13.printed.percent,
            "%",
        ),
    ]
    for case in (8, 12):
        value = float(table1.taguchi_sn[case - 1])
        quantities.append(
            Quantity(
                f"case{case}_distance_to_rounding_boundary",
                f"case {case}: robotol Taguchi S/N {value:.4f} dB minus the 19.295 rounding boundary",
                value - boundary,
                None,
                "dB",
            )
        )
    return Anomaly(
        number=1,
        table="1",
        title="Table 1, case 13",
        summary=(
            f"Table 1 prints case 13's Taguchi S/N as 23.32 dB; robotol computes {table1.taguchi_sn[index]:.2f} dB "
            f"(its Monte Carlo {table1.montecarlo_sn[index]:.2f} dB, the paper's 23.49 dB), so the text's 22.41 % "
            f"improvement becomes {case13.percent:.2f} %."
        ),
        explanation=(
            "Every other case agrees to the printed two decimals; case 13 alone is off by about 0.19 dB, and the "
            "paper's own Monte Carlo column sits beside robotol's value, not the printed one. The 22.41 % of "
            "Choice 2 is the formula applied to the misprinted 23.32. Cases 8 and 12 (printed 19.29) lie within a "
            "few thousandths of a dB of the 19.295 rounding boundary, so either rounding is an honest print."
        ),
        quantities=tuple(quantities),
        series=(Series("taguchi_difference", "robotol Taguchi - printed Taguchi", table1.taguchi_difference, "dB"),),
        index_label="case",
        index=_case_index(printed),
    )


def table2_link_symmetry(table1: CaseTableComparison, table2: AnovaTableComparison) -> Anomaly:
    """Item 2: Table 2's SS(L1) != SS(L2), impossible since the two links enter symmetrically."""
    printed = table2.printed
    first, second = printed.row("L1"), printed.row("L2")
    from_printed = _main_effects(table1.printed, table1.printed.taguchi_sn)
    # Cases 5-8 (L2 loose) and 9-12 (L1 loose) swap the two link tolerances with everything else equal.
    swap = np.abs(table1.taguchi_sn[4:8] - table1.taguchi_sn[8:12])
    computed_gap = float(table2.ss[first] - table2.ss[second])
    return Anomaly(
        number=2,
        table="2",
        title="Table 2, SS(L1) and SS(L2)",
        summary=(
            f"Table 2 prints SS(L1) = 0.8977 and SS(L2) = 0.8967; robotol computes {table2.ss[first]:.4f} and "
            f"{table2.ss[second]:.4f} (difference {computed_gap:.1e}), and the paper's own Table 1 gives equal SS too."
        ),
        explanation=(
            "At theta1 = theta2 = 0 the arm is straight and a length error of either link moves the end point "
            "along the same line by the same amount, so swapping the two link tolerances cannot change the S/N "
            "(robotol's cases 5-8 and 9-12 agree to the number shown) and the two sums of squares must be equal. "
            "The printed 0.0010 gap (and the F values 9.5957 / 9.5857) is a transcription error."
        ),
        quantities=(
            Quantity("ss_L1", "SS(L1)", float(table2.ss[first]), float(printed.ss[first]), SS_UNIT),
            Quantity("ss_L2", "SS(L2)", float(table2.ss[second]), float(printed.ss[second]), SS_UNIT),
            Quantity(
                "ss_gap",
                "SS(L1) - SS(L2)",
                computed_gap,
                float(printed.ss[first] - printed.ss[second]),
                SS_UNIT,
            ),
            Quantity(
                "ss_L1_from_printed_table1",
                "SS(L1) from the printed Table 1 Taguchi column",
                from_printed.row("L1").ss,
                None,
                SS_UNIT,
            ),
            Quantity(
                "ss_L2_from_printed_table1",
                "SS(L2) from the printed Table 1 Taguchi column",
                from_printed.row("L2").ss,
                None,
                SS_UNIT,
            ),
            Quantity(
                "swap_max_difference",
                "largest |S/N(L1 tight, L2 loose) - S/N(L1 loose, L2 tight)| over cases 5-8 vs 9-12 (robotol)",
                float(swap.max()),
                None,
                "dB",
            ),
        ),
    )


def table3_irregularities(table3: CaseTableComparison) -> Anomaly:
    """Item 3: Table 3's Taguchi column carries irregularities no geometry produces; cases 13/14 copy Monte Carlo."""
    printed = table3.printed
    residual = printed.taguchi_sn - table3.taguchi_sn
    half_unit = 0.5 * 10.0 ** (-printed.decimals)
    # theta5 does not move the wrist point: each odd case equals the next one, so 16 distinct values.
    distinct = residual[::2]
    copied = np.flatnonzero(printed.taguchi_sn == printed.montecarlo_sn) + 1
    printed_fit = _first_order_fit_residual(printed.tolerances, printed.taguchi_sn)
    computed_fit = _first_order_fit_residual(printed.tolerances, table3.taguchi_sn)
    return Anomaly(
        number=3,
        table="3",
        title="Table 3, irregular Taguchi values",
        summary=(
            f"Table 3's Taguchi column differs from robotol's by up to {np.abs(residual).max():.4f} dB "
            f"(RMS {np.sqrt(np.mean(residual**2)):.4f} dB), irregularly from case to case, about "
            f"{np.abs(residual).max() / half_unit:.0f} times its printing precision; cases "
            f"{', '.join(str(case) for case in copied)} print Taguchi = Monte Carlo = 34.6443. No geometry fits "
            f"the printed column better than {np.sqrt(np.mean(printed_fit**2)):.4f} dB RMS (robotol's: "
            f"{np.sqrt(np.mean(computed_fit**2)):.1e} dB)."
        ),
        explanation=(
            "With an outer array of strength 2 the cross terms cancel, so for any robot and any pose the Taguchi "
            "mean square of a case is sum_i c_i t_i^2 (t_i its tolerances, c_i the squared sensitivities) up to "
            "tiny curvature. Fitting the best such c_i to the 32 cases leaves robotol's values a residual of "
            "micro-decibels and the printed ones one of a few thousandths of a dB, far above the 0.00005 dB of "
            "rounding: no geometry produces the printed column. "
            "For cases 13 and 14 the Taguchi cell repeats the Monte Carlo cell, a copying slip; robotol's Taguchi "
            "value for them is shown beside it."
        ),
        quantities=(
            Quantity(
                "max_abs_residual",
                "largest |printed Taguchi - robotol Taguchi|",
                float(np.abs(residual).max()),
                None,
                "dB",
            ),
            Quantity(
                "rms_residual",
                "RMS of printed Taguchi - robotol Taguchi",
                float(np.sqrt(np.mean(residual**2))),
                None,
                "dB",
            ),
            Quantity(
                "mean_residual", "mean of printed Taguchi - robotol Taguchi", float(np.mean(residual)), None, "dB"
            ),
            Quantity("printing_half_unit", "half a unit of the printed last digit", half_unit, None, "dB"),
            Quantity(
                "fit_rms_printed",
                "RMS residual of the best first-order fit sum_i c_i t_i^2, printed Taguchi column",
                float(np.sqrt(np.mean(printed_fit**2))),
                None,
                "dB",
            ),
            Quantity(
                "fit_rms_computed",
                "RMS residual of the best first-order fit sum_i c_i t_i^2, robotol's Taguchi column",
                float(np.sqrt(np.mean(computed_fit**2))),
                None,
                "dB",
            ),
            Quantity(
                "sign_changes",
                "sign changes of the residual over the 16 distinct cases",
                float(np.count_nonzero(np.diff(np.sign(distinct)) != 0)),
            ),
            Quantity(
                "case13_taguchi",
                "case 13 Taguchi S/N (printed equal to its Monte Carlo)",
                float(table3.taguchi_sn[12]),
                float(printed.taguchi_sn[12]),
                "dB",
            ),
            Quantity(
                "case13_montecarlo",
                "case 13 Monte Carlo S/N",
                float(table3.montecarlo_sn[12]),
                float(printed.montecarlo_sn[12]),
                "dB",
            ),
            Quantity(
                "max_abs_analytic_minus_taguchi",
                "largest |robotol analytic - robotol Taguchi| (the smooth first-order model)",
                float(np.abs(table3.analytic_sn - table3.taguchi_sn).max()),
                None,
                "dB",
            ),
        ),
        series=(
            Series("residual", "printed Taguchi - robotol Taguchi", residual, "dB"),
            Series(
                "analytic_minus_taguchi",
                "robotol analytic - robotol Taguchi",
                table3.analytic_sn - table3.taguchi_sn,
                "dB",
            ),
        ),
        index_label="case",
        index=_case_index(printed),
    )


def table4_running_sum(table4: CaseTableComparison, orientation_improvement: ImprovementComparison) -> Anomaly:
    """Item 4: Table 4 is a running sum of e (radians), not an S/N; its 28.57 % and theta2 ranking follow from it."""
    printed = table4.printed
    if table4.as_published_sn is None:
        raise ValueError("Table 4 comparison lacks the as-published recomputation")
    published = table4.as_published_sn
    fit = published - printed.taguchi_sn
    printed_drop = float(printed.taguchi_sn[0] - printed.taguchi_sn[-1])
    correct_drop = float(table4.taguchi_sn[0] - table4.taguchi_sn[-1])
    published_drop = float(published[0] - published[-1])
    reference = printed.case_numbers[-1] - 1
    case = orientation_improvement.printed.case - 1
    published_effects = _main_effects(printed, published)
    parallel = ("theta2", "theta3", "theta4")
    published_order = sorted(parallel, key=lambda name: -published_effects.row(name).ss)
    # The paper's "cases 24, 28 and 30": the loosest case with theta2, theta3 or theta4 tightened alone.
    single = (24, 28, 30)
    correct_single = [float(table4.taguchi_sn[number - 1]) for number in single]
    published_single = [float(published[number - 1]) for number in single]
    correct_spread = max(correct_single) - min(correct_single)
    monotonic = bool(np.all(np.diff(printed.taguchi_sn) < 0))
    return Anomaly(
        number=4,
        table="4",
        title="Table 4 is not an S/N",
        summary=(
            f"Doubling every tolerance must lower the S/N by {_DOUBLING_DB:.2f} dB (robotol: {correct_drop:.2f} dB), "
            f"yet Table 4 falls {printed_drop:.2f} dB, monotonically in the case number; a running sum of e in "
            f"radians over cases reproduces it to {np.abs(fit).max():.4f} dB."
        ),
        explanation=(
            "The as-published recomputation S/N_k = -10 log10(sum over cases j <= k of mean_runs(e_j)), e in "
            "radians and the sum never reset between cases, reproduces every printed Taguchi value of Table 4. "
            "The correct smaller-the-better S/N (mean of e^2 per case, e in degrees) is shown beside it. Because "
            "the running sum shrinks the S/N with the case number, the earliest of cases 24, 28 and 30 (theta2, "
            "theta3 or theta4 tightened alone) looks best: that is why the paper ranks theta2 first for orientation "
            f"(the as-published values' sums of squares order them {', '.join(published_order)}). The correct S/N of "
            "the three cases agree "
            f"to {correct_spread:.1e} dB: joints 2, 3 and 4 turn the hand about parallel axes and matter equally. "
            f"The 28.57 % of case 18 is the as-published value too (correct: {orientation_improvement.percent:.2f} %)."
        ),
        quantities=(
            Quantity(
                "correct_spread_cases_24_28_30",
                "max - min of the correct S/N of cases 24, 28 and 30",
                correct_spread,
                float(printed.taguchi_sn[23] - printed.taguchi_sn[29]),
                "dB",
            ),
            Quantity(
                "max_abs_as_published_minus_printed",
                "largest |as-published recomputation - printed Taguchi|",
                float(np.abs(fit).max()),
                None,
                "dB",
            ),
            Quantity("drop_case1_to_case32", "S/N(case 1) - S/N(case 32)", correct_drop, printed_drop, "dB"),
            Quantity(
                "drop_as_published",
                "S/N(case 1) - S/N(case 32), as-published recomputation",
                published_drop,
                printed_drop,
                "dB",
            ),
            Quantity("doubling_expected", "20 log10 2 (every tolerance doubled)", _DOUBLING_DB, None, "dB"),
            Quantity(
                "printed_monotonic",
                "printed Taguchi column strictly decreasing in the case number (1 = yes)",
                float(monotonic),
            ),
            Quantity(
                "improvement_case18",
                "case 18 vs case 32, correct S/N",
                orientation_improvement.percent,
                orientation_improvement.printed.percent,
                "%",
            ),
            Quantity(
                "improvement_case18_as_published",
                "case 18 vs case 32, as-published recomputation",
                _percent(float(published[case]), float(published[reference])),
                orientation_improvement.printed.percent,
                "%",
            ),
            *(
                Quantity(f"case{number}_correct", f"case {number} correct S/N", value, None, "dB")
                for number, value in zip(single, correct_single, strict=True)
            ),
            *(
                Quantity(
                    f"case{number}_as_published",
                    f"case {number} as-published S/N",
                    value,
                    float(printed.taguchi_sn[number - 1]),
                    "dB",
                )
                for number, value in zip(single, published_single, strict=True)
            ),
        ),
        series=(
            Series("correct_taguchi", "robotol Taguchi S/N (correct)", table4.taguchi_sn, "dB"),
            Series("as_published", "as-published recomputation", published, "dB"),
            Series("printed_taguchi", "printed Taguchi S/N", printed.taguchi_sn, "dB"),
            Series("as_published_minus_printed", "as-published recomputation - printed", fit, "dB"),
        ),
        index_label="case",
        index=_case_index(printed),
    )


def table5_f_value(table5: AnovaTableComparison) -> Anomaly:
    """Item 5: Table 5's F for theta2 x theta4 is a copy of Table 2's theta2 F."""
    printed = table5.printed
    row = printed.row("theta2 x theta4")
    error = printed.row("Error")
    from_printed_ms = float(printed.ms[row] / printed.ms[error])
    table2_theta2 = float(TABLE_2.f[TABLE_2.row("theta2")])
    return Anomaly(
        number=5,
        table="5",
        title="Table 5, F of theta2 x theta4",
        summary=(
            f"Table 5 prints F = {printed.f[row]:.4f} for theta2 x theta4, the same digits as Table 2's theta2 F; "
            f"its own mean squares give {from_printed_ms:.2f} and robotol computes {table5.f[row]:.2f}."
        ),
        explanation=(
            "An F value is the term's mean square over the error mean square. Table 5's 2.4782 / 0.0633 is about "
            "39.1, robotol's ANOVA of the Rhino position S/N agrees, and 35.8194 appears verbatim in Table 2: it "
            "was copied. The conclusion (the interaction is significant) stands."
        ),
        quantities=(
            Quantity("f_printed", "printed F of theta2 x theta4", float(printed.f[row]), float(printed.f[row])),
            Quantity("f_table2_theta2", "printed F of theta2 in Table 2", table2_theta2, None),
            Quantity(
                "f_from_printed_ms",
                "printed MS(theta2 x theta4) / printed MS(error)",
                from_printed_ms,
                float(printed.f[row]),
            ),
            Quantity("f_computed", "robotol's F of theta2 x theta4", float(table5.f[row]), float(printed.f[row])),
            Quantity("p_computed", "robotol's p value of theta2 x theta4", float(table5.p[row]), None),
        ),
    )


def _how_many(count: int, total: int) -> str:
    words = {2: "two", 3: "three", 4: "four", 5: "five", 6: "six"}
    name = words.get(total, str(total))
    return f"all {name}" if count == total else f"{count} of the {name}"


def _selected_ss(result: AnovaResult, sources: tuple[str, ...]) -> np.ndarray:
    return np.array([result.row(source).ss for source in sources])


def table6_unreproducible(table4: CaseTableComparison, table6: AnovaTableComparison) -> Anomaly:
    """Item 6: Table 6 cannot be reproduced from any S/N data tried; with correct values all five joints matter."""
    printed4 = table4.printed
    printed6 = table6.printed
    sources = tuple(source for source in printed6.sources if source != "Error")
    pooled = tuple(name for name in printed4.factors if name not in sources)
    attempts: list[tuple[str, str, np.ndarray]] = [
        ("correct", "robotol's correct Taguchi S/N", table4.taguchi_sn),
        ("montecarlo", "robotol's Monte Carlo S/N", table4.montecarlo_sn),
    ]
    if table4.as_published_sn is not None:
        attempts.append(("as_published", "the as-published recomputation", table4.as_published_sn))
    attempts += [
        ("printed_taguchi", "the printed Table 4 Taguchi column", printed4.taguchi_sn),
        ("printed_montecarlo", "the printed Table 4 Monte Carlo column", printed4.montecarlo_sn),
    ]
    series = []
    quantities = []
    errors = []
    for key, label, values in attempts:
        result = _main_effects(printed4, values, pool=pooled)
        computed = _selected_ss(result, sources)
        series.append(Series(f"ss_{key}", f"SS from {label}", np.append(computed, result.error.ss), SS_UNIT))
        error = 100.0 * float(np.max(np.abs(computed - printed6.ss[: len(sources)]) / printed6.ss[: len(sources)]))
        errors.append(error)
        quantities.append(
            Quantity(
                f"ss_max_relative_error_{key}",
                f"largest |SS - printed SS| / printed SS, from {label}",
                error,
                None,
                "%",
            )
        )
    best_match = min(errors)
    full = _main_effects(printed4, table4.taguchi_sn)
    correct_equal = float(series[0].values[0])
    f_values = [row.f for row in full.term_rows]
    p_values = [row.p for row in full.term_rows]
    quantities.append(
        Quantity("best_relative_error", "the closest attempt's largest relative SS error", best_match, None, "%")
    )
    quantities.append(
        Quantity(
            "printed_equal_ss",
            "printed SS equal for theta2, theta3 and theta4 (1 = yes)",
            float(len(set(printed6.ss[:3].tolist())) == 1),
        )
    )
    for row in full.term_rows:
        quantities.append(Quantity(f"f_{row.source}", f"F of {row.source}, all five main effects, correct S/N", row.f))
        quantities.append(Quantity(f"p_{row.source}", f"p of {row.source}, all five main effects, correct S/N", row.p))
    significant = [row.source for row in full.term_rows if row.p < 0.01]
    return Anomaly(
        number=6,
        table="6",
        title="Table 6 cannot be reproduced",
        summary=(
            f"No S/N data tried reproduces Table 6's three equal SS of 29.0870 (closest: {best_match:.0f} % off); with "
            f"the correct orientation S/N, {_how_many(len(significant), len(printed4.factors))} joints are "
            f"significant at p < 0.01 (smallest F {min(f_values):.1f})."
        ),
        explanation=(
            "The ANOVA with Table 6's terms (theta2, theta3, theta4; theta1 and theta5 pooled, 28 error DF) was run "
            "on robotol's correct Taguchi and Monte Carlo S/N, on the as-published running-sum recomputation and on "
            "both printed Table 4 columns; none gives 29.0870. Joints 2, 3 and 4 turn the hand about parallel axes, "
            "so their orientation effects are equal and the correct S/N does give three equal sums of squares "
            f"({correct_equal:.4f}), but not the printed value; and equal SS with the error MS shared cannot give the "
            "unequal printed F values 178.0762 and 178.0620. With the correct S/N every joint's tolerance matters for "
            "orientation, so pooling theta1 and theta5 into error is not justified: in the ANOVA of all five main "
            f"effects the largest p value is {max(p_values):.1e}."
        ),
        quantities=tuple(quantities),
        series=tuple(series),
        index_label="source",
        index=(*sources, "Error"),
    )


@dataclass(frozen=True)
class ThreeSigmaYield:
    """The paper's robots against the error its "3 sigma" tolerances imply, at the tightest case of Table 1.

    Attributes
    ----------
    case : int
        1-based case of Table 1 with every tolerance at its tightest.
    error : float
        The tolerance-derived error sqrt(sum_i (t_i |J_i|)^2): the error's "3 sigma" if each tolerance were
        3 sigma of its deviation (length unit).
    unit : str
    samples : int
        The paper's Monte Carlo draws (sigma = tolerance).
    yield_fraction, yield_low, yield_high : float
        Fraction of those robots within ``error``, with its 95 % Clopper-Pearson interval.
    first_order_yield : float
        The same, first order.
    three_sigma_yield : float
        First order, had the deviations had sigma = tolerance / 3 as the text says.
    """

    case: int
    error: float
    unit: str
    samples: int
    yield_fraction: float
    yield_low: float
    yield_high: float
    first_order_yield: float
    three_sigma_yield: float


def three_sigma_wording(
    table1: CaseTableComparison,
    montecarlo_sigma_third_sn: np.ndarray,
    montecarlo_uniform_sn: np.ndarray,
    tightest: ThreeSigmaYield | None = None,
) -> Anomaly:
    """Item 7: the "3 sigma" wording against the sigma = tolerance the Monte Carlo numbers need.

    Parameters
    ----------
    table1 : CaseTableComparison
        Table 1 with robotol's Monte Carlo at sigma = tolerance.
    montecarlo_sigma_third_sn, montecarlo_uniform_sn : numpy.ndarray (cases,)
        robotol's Monte Carlo S/N of Table 1's cases with normal sigma = tolerance / 3 and uniform on +-tolerance.
    tightest : ThreeSigmaYield, optional
        The wording as a yield: the summary and the evidence then state what fraction of the paper's robots is
        within the tolerance-derived error.
    """
    printed = table1.printed.montecarlo_sn
    offsets = {
        "sigma_tol": table1.montecarlo_sn - printed,
        "sigma_third": np.asarray(montecarlo_sigma_third_sn) - printed,
        "uniform": np.asarray(montecarlo_uniform_sn) - printed,
    }
    third = float(np.mean(offsets["sigma_third"]))
    uniform = float(np.mean(offsets["uniform"]))
    as_yield = ""
    extra: tuple[Quantity, ...] = ()
    if tightest is not None:
        as_yield = (
            f" At the tightest case {tightest.case}, {100 * tightest.yield_fraction:.1f} % of the paper's "
            f"{tightest.samples:,} robots (95 % interval [{100 * tightest.yield_low:.1f}, "
            f"{100 * tightest.yield_high:.1f}] %; first order {100 * tightest.first_order_yield:.1f} %) are within "
            f"the tolerance-derived error sqrt(sum (t_i |J_i|)^2) = {tightest.error:.4g} {tightest.unit}; were the "
            f"tolerances 3 sigma, {100 * tightest.three_sigma_yield:.2f} % would be."
        )
        extra = (
            Quantity("tolerance_error", "sqrt(sum (t_i |J_i|)^2), tightest case", tightest.error, None, tightest.unit),
            Quantity("yield_sigma_tol", "robots within it, Monte Carlo sigma = tol", tightest.yield_fraction, None, ""),
            Quantity("yield_sigma_tol_low", "95 % interval, low", tightest.yield_low, None, ""),
            Quantity("yield_sigma_tol_high", "95 % interval, high", tightest.yield_high, None, ""),
            Quantity("yield_first_order", "robots within it, first order", tightest.first_order_yield, None, ""),
            Quantity("yield_three_sigma", "first order, sigma = tol/3", tightest.three_sigma_yield, None, ""),
        )
    return Anomaly(
        number=7,
        table="text",
        title='"3 sigma" against sigma = tolerance',
        summary=(
            f"The text calls the tolerance 3 sigma, but a Monte Carlo with sigma = tol/3 lands {third:.2f} dB from "
            f"Table 1 (uniform on +-tol: {uniform:.2f} dB); only sigma = tol matches (mean offset "
            f"{np.mean(offsets['sigma_tol']):+.3f} dB).{as_yield}"
        ),
        explanation=(
            "Section 4.1 gives the tolerances as '3 times sigma' (0.03 cm for sigma 0.01 cm), and Section 3.1 says "
            "the outer array's levels satisfy the 3-sigma limits. robotol ran Table 1's Monte Carlo three ways with "
            "10,000 draws per case and the same seed: dividing sigma by 3 raises every S/N by 20 log10 3 = 9.54 dB, "
            "a uniform distribution (variance tol^2 / 3) by 10 log10 3 = 4.77 dB. The printed Monte Carlo column needs "
            "sigma = tolerance, which is also what makes it agree with the Taguchi column."
        ),
        quantities=(
            Quantity(
                "offset_sigma_tol",
                "mean(robotol MC, sigma = tol - printed MC)",
                float(np.mean(offsets["sigma_tol"])),
                None,
                "dB",
            ),
            Quantity("offset_sigma_third", "mean(robotol MC, sigma = tol/3 - printed MC)", third, None, "dB"),
            Quantity("offset_uniform", "mean(robotol MC, uniform - printed MC)", uniform, None, "dB"),
            Quantity("expected_sigma_third", "20 log10 3", 20.0 * math.log10(3.0), None, "dB"),
            Quantity("expected_uniform", "10 log10 3", 10.0 * math.log10(3.0), None, "dB"),
            Quantity(
                "max_abs_offset_sigma_tol",
                "largest |robotol MC (sigma = tol) - printed MC|",
                float(np.abs(offsets["sigma_tol"]).max()),
                None,
                "dB",
            ),
            *extra,
        ),
        series=(
            Series("montecarlo_sigma_tol", "robotol MC, normal sigma = tol", table1.montecarlo_sn, "dB"),
            Series(
                "montecarlo_sigma_third",
                "robotol MC, normal sigma = tol/3",
                np.asarray(montecarlo_sigma_third_sn),
                "dB",
            ),
            Series("montecarlo_uniform", "robotol MC, uniform on +-tol", np.asarray(montecarlo_uniform_sn), "dB"),
            Series("printed_montecarlo", "printed Monte Carlo", printed, "dB"),
        ),
        index_label="case",
        index=_case_index(table1.printed),
    )
