"""The suite's own pytest settings."""


def test_skip_reasons_are_shown_in_the_default_summary(pytestconfig):
    characters = pytestconfig.option.reportchars
    assert "s" in characters or "a" in characters or "A" in characters
