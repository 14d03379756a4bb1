"""Bounded reads of user files, and the strict parser of numbers users type."""

import os

import pytest

from robotol.files import parse_number, read_bounded


def test_read_bounded_returns_the_bytes_up_to_the_limit(tmp_path):
    path = tmp_path / "a.bin"
    path.write_bytes(b"12345")
    assert read_bounded(path, 5) == b"12345"
    assert read_bounded(path, 4) is None


def test_read_bounded_refuses_a_device_that_never_ends():
    with pytest.raises(OSError, match="is a character device, not a regular file"):
        read_bounded("/dev/zero", 1024)


def test_read_bounded_refuses_a_fifo_without_waiting_for_a_writer(tmp_path):
    fifo = tmp_path / "pipe.toml"
    os.mkfifo(fifo)
    with pytest.raises(OSError, match=r"is a FIFO \(named pipe\), not a regular file"):
        read_bounded(fifo, 1024)


@pytest.mark.parametrize(
    ("text", "value"), [("12", 12.0), ("-0.5", -0.5), (" 1.5e-3 ", 1.5e-3), (".5", 0.5), ("5.", 5.0), ("+2E2", 200.0)]
)
def test_parse_number_reads_plain_decimal_numbers(text, value):
    assert parse_number(text) == value


@pytest.mark.parametrize("text", ["1_0", "0x10", "1,5", "", "abc", "1e", "--1", "½", "١٢"])
def test_parse_number_refuses_what_is_not_a_plain_number(text):
    with pytest.raises(ValueError, match="is not a number"):
        parse_number(text)


@pytest.mark.parametrize("text", ["nan", "-inf", "Infinity", "1e999"])
def test_parse_number_refuses_non_finite_numbers(text):
    with pytest.raises(ValueError, match="is not a finite number"):
        parse_number(text)
