"""Suite-wide pytest settings."""

import pytest


@pytest.hookimpl(tryfirst=True)
def pytest_configure(config: pytest.Config) -> None:
    # Show why a test was skipped in the default (-q) summary: "3 skipped" alone hides a missing headless
    # Chromium (CI installs it and fails without it, so a skip there is never silent).
    characters = config.option.reportchars
    if "s" not in characters and "a" not in characters and "A" not in characters:
        config.option.reportchars = characters + "s"
