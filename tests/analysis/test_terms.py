"""Term names: AxB parsing, also with factor names that contain an x."""

import pytest

from robotol.analysis import model_term, parse_term, term_name
from robotol.errors import DesignError, UnknownNameError


def test_parse_forms():
    names = ["theta1", "theta2", "max", "x"]
    assert parse_term("theta2xtheta1", names) == (0, 1)
    assert parse_term("theta1*max", names) == (0, 2)
    assert parse_term("max:x", names) == (2, 3)
    assert parse_term("maxxx", names) == (2, 3)
    assert parse_term(["x", "theta2"], names) == (1, 3)
    assert term_name((1, 3), names) == "theta2xx"


def test_errors():
    with pytest.raises(UnknownNameError, match="unknown factor 'z'"):
        parse_term("A*z", ["A"])
    with pytest.raises(DesignError, match="names a factor twice"):
        parse_term("A*A", ["A"])
    with pytest.raises(DesignError, match="ambiguous"):
        parse_term("axaxa", ["a", "axa"])


def test_model_terms_are_checked():
    assert model_term((1, 0), ["a", "b"]).factors == (0, 1)
    for bad in [(), (0, 0), (2,), (-1,)]:
        with pytest.raises(DesignError, match=r"expected distinct indices 0 \.\. 1"):
            model_term(bad, ["a", "b"])
