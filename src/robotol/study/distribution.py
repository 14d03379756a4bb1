"""Which deviation distribution a computation of a study applies: the one rule every stage asks.

The rule (docs/study-files.md, "Which deviation distribution applies"): a computation's own ``distribution`` and
``k`` keys win; a key it does not set comes from ``[estimators.montecarlo]``; without that section, normal with
k = 1. The first-order computations (the analytic estimator, the tightening screen, and ``[optimize]``: its
allocation on the first-order model, the Monte Carlo confirmation and the Sobol check of that model) take
``[estimators.analytic]`` as their own keys; ISO 9283 takes ``[iso9283]``; the Monte Carlo estimator and the
first-order yield beside its counts take ``[estimators.montecarlo]`` itself.

Public names: ``DeviationDistribution``, ``deviation_distribution(config, own=None)``,
``first_order_distribution(config)``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from robotol.study.config.schema import StudyConfig

DEFAULT_DISTRIBUTION = "normal"
DEFAULT_K = 1.0


@dataclass(frozen=True)
class DeviationDistribution:
    """The deviations' distribution: ``"normal"``, ``"uniform"`` or ``"truncated-normal"``, and sigma = t / ``k``
    (unused by the uniform on +-t)."""

    distribution: str
    k: float


def deviation_distribution(config: StudyConfig, own: Any = None) -> DeviationDistribution:
    """The distribution a computation applies: its ``own`` keys, else ``[estimators.montecarlo]``'s, else normal, 1.

    Parameters
    ----------
    config : StudyConfig
        The validated study.
    own : section or None
        The computation's own section, with ``distribution`` and ``k`` attributes either of which may be ``None``
        (``config.estimators.analytic`` for first-order work, the ``[iso9283]`` section); ``None`` when it has none.
    """
    montecarlo = config.estimators.montecarlo
    fallback = (
        DeviationDistribution(DEFAULT_DISTRIBUTION, DEFAULT_K)
        if montecarlo is None
        else DeviationDistribution(montecarlo.distribution, montecarlo.k)
    )
    # Key by key: an own distribution without its own k takes the Monte Carlo k (as the analytic estimator has).
    own_distribution = getattr(own, "distribution", None)
    own_k = getattr(own, "k", None)
    distribution = fallback.distribution if own_distribution is None else own_distribution
    k = fallback.k if own_k is None else own_k
    return DeviationDistribution(distribution=distribution, k=float(k))


def first_order_distribution(config: StudyConfig) -> DeviationDistribution:
    """The distribution of the study's first-order work: :func:`deviation_distribution` with
    ``[estimators.analytic]`` as its own keys (the analytic estimator, the tightening screen, ``[optimize]``)."""
    return deviation_distribution(config, config.estimators.analytic)
