"""robotol.optimize: cost models and tolerance allocation (the cheapest set meeting a target; Pareto front).

Public names
------------
ReciprocalCost, ExponentialCost, GradeTable, FactorCost, CostModel
    Cost of one tolerance (API units: radians / length unit).
MeanSquareModel, Target, mean_square_model
    The first-order mean square per pose as a quadratic form in the tolerances; the accuracy goal.
allocate, Allocation, ParetoFront, METHODS
    Exhaustive or continuous allocation, with the Pareto front and the widenable factors.
optimize_tolerances, OptimizationSettings, OptimizationResult, MonteCarloConfirmation
    The whole optimisation: allocation, Monte Carlo confirmation, Sobol and ANOVA cross-check.
"""

from robotol._lazy import lazy_attributes

# Names are resolved on first use: a study's [optimize] section needs only the cost and target classes, so a run
# without it (and ``robotol paper``) does not import the allocation and the optimisation.
_PUBLIC = {
    "METHODS": "robotol.optimize.allocation",
    "Allocation": "robotol.optimize.allocation",
    "ParetoFront": "robotol.optimize.allocation",
    "allocate": "robotol.optimize.allocation",
    "CostModel": "robotol.optimize.costs",
    "ExponentialCost": "robotol.optimize.costs",
    "FactorCost": "robotol.optimize.costs",
    "GradeTable": "robotol.optimize.costs",
    "ReciprocalCost": "robotol.optimize.costs",
    "MeanSquareModel": "robotol.optimize.model",
    "Target": "robotol.optimize.model",
    "mean_square_model": "robotol.optimize.propagation",
    "MonteCarloConfirmation": "robotol.optimize.run",
    "OptimizationResult": "robotol.optimize.run",
    "OptimizationSettings": "robotol.optimize.run",
    "optimize_tolerances": "robotol.optimize.run",
}

__all__ = sorted(_PUBLIC)

__getattr__, __dir__ = lazy_attributes(globals(), _PUBLIC)
