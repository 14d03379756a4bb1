"""The RPY orientation metric's warning in words, for ``robotol validate`` and the study report.

Public names: ``rpy_warning_lines(flagged) -> list[str]``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from robotol.report.format import format_number
from robotol.study.rpy_check import RpyInflation


def rpy_warning_lines(flagged: Sequence[RpyInflation]) -> list[str]:
    """One sentence per pose where the ``"rpy"`` metric overstates the orientation error (empty if none)."""
    lines = []
    for item in flagged:
        side = "+90" if item.pitch_deg >= 0 else "-90"
        where = f"pitch {item.pitch_deg:.2f} deg ({item.margin_deg:.2f} deg from {side}, where roll and yaw are lost)"
        if math.isnan(item.inflation):
            effect = "no factor rotates the hand there, so the inflation cannot be measured"
        else:
            effect = (
                f"the RPY distance is {format_number(item.inflation)} times the actual rotation angle at the loosest "
                "tolerances"
            )
        lines.append(
            f'Orientation metric "rpy" at pose {item.pose}: {where}; {effect}. Its orientation S/N and ANOVA '
            'describe the metric, not the robot: use orientation_metric = "geodesic".'
        )
    return lines
