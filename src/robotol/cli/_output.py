"""Shared helpers of the subcommands: printing JSON and text to standard output."""

from __future__ import annotations

import argparse
import json
import math
import sys
from typing import Any

from robotol.options import OUTPUT_FORMATS

FORMATS = OUTPUT_FORMATS


def add_format_option(parser: argparse.ArgumentParser) -> None:
    """Add ``--format text|json`` to a subcommand parser."""
    parser.add_argument("--format", choices=FORMATS, default="text", help="output format (default: text)")


def _finite_or_none(value: Any) -> Any:
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {key: _finite_or_none(item) for key, item in value.items()}
    if isinstance(value, list | tuple):
        return [_finite_or_none(item) for item in value]
    return value


def print_json(data: Any) -> None:
    """Print one JSON document (NaN and infinities become null, so the output is strict JSON)."""
    sys.stdout.write(json.dumps(_finite_or_none(data), indent=2, allow_nan=False) + "\n")
