"""The paper's outer arrays, printed in Section 3 (planar arm) and recovered for the Rhino (docs/paper.md).

``noise_plan``'s automatic choice gives the same columns for these two cases; the explicit plans pin them, so the
reproduction does not depend on that choice.

Public names
------------
``PAPER_PLANAR_NOISE``, ``PAPER_RHINO_NOISE``: (array name, 0-based columns);
``paper_noise_plan(which) -> NoisePlan`` with ``which`` in ``("planar", "rhino")``.
"""

from __future__ import annotations

from robotol.design import NoisePlan, noise_plan
from robotol.errors import UnknownNameError

PAPER_PLANAR_NOISE: tuple[str, tuple[int, ...]] = ("L8", (0, 1, 3, 6))
PAPER_RHINO_NOISE: tuple[str, tuple[int, ...]] = ("L16", (0, 1, 3, 7, 14))


def paper_noise_plan(which: str) -> NoisePlan:
    """The paper's outer arrays: ``"planar"`` = L8 columns 1, 2, 4, 7; ``"rhino"`` = L16 columns 1, 2, 4, 8, 15."""
    plans = {"planar": PAPER_PLANAR_NOISE, "rhino": PAPER_RHINO_NOISE}
    if which not in plans:
        raise UnknownNameError(f"unknown paper noise plan {which!r}; valid: {', '.join(plans)}")
    name, columns = plans[which]
    return noise_plan(len(columns), array=name, columns=columns, levels=2)
