"""Start-up time of the ``robotol`` command: help and one-line input errors, against a bare interpreter.

    /work/venv/bin/python benchmarks/startup.py [--runs 7]

Each measurement is a fresh process timed from start to exit, so it is what a user waits for before the first
line. Measured in the same run: ``python -c pass`` (the floor: interpreter start-up alone), ``robotol --help``,
``robotol SUB --help`` for every subcommand, and the one-line error of ``run`` and ``validate`` on a missing study
file. Prints the median and minimum of each and its ratio to the floor (median over median). Run by hand, never
by the tests.

Bytecode is compiled as an installed package has it: the commands run with a private ``PYTHONPYCACHEPREFIX`` (even
under ``PYTHONDONTWRITEBYTECODE``), and each runs once untimed first.
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

# Well under half a second: the target for every line below.
TARGET_SECONDS = 0.25


def robotol_command() -> list[str]:
    """The installed ``robotol`` script next to this interpreter, else ``python -m robotol``."""
    executable = Path(sys.executable).with_name("robotol")
    return [str(executable)] if executable.exists() else [sys.executable, "-m", "robotol"]


def subcommand_names() -> list[str]:
    from robotol.cli import command_names

    return list(command_names())


def seconds(command: list[str], runs: int, expected_status: int, environment: dict[str, str]) -> list[float]:
    """Wall time of ``runs`` fresh processes of ``command`` after an untimed one; each exits ``expected_status``."""
    values = []
    for run in range(runs + 1):
        start = time.perf_counter()
        completed = subprocess.run(command, capture_output=True, check=False, env=environment)
        if run:
            values.append(time.perf_counter() - start)
        if completed.returncode != expected_status:
            raise SystemExit(
                f"{' '.join(command)} exited {completed.returncode}, expected {expected_status}: "
                f"{completed.stderr.decode(errors='replace').strip()}"
            )
    return values


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=7, help="fresh processes per command (default 7)")
    arguments = parser.parse_args()
    print(
        f"python {platform.python_version()}, {platform.machine()}, {os.cpu_count()} CPUs, {arguments.runs} runs each"
    )
    robotol = robotol_command()
    missing = str(Path(tempfile.gettempdir()) / "robotol-startup-bench-missing" / "study.toml")
    with tempfile.TemporaryDirectory(prefix="robotol-startup-bench-") as directory:
        environment = {key: value for key, value in os.environ.items() if key != "PYTHONDONTWRITEBYTECODE"}
        environment["PYTHONPYCACHEPREFIX"] = str(Path(directory) / "bytecode")
        cases: list[tuple[str, list[str], int]] = [("python -c pass", [sys.executable, "-c", "pass"], 0)]
        cases.append(("robotol --help", [*robotol, "--help"], 0))
        cases += [(f"robotol {name} --help", [*robotol, name, "--help"], 0) for name in subcommand_names()]
        cases.append(("robotol validate MISSING", [*robotol, "validate", missing], 2))
        out = str(Path(directory) / "out")
        cases.append(("robotol run MISSING --out DIR", [*robotol, "run", missing, "--out", out], 2))
        results = [(label, seconds(command, arguments.runs, status, environment)) for label, command, status in cases]
    floor = statistics.median(results[0][1])
    width = max(len(label) for label, _ in results)
    print(f"{'command':<{width}}  median     min  ratio to python -c pass")
    slowest = 0.0
    for label, values in results:
        median = statistics.median(values)
        if label != results[0][0]:
            slowest = max(slowest, median)
        print(f"{label:<{width}}  {median:5.3f} s {min(values):5.3f} s  {median / floor:5.1f}x")
    verdict = "within" if slowest <= TARGET_SECONDS else "over"
    print(f"slowest robotol command: median {slowest:.3f} s ({verdict} the {TARGET_SECONDS} s target)")


if __name__ == "__main__":
    main()
