"""Measured data: a CSV file with one row per inner run and one column per repeated measurement.

Format
------
- Comma-separated, UTF-8 (a leading byte-order mark is ignored; a binary or non-UTF-8 file is refused with the
  byte position, as a study file is). Lines that are blank or whose first non-space character is ``#`` are
  skipped (use them for provenance notes).
- Header row optional: the first non-comment row is a header when *none* of its cells reads as a number (for
  example ``y1,y2,y3``). A first row mixing numbers and text is data with text in a number column (an error).
- Every data row has the same number of cells (the header's count when there is one); each cell is a finite
  number in plain decimal notation (``12``, ``-0.5``, ``1.5e-3``; ``nan``, ``inf`` and ``1_0`` are refused).
- Rows are the inner runs in the array's run order; the number of rows must equal the array's runs.

Every problem raises ``DataFileError`` with one line naming the file, the line number and the bad cell.

Public names: ``Measurements``, ``read_measurements``, ``measured_sn``.
"""

from __future__ import annotations

import csv
import os
from dataclasses import dataclass

import numpy as np

from robotol.errors import DataFileError
from robotol.evaluate.sn import signal_to_noise, validate_sn_kind
from robotol.files import decode_text, parse_number, read_bounded

MAX_FILE_BYTES = 64 * 2**20
"""Largest measured-data file read, bytes (64 MiB: millions of measurements)."""


@dataclass(frozen=True)
class Measurements:
    """Measured responses read from a CSV file.

    Attributes
    ----------
    values : float array (runs, replicates), one row per inner run
    header : the column names of the header row, or None when the file has none
    source : the file path as given
    """

    values: np.ndarray
    header: tuple[str, ...] | None
    source: str

    @property
    def runs(self) -> int:
        """Number of runs (rows)."""
        return int(self.values.shape[0])

    @property
    def replicates(self) -> int:
        """Number of repeated measurements per run (columns)."""
        return int(self.values.shape[1])


def _looks_numeric(text: str) -> bool:
    # Lenient on purpose: a first row such as "1_0,2" is a data row with a bad cell (reported by the strict
    # parser), not a header.
    try:
        float(text)
    except ValueError:
        return False
    return True


def _decoded_text(path: str | os.PathLike[str], source: str) -> str:
    """The file's text; every problem (unreadable, too large, binary, not UTF-8) is one line, worded as for study
    files."""
    try:
        content = read_bounded(path, MAX_FILE_BYTES)
    except (OSError, ValueError) as error:
        # ValueError: a path with an embedded NUL character.
        reason = error.strerror if isinstance(error, OSError) and error.strerror else type(error).__name__
        raise DataFileError(f"{source}: cannot read the file: {reason}") from None
    if content is None:
        raise DataFileError(
            f"{source}: larger than {MAX_FILE_BYTES // 2**20} MiB; a measured-data CSV has one row per run"
        )
    try:
        return decode_text(content, "a measured-data CSV")
    except ValueError as error:
        raise DataFileError(f"{source}: {error}") from None


def read_measurements(path: str | os.PathLike[str], runs: int | None = None) -> Measurements:
    """Read and validate a measured-data CSV; ``runs`` is the expected number of rows (the array's runs)."""
    source = str(path)
    text = _decoded_text(path, source)
    numbered = [
        (number, row)
        for number, row in enumerate(csv.reader(text.splitlines()), start=1)
        if row and any(cell.strip() for cell in row) and not row[0].lstrip().startswith("#")
    ]
    if not numbered:
        raise DataFileError(f"{source}: empty file, expected one row per run with one column per measurement")
    header = None
    first_cells = [cell.strip() for cell in numbered[0][1]]
    if not any(_looks_numeric(cell) for cell in first_cells if cell):
        header = tuple(first_cells)
        numbered = numbered[1:]
        if not numbered:
            raise DataFileError(f"{source}: only a header row, no data rows")
    width = len(header) if header is not None else len(numbered[0][1])
    rows = []
    for number, row in numbered:
        cells = [cell.strip() for cell in row]
        if len(cells) != width:
            raise DataFileError(f"{source}: line {number}: {len(cells)} cells, expected {width} (missing cells?)")
        values = []
        for column, cell in enumerate(cells, start=1):
            if not cell:
                raise DataFileError(f"{source}: line {number}: column {column} is empty (missing value)")
            try:
                values.append(parse_number(cell))
            except ValueError as error:
                raise DataFileError(f"{source}: line {number}: column {column}: {error}") from None
        rows.append(values)
    if runs is not None and len(rows) != runs:
        raise DataFileError(f"{source}: {len(rows)} data rows, expected {runs} (one per run of the array)")
    array = np.array(rows, dtype=float)
    array.setflags(write=False)
    return Measurements(values=array, header=header, source=source)


def measured_sn(measurements: Measurements, kind: str = "smaller") -> np.ndarray:
    """S/N of each run (runs,) of ``kind`` ("smaller", "larger", "nominal", "nominal-variance").

    The nominal kinds need at least two measurements per run; larger-the-better needs positive values.
    """
    kind = validate_sn_kind(kind)
    if kind.startswith("nominal") and measurements.replicates < 2:
        raise DataFileError(
            f"{measurements.source}: S/N {kind!r} needs at least 2 measurements per run, the file has 1 column"
        )
    if kind == "larger":
        # -10 log10 mean(1 / y^2) cannot tell -5 from 5: larger-the-better is defined for positive responses.
        rows, columns = np.nonzero(measurements.values <= 0.0)
        if rows.size:
            value = measurements.values[rows[0], columns[0]]
            raise DataFileError(
                f"{measurements.source}: run {int(rows[0]) + 1}, measurement {int(columns[0]) + 1}: {value:g}; "
                "the 'larger' S/N needs positive measurements (> 0)"
            )
    # A non-finite S/N (zero, constant or overflowing measurements) is reported below in one line, so numpy's
    # RuntimeWarnings would only add lines to stderr.
    with np.errstate(over="ignore", divide="ignore", invalid="ignore"):
        values = signal_to_noise(measurements.values, kind, axis=1)
    bad = np.flatnonzero(~np.isfinite(values))
    if bad.size:
        raise DataFileError(
            f"{measurements.source}: run {int(bad[0]) + 1}: the {kind!r} S/N is not finite ({values[bad[0]]}); "
            "check for zero, constant or overflowing (|y| > 1e154) measurements"
        )
    return values
