"""robotol.paper: the paper's two case studies (shipped study files), its printed values and the comparison.

Public names
------------
reproduce_paper(seed=DEFAULT_SEED) -> PaperComparison
    Run ``studies/two_link.toml`` and ``studies/rhino.toml`` through :func:`robotol.study.run_study` and compare
    every table, percentage, evaluation count and anomaly with the paper (:mod:`robotol.paper.reproduce`).
study_path(name) -> Path, STUDY_FILES, DEFAULT_SEED
    The shipped study files.
PaperComparison, CaseTableComparison, AnovaTableComparison, ImprovementComparison, ChoiceComparison,
EvaluationComparison, Anomaly, Quantity, Series
    The typed comparison (:mod:`robotol.paper.comparison`).
printed
    The paper's printed numbers with where each is printed (:mod:`robotol.paper.printed`).
anomalies
    The paper's seven anomalies (docs/paper.md), each computed from robotol's results (:mod:`robotol.paper.anomalies`).

See docs/paper.md.
"""

from __future__ import annotations

from robotol._lazy import lazy_attributes

# The Monte Carlo seed of both studies unless ``robotol paper --seed`` gives another (here, so that the command's
# help does not import the reproduction).
DEFAULT_SEED = 0

_NAMES = {
    "anomalies": "robotol.paper.anomalies",
    "printed": "robotol.paper.printed",
    "Anomaly": "robotol.paper.comparison",
    "AnovaTableComparison": "robotol.paper.comparison",
    "CaseTableComparison": "robotol.paper.comparison",
    "ChoiceComparison": "robotol.paper.comparison",
    "EvaluationComparison": "robotol.paper.comparison",
    "ImprovementComparison": "robotol.paper.comparison",
    "PaperComparison": "robotol.paper.comparison",
    "Quantity": "robotol.paper.comparison",
    "Series": "robotol.paper.comparison",
    "STUDY_FILES": "robotol.paper.reproduce",
    "reproduce_paper": "robotol.paper.reproduce",
    "study_path": "robotol.paper.reproduce",
}

__all__ = ["DEFAULT_SEED", *sorted(_NAMES)]


__getattr__, __dir__ = lazy_attributes(globals(), _NAMES)
