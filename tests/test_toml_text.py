"""TOML parsing with a bound on nesting: deep files are a TOMLDecodeError, never a RecursionError."""

import tomllib

import pytest

from robotol.toml_text import MAX_NESTING, parse_toml


def _arrays(depth: int) -> str:
    # "x = [[...]]": the top-level table is one level, each array one more.
    return "x = " + "[" * (depth - 1) + "]" * (depth - 1)


def test_nesting_up_to_the_limit_is_parsed_as_tomllib_does():
    text = _arrays(MAX_NESTING) + "\n[a.b]\nc = { d = [1, 2] }\n"
    assert parse_toml(text) == tomllib.loads(text)


@pytest.mark.parametrize(
    "text",
    [
        _arrays(MAX_NESTING + 1),  # tomllib parses it; the limit refuses it
        "x = " + "[" * 100_000 + "]" * 100_000,  # tomllib itself would raise RecursionError
        "x = " + "{a=" * 2000 + "1" + "}" * 2000,
        "x" + ".a" * 2000 + " = 1",  # tomllib parses it; walking the tables recursively would not
    ],
    ids=["one level too deep", "arrays beyond the stack", "inline tables beyond the stack", "dotted keys"],
)
def test_deeper_nesting_is_a_decode_error(text):
    with pytest.raises(tomllib.TOMLDecodeError, match=f"nested more than {MAX_NESTING} levels deep"):
        parse_toml(text)
