"""Argument types for numbers on the command line: the strict parsers of :mod:`robotol.files`, so that a typo such
as ``1_0`` is an error instead of the value 10."""

from __future__ import annotations

import argparse

from robotol.files import parse_integer, parse_number


def number(text: str) -> float:
    """A finite decimal number (argparse ``type=``)."""
    try:
        return parse_number(text)
    except ValueError as error:
        raise argparse.ArgumentTypeError(str(error)) from None


def positive_integer(text: str) -> int:
    """A whole number >= 1 (argparse ``type=``)."""
    try:
        value = parse_integer(text)
    except ValueError:
        value = 0
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected a whole number >= 1, got {text!r}")
    return value


def seed(text: str) -> int:
    """A random seed: a whole number in 0 .. 2**63 - 1 (argparse ``type=``)."""
    try:
        value = parse_integer(text)
    except ValueError:
        value = -1
    if not 0 <= value < 2**63:
        raise argparse.ArgumentTypeError(f"expected a whole number in 0 .. 2**63 - 1, got {text!r}")
    return value
