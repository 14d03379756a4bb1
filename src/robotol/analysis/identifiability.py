"""Identifiability: toleranced parameters that, to first order, cannot move the response or only duplicate others.

Over the study's poses, the first-order change of the response is ``J delta`` with J the stacked Jacobian columns
of the toleranced parameters (all poses, every studied response). A column that is zero at every pose is a
parameter with **no effect** (a tool frame's roll for the tool point); a column in the span of the others is
**redundant**: its deviation is indistinguishable from a combination of theirs (a URDF joint origin's yaw and the
zero offset of a joint turning about the same z axis). Columns are scaled to unit length first, so that the test
does not depend on the units (radians against lengths).

Parallel columns (duplicates) are found at any pose count. Longer dependencies are looked for only when the poses
give at least as many equations (3 per pose and response) as there are distinct columns: with fewer, every set of
factors is dependent by counting alone, which says nothing about the robot, and the result says so instead.

Public names: ``identifiability(robot, parameters, poses, responses) -> Identifiability``; ``Identifiability``;
``RANK_TOLERANCE``.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from robotol.design.factors import parameter_flat_indices
from robotol.display import Displayed, frame_from_columns
from robotol.evaluate.poses import NominalPoses
from robotol.evaluate.responses import check_response
from robotol.kinematics import parameter_jacobian

RANK_TOLERANCE = 1e-9
"""Relative size below which a column norm, or a singular value of the scaled columns, counts as zero."""


@dataclass(frozen=True, repr=False)
class Identifiability(Displayed):
    """Which toleranced parameters have no first-order effect, and which are redundant.

    Attributes
    ----------
    parameters : tuple of str
        The toleranced parameters examined.
    responses : tuple of str
        The responses whose Jacobians were stacked.
    no_effect : tuple of str
        Parameters whose column is zero at every pose.
    redundant : tuple of tuple of str
        Groups of linearly dependent parameters (each group in ``parameters`` order): a deviation of one moves
        the response as a combination of the others' does.
    rank : int
        Rank of the scaled Jacobian over all poses.
    equations : int
        Rows of the stacked Jacobian (3 per pose and response).
    distinct : int
        Columns with an effect that are not duplicates of one another.
    """

    parameters: tuple[str, ...]
    responses: tuple[str, ...]
    no_effect: tuple[str, ...]
    redundant: tuple[tuple[str, ...], ...]
    rank: int
    equations: int = 0
    distinct: int = 0

    @property
    def underdetermined(self) -> bool:
        """True when the poses give fewer equations than there are distinct columns with an effect, so that
        dependencies longer than duplicates were not looked for."""
        return self.equations < self.distinct

    @property
    def flagged(self) -> tuple[str, ...]:
        """Every parameter with no effect or redundant, in ``parameters`` order."""
        marked = set(self.no_effect) | {name for group in self.redundant for name in group}
        return tuple(name for name in self.parameters if name in marked)

    def _summary_lines(self) -> list[str]:
        title = (
            f"Identifiability of {len(self.parameters)} parameters over {self.equations} equations "
            f"({' and '.join(self.responses)}): rank {self.rank}"
        )
        return [title, *(f"  {line}" for line in self.lines())] if self.flagged else [title, "  all identifiable"]

    def to_frame(self) -> Any:
        """One row per parameter: ``parameter``, ``no_effect`` (bool), ``redundant_group`` (1-based index into
        ``redundant``, 0 when in none)."""
        group = {name: index + 1 for index, members in enumerate(self.redundant) for name in members}
        return frame_from_columns(
            "Identifiability.to_frame",
            {
                "parameter": self.parameters,
                "no_effect": [name in self.no_effect for name in self.parameters],
                "redundant_group": [group.get(name, 0) for name in self.parameters],
            },
            {},
        )

    def lines(self, labels: Mapping[str, str] | None = None) -> list[str]:
        """One plain sentence per finding (empty when every parameter is identifiable); ``labels`` gives a display
        name per parameter (default the parameter itself)."""
        labels = labels or {}

        def shown(names) -> str:
            return ", ".join(labels.get(name, name) for name in names)

        responses = " and ".join(self.responses)
        text = []
        if self.no_effect:
            text.append(
                f"No effect: {shown(self.no_effect)} cannot move the {responses} at any pose, to first order (not a "
                "tolerance to widen: it does not matter)."
            )
        for group in self.redundant:
            text.append(
                f"Redundant to first order: {shown(group)} move the {responses} in linearly dependent ways over these "
                "poses (a deviation of one is a combination of the others'; they cannot be told apart)."
            )
        if self.underdetermined:
            text.append(
                f"Redundancy beyond duplicates not checked: the poses give {self.equations} equations for "
                f"{self.distinct} distinct factor effects; add poses for a full check."
            )
        return text


def _dependent_groups(names: list[str], linked: np.ndarray, involved: np.ndarray) -> list[tuple[str, ...]]:
    """Connected groups, in ``names`` order, of the ``involved`` (F,) parameters under the relation ``linked``
    (F, F); a parameter linked to none is a group of one."""
    groups, seen = [], set()
    for start in np.flatnonzero(involved):
        if start in seen:
            continue
        group, frontier = {int(start)}, [int(start)]
        while frontier:
            index = frontier.pop()
            for other in np.flatnonzero(linked[index] & involved):
                if int(other) not in group:
                    group.add(int(other))
                    frontier.append(int(other))
        seen |= group
        groups.append(tuple(names[index] for index in sorted(group)))
    return groups


def identifiability(
    robot, parameters: Sequence[str], poses: NominalPoses, responses: Sequence[str] = ("position",)
) -> Identifiability:
    """First-order identifiability of ``parameters`` over ``poses`` for ``responses``.

    Parameters
    ----------
    robot : Robot
    parameters : sequence of str, length F
        Toleranced parameter names (``robot.parameter_names()`` entries).
    poses : NominalPoses
    responses : sequence of {"position", "orientation"}
        Orientation uses the small rotation vector, whose span equals that of any angle set's rates.
    """
    names = tuple(parameters)
    responses = tuple(check_response(response, "geodesic")[0] for response in responses)
    columns = parameter_flat_indices(robot, names)
    jacobian = parameter_jacobian(robot, poses.joints)
    blocks = [
        np.asarray(jacobian.position if response == "position" else jacobian.rotation)[..., columns]
        for response in responses
    ]
    matrix = np.concatenate([block.reshape(-1, len(names)) for block in blocks], axis=0)  # (3 P R, F)
    norms = np.linalg.norm(matrix, axis=0)
    largest = float(norms.max()) if norms.size else 0.0
    effective = norms > RANK_TOLERANCE * max(largest, np.finfo(float).tiny)
    no_effect = tuple(name for name, keep in zip(names, effective, strict=True) if not keep)
    scaled = matrix[:, effective] / norms[effective]
    kept = [name for name, keep in zip(names, effective, strict=True) if keep]
    redundant: list[tuple[str, ...]] = []
    rank = 0
    representatives: list[str] = []
    if kept:
        singular = np.linalg.svd(scaled, compute_uv=False)
        rank = int(np.sum(singular > RANK_TOLERANCE * singular[0]))
        # Duplicates: unit columns equal up to sign.
        parallel = np.abs(scaled.T @ scaled) > 1.0 - RANK_TOLERANCE
        duplicates = _dependent_groups(kept, parallel, np.ones(len(kept), dtype=bool))
        redundant = [group for group in duplicates if len(group) > 1]
        representatives = [group[0] for group in duplicates]
        if matrix.shape[0] >= len(representatives):
            chosen = [kept.index(name) for name in representatives]
            # Only the right singular vectors are needed: the reduced SVD keeps memory linear in the poses.
            _, singular, right = np.linalg.svd(scaled[:, chosen], full_matrices=False)
            distinct_rank = int(np.sum(singular > RANK_TOLERANCE * singular[0]))
            null = right[distinct_rank:].T  # the combinations that move nothing
            if null.size:
                projector = null @ null.T
                longer = _dependent_groups(
                    representatives, np.abs(projector) > 1e-6, np.diag(projector) > RANK_TOLERANCE
                )
                redundant += [group for group in longer if len(group) > 1]
    return Identifiability(
        parameters=names,
        responses=responses,
        no_effect=no_effect,
        redundant=tuple(redundant),
        rank=rank,
        equations=int(matrix.shape[0]),
        distinct=len(representatives),
    )
