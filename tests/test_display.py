"""The notebook display mixin: a bounded repr, an HTML view, frames with units, read-only arrays."""

from dataclasses import dataclass

import numpy as np
import pytest

from robotol.display import MAX_REPR_LINES, Displayed, frame_from_columns, freeze_arrays, readonly


@dataclass(frozen=True, repr=False)
class _Lines(Displayed):
    count: int

    def _summary_lines(self) -> list[str]:
        return [f"Lines <{self.count}>", *(f"line {index}" for index in range(self.count))]

    def to_frame(self):
        return frame_from_columns("_Lines.to_frame", {"index": range(self.count)}, {"index": "1"})


def test_repr_is_bounded():
    assert repr(_Lines(3)).splitlines() == ["Lines <3>", "line 0", "line 1", "line 2"]
    long = repr(_Lines(100)).splitlines()
    assert len(long) == MAX_REPR_LINES
    assert long[-1] == "... (82 more lines)"


def test_html_escapes_and_holds_the_frame():
    pytest.importorskip("pandas")
    text = _Lines(2)._repr_html_()
    assert "Lines &lt;2&gt;" in text
    assert "<table" in text


def test_frame_units_and_unknown_unit_column():
    pytest.importorskip("pandas")
    frame = _Lines(2).to_frame()
    assert list(frame.columns) == ["index"]
    assert frame.attrs["units"] == {"index": "1"}
    with pytest.raises(ValueError, match="do not exist"):
        frame_from_columns("x", {"a": [1]}, {"b": "mm"})


def test_readonly_copies():
    source = np.arange(3.0)
    held = readonly(source)
    source[0] = 5.0
    assert held[0] == 0.0
    with pytest.raises(ValueError):
        held[0] = 1.0


def test_freeze_arrays_copies_writable_arrays_and_keeps_read_only_ones():
    import dataclasses

    @dataclasses.dataclass(frozen=True)
    class _Held:
        writable: np.ndarray
        shared: np.ndarray
        count: int = 3

        def __post_init__(self):
            freeze_arrays(self)

    source = np.arange(3)
    fixed = readonly([1.0, 2.0])
    held = _Held(source, fixed)
    source[0] = 7
    assert held.writable[0] == 0 and held.writable.dtype == source.dtype
    assert held.shared is fixed and held.count == 3
    with pytest.raises(ValueError, match="read-only"):
        held.writable[0] = 1
