"""The typed result of the reproduction: robotol's numbers beside the paper's printed ones.

``PaperComparison`` is what ``robotol.paper.reproduce.reproduce_paper`` returns and what the report renders. Every
array is full precision (only the report rounds). Cases are in the paper's order (1-based case ``k`` is row
``k - 1``).

Public names: ``CaseTableComparison``, ``AnovaTableComparison``, ``ImprovementComparison``,
``ChoiceComparison``, ``EvaluationComparison``, ``Quantity``, ``Series``, ``Anomaly``, ``PaperComparison``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from robotol.analysis import TighteningChoice
from robotol.display import Displayed, frame_from_columns
from robotol.paper.printed import (
    PrintedAnovaTable,
    PrintedCaseTable,
    PrintedEvaluations,
    PrintedImprovement,
)


@dataclass(frozen=True)
class CaseTableComparison:
    """A per-case S/N table (1, 3 or 4): the paper's two columns beside robotol's three estimators.

    Attributes
    ----------
    printed : PrintedCaseTable
        The paper's table.
    taguchi_sn, montecarlo_sn, analytic_sn : numpy.ndarray (cases,)
        robotol's S/N per case (dB) by the outer array, the Monte Carlo and first-order propagation.
    montecarlo_interval : numpy.ndarray (cases, 2)
        The Monte Carlo S/N's confidence interval (dB), low and high.
    montecarlo_samples : int
        Monte Carlo samples per case.
    as_published_sn : numpy.ndarray (cases,) or None
        Table 4 only: the paper's erroneous recomputation (docs/paper.md, anomaly 4), the explanation of its values.
    """

    printed: PrintedCaseTable
    taguchi_sn: np.ndarray
    montecarlo_sn: np.ndarray
    analytic_sn: np.ndarray
    montecarlo_interval: np.ndarray
    montecarlo_samples: int
    as_published_sn: np.ndarray | None = None

    @property
    def table(self) -> str:
        """The table number ("1", "3", "4")."""
        return self.printed.table

    @property
    def taguchi_difference(self) -> np.ndarray:
        """robotol's Taguchi S/N minus the printed Taguchi S/N (dB), per case."""
        return self.taguchi_sn - self.printed.taguchi_sn

    @property
    def montecarlo_difference(self) -> np.ndarray:
        """robotol's Monte Carlo S/N minus the printed Monte Carlo S/N (dB), per case."""
        return self.montecarlo_sn - self.printed.montecarlo_sn

    @property
    def analytic_difference(self) -> np.ndarray:
        """robotol's analytic S/N minus robotol's Monte Carlo S/N (dB), per case."""
        return self.analytic_sn - self.montecarlo_sn


@dataclass(frozen=True)
class AnovaTableComparison:
    """An ANOVA table (2, 5 or 6) computed with the printed table's terms, row for row beside the printed one.

    Attributes
    ----------
    printed : PrintedAnovaTable
        The paper's table.
    sources : tuple of str
        The printed sources, in printed order (``"Error"`` last).
    df : tuple of int
        Computed degrees of freedom per source.
    ss, ms, f, p : numpy.ndarray (sources,)
        Computed sum of squares, mean square, F and p value (F and p are NaN for the error row).
    contribution_percent : numpy.ndarray (sources,)
        Percent contribution from pure SS.
    data : str
        What the ANOVA was run on (for example "robotol's Taguchi S/N of Table 3").
    """

    printed: PrintedAnovaTable
    sources: tuple[str, ...]
    df: tuple[int, ...]
    ss: np.ndarray
    ms: np.ndarray
    f: np.ndarray
    p: np.ndarray
    contribution_percent: np.ndarray
    data: str

    @property
    def table(self) -> str:
        """The table number ("2", "5", "6")."""
        return self.printed.table

    @property
    def ss_relative_difference(self) -> np.ndarray:
        """(computed SS - printed SS) / printed SS, per source."""
        return (self.ss - self.printed.ss) / self.printed.ss


@dataclass(frozen=True)
class ImprovementComparison:
    """A percentage improvement of the text, recomputed.

    Attributes
    ----------
    printed : PrintedImprovement
        The paper's statement.
    percent : float
        The paper's formula on robotol's Taguchi S/N (the ratio of dB values).
    percent_at_printed_precision : float
        The same formula on robotol's Taguchi S/N rounded to the decimals the table prints, as the paper did
        ("(22.38 - 19.05)/19.05").
    montecarlo_percent : float
        The same formula on robotol's Monte Carlo S/N.
    rms_reduction_percent : float
        The physically meaningful figure: the reduction of the RMS error, ``(1 - 10^(-(S/N_case - S/N_ref)/20))``
        x 100, from robotol's Taguchi S/N.
    reproduces : bool
        Whether ``percent`` or ``percent_at_printed_precision`` is within
        ``robotol.paper.reproduce.REPRODUCES_WITHIN`` percentage points of the printed value.
    as_published_percent : float or None
        The same formula on the as-published recomputation of the table (Table 4 only, docs/paper.md, anomaly 4):
        where the printed percentage comes from the paper's error, this is the value that reproduces it.
    """

    printed: PrintedImprovement
    percent: float
    percent_at_printed_precision: float
    montecarlo_percent: float
    rms_reduction_percent: float
    reproduces: bool
    as_published_percent: float | None = None


@dataclass(frozen=True)
class ChoiceComparison:
    """One of Section 4.1's "Choice 1-4" (the best way to tighten k factors), recomputed.

    Attributes
    ----------
    printed : PrintedImprovement
        The paper's choice (its ``choice`` is k, its ``equivalent_cases`` the cases it names).
    computed : robotol.analysis.TighteningChoice
        robotol's best case(s) for k tightened factors from its Taguchi S/N (0-based case indices).
    agrees : bool
        Whether robotol's best cases are the ones the paper names.
    """

    printed: PrintedImprovement
    computed: TighteningChoice
    agrees: bool


@dataclass(frozen=True)
class EvaluationComparison:
    """The kinematics evaluation counts of the Rhino study, computed and printed.

    Attributes
    ----------
    taguchi, montecarlo : int
        Evaluations robotol's estimators report for one response of the Rhino study.
    analytic : int
        Parameter Jacobian evaluations of the analytic estimator.
    printed : PrintedEvaluations
        The paper's counts.
    """

    taguchi: int
    montecarlo: int
    analytic: int
    printed: PrintedEvaluations

    @property
    def ratio(self) -> float:
        """Monte Carlo evaluations per Taguchi evaluation."""
        return self.montecarlo / self.taguchi


@dataclass(frozen=True)
class Quantity:
    """One computed number of an anomaly's evidence, with the printed number it is set against (if any).

    Attributes
    ----------
    key : str
        A stable identifier (used as the JSON key).
    label : str
        What it is, for a reader.
    computed : float
        robotol's value.
    printed : float or None
        The paper's value, when there is one.
    unit : str
        The unit ("dB", "%", "" for plain numbers).
    """

    key: str
    label: str
    computed: float
    printed: float | None = None
    unit: str = ""


@dataclass(frozen=True)
class Series:
    """A per-case or per-source sequence of an anomaly's evidence (for a table or a figure).

    Attributes
    ----------
    key : str
        A stable identifier.
    label : str
        What it is.
    values : numpy.ndarray (n,)
        The values.
    unit : str
        Their unit.
    """

    key: str
    label: str
    values: np.ndarray
    unit: str = ""


@dataclass(frozen=True)
class Anomaly:
    """One anomaly of the paper (docs/paper.md), with the evidence robotol computed.

    Attributes
    ----------
    number : int
        Its number in docs/paper.md (1-7).
    table : str
        The table it concerns ("1" ... "6", or "text").
    title : str
        A short title.
    summary : str
        One sentence stating what is wrong, with the decisive computed numbers.
    explanation : str
        How robotol explains it (a few sentences).
    quantities : tuple of Quantity
        The computed numbers.
    series : tuple of Series
        Per-case or per-source sequences (the index is given by ``index_label``).
    index_label : str
        What the index of ``series`` is ("case", "source"), empty when there are no series.
    index : tuple of str
        The labels of the series' index (case numbers or source names).
    """

    number: int
    table: str
    title: str
    summary: str
    explanation: str
    quantities: tuple[Quantity, ...] = ()
    series: tuple[Series, ...] = ()
    index_label: str = ""
    index: tuple[str, ...] = ()

    def quantity(self, key: str) -> Quantity:
        """The quantity named ``key`` (KeyError when absent)."""
        for item in self.quantities:
            if item.key == key:
                return item
        raise KeyError(key)


@dataclass(frozen=True, repr=False)
class PaperComparison(Displayed):
    """The whole reproduction (a short ``repr``; ``to_frame()``: the per-case tables, one row per table and case:
    ``table``, ``case`` (1-based), ``printed_taguchi_sn``, ``printed_montecarlo_sn``, ``taguchi_sn``,
    ``montecarlo_sn``, ``analytic_sn``, all dB).

    Attributes
    ----------
    seed : int
        The Monte Carlo seed used.
    robotol_version : str
        The version of robotol that computed it.
    case_tables : dict of str to CaseTableComparison
        Tables "1", "3", "4".
    anova_tables : dict of str to AnovaTableComparison
        Tables "2", "5", "6".
    improvements : tuple of ImprovementComparison
        The text's percentages in printed order.
    choices : tuple of ChoiceComparison
        Section 4.1's Choice 1-4.
    evaluations : EvaluationComparison
        The evaluation counts.
    anomalies : tuple of Anomaly
        The seven anomalies of docs/paper.md, in order.
    studies : dict of str to Any
        The study results run (``"two_link"``, ``"rhino"``), as returned by ``robotol.study.run_study``.
    study_files : dict of str to str
        The study file each study was run from.
    """

    seed: int
    robotol_version: str
    case_tables: dict[str, CaseTableComparison]
    anova_tables: dict[str, AnovaTableComparison]
    improvements: tuple[ImprovementComparison, ...]
    choices: tuple[ChoiceComparison, ...]
    evaluations: EvaluationComparison
    anomalies: tuple[Anomaly, ...]
    studies: dict[str, Any] = field(default_factory=dict)
    study_files: dict[str, str] = field(default_factory=dict)

    def _summary_lines(self) -> list[str]:
        lines = [
            f"PaperComparison: the paper's Tables 1-6 reproduced by robotol {self.robotol_version}, seed {self.seed}"
        ]
        for name, table in self.case_tables.items():
            worst = float(np.max(np.abs(table.taguchi_difference)))
            lines.append(
                f"  Table {name}: {len(table.taguchi_sn)} cases, largest |Taguchi S/N - printed| {worst:.3g} dB; "
                f"Monte Carlo {table.montecarlo_samples} samples per case"
            )
        reproduced = sum(item.reproduces for item in self.improvements)
        agree = sum(item.agrees for item in self.choices)
        lines.append(
            f"  ANOVA tables {', '.join(self.anova_tables)}; improvements reproduced {reproduced} of "
            f"{len(self.improvements)}; choices agreeing {agree} of {len(self.choices)}"
        )
        lines.append(f"  anomalies: {len(self.anomalies)} (.anomalies, docs/paper.md)")
        lines.append("  next: .case_tables[...], .anova_tables[...], .to_frame() (the per-case tables)")
        return lines

    def to_frame(self) -> Any:
        """The per-case tables, one row per table and case (see the class docstring for the columns)."""
        columns: dict[str, list[Any]] = {
            name: []
            for name in (
                "table",
                "case",
                "printed_taguchi_sn",
                "printed_montecarlo_sn",
                "taguchi_sn",
                "montecarlo_sn",
                "analytic_sn",
            )
        }
        for name, table in self.case_tables.items():
            count = len(table.taguchi_sn)
            columns["table"] += [name] * count
            columns["case"] += list(range(1, count + 1))
            columns["printed_taguchi_sn"] += list(table.printed.taguchi_sn)
            columns["printed_montecarlo_sn"] += list(table.printed.montecarlo_sn)
            columns["taguchi_sn"] += list(table.taguchi_sn)
            columns["montecarlo_sn"] += list(table.montecarlo_sn)
            columns["analytic_sn"] += list(table.analytic_sn)
        units = {name: "dB" for name in columns if name.endswith("_sn")}
        return frame_from_columns("PaperComparison.to_frame", columns, units)
