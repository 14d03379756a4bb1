"""Option vocabularies and defaults that the command line offers before any stage is imported.

A base module (no numpy, no stage): ``robotol SUB --help`` lists these choices without paying for the stages'
imports, and the stages take them from here, so each is defined once.

Public names: ``SNKind``, ``SN_KINDS`` (the S/N kinds), ``DEFAULT_SEARCH_LIMIT`` (placements tried per array when
choosing or placing on an orthogonal array).
"""

from __future__ import annotations

from typing import Literal, get_args

SNKind = Literal["smaller", "larger", "nominal", "nominal-variance"]
SN_KINDS: tuple[str, ...] = get_args(SNKind)
DEFAULT_SEARCH_LIMIT = 25_000
