"""The crossed inner x outer experiment: one perturbed DH parameter set per (case, outer run).

Case c (a row of the inner design) and outer run r (a row of the noise plan) give the deviation set
``deviations[c, r]`` of shape (N,) (the flat parameter vector): the toleranced parameters are moved by
``multiplier[r, f] * tolerance[c, f]``, every other parameter stays nominal. The deviations are added to the robot's
parameters by
``forward_kinematics(robot, joints, deviations)``.

Public names
------------
``CrossedExperiment`` (frozen): ``robot``, ``cases`` (InnerDesign or ToleranceCases), ``noise`` (NoisePlan),
``parameter_indices`` (F,); properties ``case_count``, ``outer_runs``, ``runs`` (= cases x outer runs);
method ``deviation_sets(case_slice=slice(None)) -> ndarray (cases, outer runs, N)``.
``crossed_experiment(robot, cases, noise=None) -> CrossedExperiment`` (``noise=None``: automatic two-level plan);
``scaled_deviations(robot, parameter_indices, tolerances, multipliers) -> ndarray (..., N)``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from robotol.design.factors import ToleranceCases, parameter_flat_indices
from robotol.design.inner import InnerDesign
from robotol.design.noise import NoisePlan, noise_plan
from robotol.errors import DesignError
from robotol.kinematics.robot import Robot


def scaled_deviations(
    robot,
    parameter_indices: np.ndarray,
    tolerances: np.ndarray,
    multipliers: np.ndarray,
    *,
    out: np.ndarray | None = None,
) -> np.ndarray:
    """Deviation sets from unit-free multipliers.

    Parameters
    ----------
    robot : Robot
    parameter_indices : ndarray (F,)
        Indices into the flat vector of ``robot.parameter_names()`` of the toleranced parameters.
    tolerances : ndarray (..., F)
        Tolerances, internal units.
    multipliers : ndarray (..., F)
        Unit-free deviations (outer-array levels -1/0/+1, or standardised random draws); broadcast with
        ``tolerances``.
    out : ndarray (..., N), optional
        Written and returned instead of a new array: only the toleranced columns are written, so the others must
        already be zero (a buffer reused for set after set of the same parameters).

    Returns
    -------
    ndarray (..., N)
        The flat deviation vector (N = ``robot.parameter_count``, as ``forward_kinematics`` takes it): zero except
        the toleranced parameters, which hold ``multipliers * tolerances``.
    """
    scaled = np.multiply(multipliers, tolerances)
    flat = np.zeros((*scaled.shape[:-1], robot.parameter_count)) if out is None else out
    flat[..., parameter_indices] = scaled
    return flat


@dataclass(frozen=True)
class CrossedExperiment:
    """Inner cases crossed with the outer noise runs.

    Attributes
    ----------
    robot : Robot
    cases : InnerDesign or ToleranceCases
        The tolerance cases (``tolerances`` (cases, F) internal units; ``parameters`` F names).
    noise : NoisePlan
        The outer array; ``noise.factors == F``.
    parameter_indices : ndarray (F,)
        Indices into the flat vector of ``robot.parameter_names()`` of the toleranced parameters. Read-only.
    """

    robot: Robot
    cases: InnerDesign | ToleranceCases
    noise: NoisePlan
    parameter_indices: np.ndarray

    @property
    def case_count(self) -> int:
        """Number of inner cases."""
        return int(np.asarray(self.cases.tolerances).shape[0])

    @property
    def outer_runs(self) -> int:
        """Number of outer runs per case."""
        return self.noise.runs

    @property
    def runs(self) -> int:
        """Perturbed parameter sets in the whole experiment (cases x outer runs)."""
        return self.case_count * self.outer_runs

    def deviation_sets(self, case_slice: slice = slice(None)) -> np.ndarray:
        """Deviation sets (cases, outer runs, N) of the cases in ``case_slice`` (all by default)."""
        tolerances = np.asarray(self.cases.tolerances)[case_slice]
        return scaled_deviations(
            self.robot, self.parameter_indices, tolerances[:, np.newaxis, :], self.noise.multipliers[np.newaxis]
        )


def crossed_experiment(robot, cases: InnerDesign | ToleranceCases, noise: NoisePlan | None = None) -> CrossedExperiment:
    """Cross the tolerance cases with a noise plan (default: the automatic two-level plan).

    Raises
    ------
    DesignError
        If the noise plan's factor count differs from the number of toleranced parameters.
    UnknownNameError
        If a parameter names a link the robot does not have.
    """
    parameters = tuple(cases.parameters)
    indices = parameter_flat_indices(robot, parameters)
    indices.flags.writeable = False
    plan = noise_plan(len(parameters)) if noise is None else noise
    if plan.factors != len(parameters):
        raise DesignError(
            f"noise plan has {plan.factors} columns but {len(parameters)} parameters are toleranced: {list(parameters)}"
        )
    return CrossedExperiment(robot=robot, cases=cases, noise=plan, parameter_indices=indices)
