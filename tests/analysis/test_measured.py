"""Measured-data CSV: reading, header detection, one-line errors, S/N per row."""

import numpy as np
import pytest

from robotol.analysis import measured_sn, read_measurements
from robotol.errors import DataFileError, UnknownNameError


def _write(tmp_path, text, name="data.csv"):
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def test_with_header_comments_and_blank_lines(tmp_path):
    path = _write(tmp_path, "# robot X, 2024-01-01\ny1,y2\n0.1,0.2\n\n0.3 , 0.4\n")
    data = read_measurements(path, runs=2)
    assert data.header == ("y1", "y2")
    np.testing.assert_array_equal(data.values, [[0.1, 0.2], [0.3, 0.4]])
    assert (data.runs, data.replicates) == (2, 2)
    # -10 log10((0.01 + 0.04) / 2) = 16.0206 dB
    assert measured_sn(data)[0] == pytest.approx(-10 * np.log10(0.025))


def test_without_header(tmp_path):
    data = read_measurements(_write(tmp_path, "1,2,3\n4,5,6\n"))
    assert data.header is None and data.values.shape == (2, 3)
    np.testing.assert_allclose(measured_sn(data, "nominal"), 10 * np.log10(np.array([4.0, 25.0]) / 1.0))


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("", "empty file"),
        ("# only a note\n\n", "empty file"),
        ("y1,y2\n", "only a header row"),
        ("1,2\n3\n", "line 2: 1 cells, expected 2 (missing cells?)"),
        ("1,2\n3,\n", "line 2: column 2 is empty (missing value)"),
        ("y1,y2\n1,2\n3,abc\n", "line 3: column 2: 'abc' is not a number"),
        ("1,abc\n3,4\n", "line 1: column 2: 'abc' is not a number"),
        ("1,2\nnan,4\n", "line 2: column 1: 'nan' is not a finite number"),
        ("1,inf\n", "line 1: column 2: 'inf' is not a finite number"),
        ("1,2\n3,4\n5,6\n", "3 data rows, expected 4 (one per run of the array)"),
    ],
)
def test_bad_files_give_one_line_errors(tmp_path, text, message):
    path = _write(tmp_path, text)
    with pytest.raises(DataFileError) as caught:
        read_measurements(path, runs=4)
    assert message in str(caught.value)
    assert str(caught.value).startswith(str(path))
    assert "\n" not in str(caught.value)


def test_unreadable_files(tmp_path):
    with pytest.raises(DataFileError, match="cannot read the file"):
        read_measurements(tmp_path / "missing.csv")
    path = tmp_path / "binary.csv"
    path.write_bytes(b"\xff\xfe\x00")
    with pytest.raises(DataFileError, match="is a binary file, not a measured-data CSV"):
        read_measurements(path)


def test_a_latin1_file_is_refused_with_the_byte_position(tmp_path):
    path = _write(tmp_path, "")
    path.write_bytes("y1,y2\n1.0,2.0\n3.0,caf\xe9\n".encode("latin-1"))
    with pytest.raises(DataFileError, match=r"is not UTF-8 text \(byte 21: b'\\xe9'\)"):
        read_measurements(path)


def test_a_byte_order_mark_before_a_header_less_file_is_ignored(tmp_path):
    path = _write(tmp_path, "")
    path.write_bytes(b"\xef\xbb\xbf1.0,2.0\n3.0,4.0\n")
    measurements = read_measurements(path)
    assert measurements.header is None
    assert measurements.values.tolist() == [[1.0, 2.0], [3.0, 4.0]]


@pytest.mark.parametrize("cell", ["1_0", "0x1", "1e999"])
def test_a_cell_is_parsed_strictly(tmp_path, cell):
    path = _write(tmp_path, f"1.0,2.0\n3.0,{cell}\n")
    with pytest.raises(DataFileError, match=r"line 2: column 2: .* is not a (finite )?number"):
        read_measurements(path)


def test_sn_kind_checks(tmp_path):
    one_column = read_measurements(_write(tmp_path, "1\n2\n"))
    with pytest.raises(DataFileError, match="needs at least 2 measurements per run"):
        measured_sn(one_column, "nominal")
    with pytest.raises(UnknownNameError, match="valid kinds"):
        measured_sn(one_column, "median")
    zeros = read_measurements(_write(tmp_path, "0,0\n1,2\n", "zeros.csv"))
    with pytest.raises(DataFileError, match="run 1: the 'smaller' S/N is not finite"):
        measured_sn(zeros)
