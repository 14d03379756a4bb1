"""A full factorial has no aliases: validate does not describe them (that cost minutes and gigabytes at 18 factors),
nor build ANOVA models to find aliasing it cannot have; orthogonal arrays are still described."""

import types

import pytest

import robotol.study.resolve as resolve_module
from robotol.cli import main
from robotol.design.factors import tolerance_factor
from robotol.study import load_study, study_from_text

JOINTS = 6


def _study(factor_count: int, inner: str = "full-factorial", pool: str = "") -> str:
    kinds = [(kind, joint) for kind in ("theta", "a", "d", "alpha") for joint in range(1, JOINTS + 1)]
    factors = "".join(
        f'[[factors]]\nparameter = "{kind}{joint}"\n'
        f"{'tolerances_deg' if kind in ('theta', 'alpha') else 'tolerances'} = [0.01, 0.02]\n"
        for kind, joint in kinds[:factor_count]
    )
    return (
        'schema_version = 1\n[study]\nname = "many"\n[robot]\nbuiltin = "puma560"\n[[poses]]\nname = "p"\n'
        f'joints_deg = [10, 20, 30, 40, 50, 60]\n{factors}[design.inner]\narray = "{inner}"\n'
        f"[estimators.analytic]\n[analysis]\npool = [{pool}]\n"
    )


def _refuse(*arguments, **keywords):
    raise AssertionError("a full factorial's aliases were described")


def test_twenty_factor_full_factorial_placement_is_not_described(monkeypatch):
    monkeypatch.setattr(resolve_module, "describe_placement", _refuse)
    study = study_from_text(_study(20), origin="many.toml", base_directory=".")
    factors = tuple(tolerance_factor(f"theta{index}", [0.01, 0.02], degrees=True) for index in range(1, 21))
    # The placement only needs the design's array and columns: a stand-in spares building 2^20 cases here.
    inner = types.SimpleNamespace(array="L1048576(2^20)", columns=tuple(range(20)), factors=factors)
    placement = resolve_module.inner_placement(study, inner)
    assert placement.aliases == () and placement.duplicate_runs == 0 and placement.resolution is None
    assert placement.method == "full-factorial"


def test_validate_on_a_full_factorial_skips_the_alias_search_and_fits(monkeypatch, tmp_path, capsys):
    monkeypatch.setattr(resolve_module, "describe_placement", _refuse)
    calls = []
    real_model = resolve_module.anova_model
    monkeypatch.setattr(resolve_module, "anova_model", lambda *a, **k: calls.append(k) or real_model(*a, **k))
    path = tmp_path / "many.toml"
    path.write_text(_study(8), encoding="utf-8")
    assert main(["validate", str(path)]) == 0
    assert "256 cases" in capsys.readouterr().out
    assert calls == []
    resolved = load_study(path)
    assert resolved.inner_placement.aliases == () and resolved.inner_placement.method == "full-factorial"


def test_full_factorial_pool_is_still_checked(tmp_path, capsys):
    path = tmp_path / "many.toml"
    path.write_text(_study(4, pool='"theta1", "nosuch"'), encoding="utf-8")
    assert main(["validate", str(path)]) == 2
    error = capsys.readouterr().err
    assert "analysis.pool[2]: term 'nosuch'" in error


@pytest.mark.parametrize("inner", ["L16", "L32"])
def test_an_orthogonal_array_is_still_described(inner):
    resolved = load_study(study_from_text(_study(8, inner=inner), origin="many.toml", base_directory="."))
    assert resolved.inner_placement.method != "full-factorial"
    assert resolved.inner_placement.resolution is not None
