"""Every shipped strategy loads; an .etr and a .yaml with the same name give equal IR."""

from __future__ import annotations

from pathlib import Path

import pytest

from etrobo_dsl.lang import load_file, to_etr, to_yaml, load_text

ROOT = Path(__file__).resolve().parents[2]
FILES = sorted(p for d in ("strategies", "examples") for p in (ROOT / d).rglob("*")
               if p.suffix in (".etr", ".yaml", ".yml") and "strategy" in p.read_text(encoding="utf-8")[:2000]
               and not p.name.startswith("requirements"))
TWINS = sorted({p.with_suffix("") for p in FILES if p.suffix == ".etr"} &
               {p.with_suffix("") for p in FILES if p.suffix in (".yaml", ".yml")})


def _rel(p: Path) -> str:
    return str(p.relative_to(ROOT))


@pytest.mark.skipif(not FILES, reason="no shipped strategies yet")
@pytest.mark.parametrize("path", FILES, ids=_rel)
def test_shipped_file_loads_and_round_trips(path: Path) -> None:
    r = load_file(path)
    assert r.strategy is not None and not [d for d in r.diagnostics if d.code < "E100"], r.diagnostics
    assert load_text(to_etr(r.strategy), "x.etr").strategy == r.strategy
    assert load_text(to_yaml(r.strategy), "x.yaml").strategy == r.strategy


@pytest.mark.skipif(not TWINS, reason="no .etr/.yaml twins shipped yet")
@pytest.mark.parametrize("base", TWINS, ids=_rel)
def test_twins_give_equal_ir(base: Path) -> None:
    etr = load_file(base.with_suffix(".etr")).strategy
    yaml_path = base.with_suffix(".yaml") if base.with_suffix(".yaml").exists() else base.with_suffix(".yml")
    assert etr is not None and etr == load_file(yaml_path).strategy
