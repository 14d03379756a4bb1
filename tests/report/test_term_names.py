"""What a report says about a term rests on the term, never on its display name: factor names that contain an
"x", or read "error" or "total", change nothing but the names in the text."""

import dataclasses
import sys
from pathlib import Path

from robotol.report import findings
from robotol.report.study_report import _anova_shown
from robotol.report.study_tables import anova_table
from robotol.study import run_study, study_from_text

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tests" / "study"))
from study_samples import SMALL_STUDY  # noqa: E402


def _findings(text: str) -> list[str]:
    return list(findings(run_study(study_from_text(text, origin="names.toml", base_directory="."))))


def _named(text: str, names: dict[str, str]) -> str:
    for parameter, name in names.items():
        text = text.replace(f'parameter = "{parameter}"\n', f'parameter = "{parameter}"\nname = "{name}"\n')
    return text


def _renamed(lines: list[str], names: dict[str, str]) -> list[str]:
    # Longest first, so that "theta1" is replaced before "a1" could match inside another name.
    result = []
    for line in lines:
        for old, new in sorted(names.items(), key=lambda item: -len(item[0])):
            line = line.replace(old, f"\0{new}\0")
        result.append(line.replace("\0", ""))
    return result


def test_a_factor_named_dx2_keeps_its_alias_findings():
    # Given columns 1, 2, 4, 6 of L8: theta2 on column 6 = 2x4 is aliased with L2 x theta1. Named "dx2", the main
    # effect was taken for an interaction (it contains an x) and its findings were lost.
    text = SMALL_STUDY.replace('interactions = [["theta1", "theta2"]]\n', "").replace("reference_case = 16\n", "")
    text = text.replace("[design.outer]", '[design.inner]\narray = "L8"\ncolumns = [1, 2, 4, 6]\n\n[design.outer]')
    plain = _findings(_named(text, {"theta2": "t2"}))
    odd = _findings(_named(text, {"theta2": "dx2"}))
    assert odd == [line.replace("t2", "dx2") for line in plain]
    assert any(line.startswith("dx2 is aliased with L2xtheta1") for line in odd)
    assert any("dx2 with L2xtheta1" in line for line in odd if line.startswith("The given design.inner.columns"))


def test_names_with_x_error_and_total_keep_every_finding():
    text = (ROOT / "examples" / "planar3_inline.toml").read_text(encoding="utf-8")
    text = text.replace('[estimators.montecarlo]\nsamples = 2000\ndistribution = "uniform"\nseed = 3\n', "")
    names = {"theta1": "x", "theta2": "error", "theta3": "xx", "a1": "total", "a2": "dx2"}
    odd_text = _named(text, names).replace('interactions = [["theta1", "theta2"]]', 'interactions = [["x", "error"]]')
    plain = _findings(text)
    odd = _findings(odd_text)
    assert odd == _renamed(plain, names)
    assert "Candidates to widen (not significant): total, dx2; confirm with a run at the wider tolerance." in odd
    result = run_study(study_from_text(odd_text, origin="names.toml", base_directory="."))
    analysis = result.analysis("position")
    kinds = [row.kind for row in analysis.anova.rows]
    assert kinds.count("error") == 1 and kinds.count("total") == 1
    table = anova_table(analysis)
    assert [row[0] for row in table.rows][-2:] == ["error", "total"]
    assert analysis.anova.row("error").term.factors == (1,)
    # The link length named "total" cannot move the orientation: its round-off SS is shown as 0 like any term's.
    # Its SS is exactly 0 here; at 1e-27 of rounding (another arm) it must be shown as 0 just the same.
    orientation = result.analysis("orientation")
    ss = orientation.anova.ss.copy()
    ss[3] = 1e-27
    rounded = dataclasses.replace(orientation, anova=dataclasses.replace(orientation.anova, ss=ss))
    shown = _anova_shown(rounded).rows
    assert [row[0] for row in shown] == ["x", "error", "xx", "total", "dx2", "xxerror", "error", "total"]
    assert shown[3][2] == 0.0 and shown[-1][2] > 0.0
