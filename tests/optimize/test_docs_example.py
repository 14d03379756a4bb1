"""The `[optimize]` section shown in docs/optimize.md is valid and gives what it should."""

import re
from pathlib import Path

import pytest

from robotol.study.optimization import optimize_study

ROOT = Path(__file__).resolve().parents[2]


def test_the_documented_section_runs_and_picks_the_papers_single_tightening(tmp_path):
    snippet = re.search(r"```toml\n(.*?)```", (ROOT / "docs" / "optimize.md").read_text(encoding="utf-8"), re.S)
    example = (ROOT / "examples" / "two_link_optimize.toml").read_text(encoding="utf-8")
    study = example[: example.index("[optimize]")] + snippet.group(1)
    study += '\n[optimize.costs.a2]\nmodel = "reciprocal"\na = 2.0\nb = 0.03\nbounds = [0.005, 0.1]\n'
    path = tmp_path / "documented.toml"
    path.write_text(study, encoding="utf-8")
    result = optimize_study(path)
    assert result.allocation.feasible
    # On the paper's two grades the cheapest set meeting 22 dB is its case 14: theta1 tight, everything else loose.
    assert result.user_tolerances == pytest.approx({"a1": 0.03, "a2": 0.03, "theta1": 0.15, "theta2": 0.3})
    assert result.allocation.sn_db == pytest.approx(22.384, abs=1e-3)
