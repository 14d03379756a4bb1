"""Option vocabularies and defaults that the command line offers before any stage is imported.

A base module (no numpy, no stage): ``robotol SUB --help`` lists these choices without paying for the stages'
imports, and the stages take them from here, so each is defined once.

Public names: ``SNKind``, ``SN_KINDS`` (the S/N kinds), ``DEFAULT_SEARCH_LIMIT`` (placements tried per array when
choosing or placing on an orthogonal array), ``SignificanceMethod``, ``SIGNIFICANCE_METHODS`` (how an ANOVA judges
significance).
"""

from __future__ import annotations

from typing import Literal, get_args

SNKind = Literal["smaller", "larger", "nominal", "nominal-variance"]
SN_KINDS: tuple[str, ...] = get_args(SNKind)
DEFAULT_SEARCH_LIMIT = 25_000

SignificanceMethod = Literal["f_test", "lenth", "none"]
"""How an ANOVA judges which terms are significant: the F test against the error mean square, Lenth's pseudo
standard error of the effects (no usable error: a saturated design or an error that is zero to rounding), or not at
all (no usable error and Lenth's method does not apply)."""
SIGNIFICANCE_METHODS: tuple[str, ...] = get_args(SignificanceMethod)
