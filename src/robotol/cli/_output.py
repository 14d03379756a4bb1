"""Shared helpers of the subcommands: printing JSON and text to standard output."""

from __future__ import annotations

import argparse
import sys
from typing import Any

from robotol.options import OUTPUT_FORMATS
from robotol.strict_json import json_text


def add_format_option(parser: argparse.ArgumentParser) -> None:
    """Add ``--format text|json`` to a subcommand parser."""
    parser.add_argument("--format", choices=OUTPUT_FORMATS, default="text", help="output format (default: text)")


def print_json(data: Any) -> None:
    """Print one strict-JSON document (:mod:`robotol.strict_json`: NaN is ``null``, infinities ``"inf"``/``"-inf"``)."""
    sys.stdout.write(json_text(data))
