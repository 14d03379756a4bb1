"""The key-line locator: table headers, arrays of tables, dotted keys, multi-line values."""

from robotol.locate import key_lines, line_of

TEXT = """\
schema_version = 1
[study]
name = "x"
description = \"\"\"two
[not.a.table]
lines\"\"\"
[[poses]]
joints_deg = [1,
  2]
[[poses]]
position = [1, 2, 3]
[estimators.montecarlo]
seed = 1
a.b = 2
"""


def test_every_key_is_placed_on_its_line():
    lines = key_lines(TEXT)
    assert lines[("schema_version",)] == 1
    assert lines[("study", "description")] == 4
    assert ("not", "a", "table") not in lines
    assert lines[("poses", 0, "joints_deg")] == 8
    assert lines[("poses", 1)] == 10
    assert lines[("poses", 1, "position")] == 11
    assert lines[("estimators", "montecarlo", "seed")] == 13
    assert lines[("estimators", "montecarlo", "a", "b")] == 14


def test_unknown_path_falls_back_to_nearest_ancestor():
    assert line_of(TEXT, ("poses", 1, "rpy_deg")) == 10
    assert line_of(TEXT, ("poses", 0, "joints_deg", 1)) == 8
    assert line_of(TEXT, ("nothing",)) is None
