"""Suite-wide pytest settings."""

import os

import pytest

# The numpy chain everywhere (subprocesses included), so that no test loads the compiled one halfway through by
# the automatic rule (it would count in a memory or timing check); tests/kinematics/test_compiled_chain.py sets
# the variable itself to check both paths and the rule.
os.environ["ROBOTOL_COMPILED"] = "0"


@pytest.hookimpl(tryfirst=True)
def pytest_configure(config: pytest.Config) -> None:
    # Show why a test was skipped in the default (-q) summary: "3 skipped" alone hides a missing headless
    # Chromium (CI installs it and fails without it, so a skip there is never silent).
    characters = config.option.reportchars
    if "s" not in characters and "a" not in characters and "A" not in characters:
        config.option.reportchars = characters + "s"
