"""docs/mechanisms.md and the catalog agree on every parameter's default: the doc's
table is the catalog's (`etrobo-dsl primitives --markdown`), and the defaults its prose
quotes are the catalog's too."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from etrobo_dsl.catalog import default_catalog
from etrobo_dsl.cli.main import main

DOC = (Path(__file__).resolve().parents[1] / "docs" / "mechanisms.md").read_text(encoding="utf-8")


def test_the_defaults_table_is_the_catalogs(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["primitives", "--markdown"]) == 0
    table = capsys.readouterr().out
    block = re.search(r"<!-- BEGIN generated: etrobo-dsl primitives --markdown -->\n(.*?)<!-- END generated -->",
                      DOC, re.S)
    assert block is not None
    assert block.group(1) == table, "run: etrobo-dsl primitives --markdown, and paste it into docs/mechanisms.md"
    catalog = default_catalog(plugins=False)
    assert table.count("\n") == 2 + len(list(catalog))


@pytest.mark.parametrize("prim, param, unit", [("t_junction", "length", "mm"), ("plan_route", "approach", "mm"),
                                               ("grey_marker", "low", "%"), ("grey_marker", "high", "%")])
def test_the_defaults_the_prose_quotes(prim: str, param: str, unit: str) -> None:
    spec = default_catalog(plugins=False).get(prim)
    assert spec is not None
    default = {p.name: p.default for p in spec.params}[param]
    assert isinstance(default, float)
    quoted = {"t_junction": f"default `length = {default:g} mm`", "plan_route": f"(default\n  {default:g} mm",
              "grey_marker": f"default band ({{low:g}}..{{high:g}} %)"}[prim]
    if prim == "grey_marker":
        d = {p.name: p.default for p in spec.params}
        quoted = quoted.format(low=d["low"], high=d["high"])
    assert quoted in DOC
