"""The ``[spec]`` section of a study file: upper limits on the pose errors the built robots must meet.

Example::

    [spec]
    position = { max = 0.1, unit = "mm" }        # converted from the robot's length unit; at every pose
    orientation = { max = 0.05, unit = "deg", poses = ["ready", "high"] }   # only at the named poses

``max`` is finite and > 0; ``unit`` is a length unit (m, cm, mm, in, ft) for position, ``"deg"`` for orientation
(default: the robot's length unit, degrees); ``poses`` lists the pose names the limit applies at (default: every
pose). The names and the unit are checked against the robot and the poses when the study is resolved
(:mod:`robotol.study.spec`).

Public names: ``SpecLimitSection``, ``SpecSection``.
"""

from __future__ import annotations

from typing import Annotated

from pydantic import BaseModel, ConfigDict, Field, model_validator


class _Section(BaseModel):
    model_config = ConfigDict(extra="forbid", strict=True, frozen=True)


PoseName = Annotated[str, Field(min_length=1, max_length=64)]


class SpecLimitSection(_Section):
    """One response's limit: ``max`` in ``unit``, applying at ``poses`` (default: every pose)."""

    max: Annotated[float, Field(gt=0.0, allow_inf_nan=False)]
    unit: Annotated[str, Field(min_length=1)] | None = None
    poses: Annotated[tuple[PoseName, ...], Field(min_length=1)] | None = None


class SpecSection(_Section):
    """``[spec]``: upper limits on the position and/or orientation error of every robot built."""

    position: SpecLimitSection | None = None
    orientation: SpecLimitSection | None = None

    @model_validator(mode="after")
    def _some_limit(self) -> SpecSection:
        if self.position is None and self.orientation is None:
            raise ValueError('give a position and/or an orientation limit, e.g. position = { max = 0.1, unit = "mm" }')
        return self
