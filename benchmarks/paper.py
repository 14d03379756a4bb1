"""Wall time of the whole ``robotol paper`` command (run by hand, never by the tests).

    /work/venv/bin/python benchmarks/paper.py [--runs 5]

Each run is a fresh process, ``robotol paper --out <temporary directory>``, timed from start to exit (interpreter
start-up and imports included), so it is what a user waits for. Prints every run, the median and the minimum, and
then one in-process run split into its stages (the two studies and the comparison, the figures, the files).
"""

from __future__ import annotations

import argparse
import os
import platform
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def command_seconds(runs: int) -> list[float]:
    executable = Path(sys.executable).with_name("robotol")
    command = [str(executable)] if executable.exists() else [sys.executable, "-m", "robotol"]
    seconds = []
    for _ in range(runs):
        directory = Path(tempfile.mkdtemp(prefix="robotol-paper-bench-"))
        try:
            start = time.perf_counter()
            subprocess.run([*command, "paper", "--out", str(directory / "out")], check=True, capture_output=True)
            seconds.append(time.perf_counter() - start)
        finally:
            shutil.rmtree(directory, ignore_errors=True)
    return seconds


def stage_seconds() -> dict[str, float]:
    start = time.perf_counter()
    from robotol.paper.figures import paper_figures
    from robotol.paper.report import paper_document
    from robotol.paper.reproduce import reproduce_paper
    from robotol.paper.results_json import paper_results_text

    imported = time.perf_counter()
    comparison = reproduce_paper()
    reproduced = time.perf_counter()
    figures = paper_figures(comparison)
    drawn = time.perf_counter()
    from robotol.report.document import render_html, render_markdown

    document = paper_document(comparison, figures)
    render_markdown(document)
    render_html(document)
    paper_results_text(comparison)
    rendered = time.perf_counter()
    return {
        "imports": imported - start,
        "both studies + comparison (reproduce_paper)": reproduced - imported,
        "figures": drawn - reproduced,
        "report.md, report.html, results.json": rendered - drawn,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=5, help="number of timed command runs (default 5)")
    arguments = parser.parse_args()
    print(f"python {platform.python_version()}, {platform.machine()}, {os.cpu_count()} CPUs")
    seconds = command_seconds(arguments.runs)
    for index, value in enumerate(seconds, start=1):
        print(f"run {index}: {value:.2f} s")
    print(
        f"robotol paper: median {statistics.median(seconds):.2f} s, min {min(seconds):.2f} s over {len(seconds)} runs"
    )
    print("one in-process run by stage:")
    for stage, value in stage_seconds().items():
        print(f"  {stage}: {value:.2f} s")


if __name__ == "__main__":
    main()
