"""Shipped strategies and examples: they load, lint without internal errors, and both
syntaxes of one strategy get the same findings (the IR is equal, so must the verdict be)."""

from __future__ import annotations

from pathlib import Path

import pytest

from etrobo_dsl.lint import check_strategy, discover, lint_file

lang = pytest.importorskip("etrobo_dsl.lang")
ROOT = Path(__file__).resolve().parents[2]
FILES = discover([str(ROOT / d) for d in ("strategies", "examples") if (ROOT / d).is_dir()])


@pytest.mark.parametrize("path", FILES or [None], ids=lambda p: Path(p).name if p else "none")
def test_shipped_file_loads_and_lints(path: str | None) -> None:
    if path is None:
        pytest.skip("nothing shipped yet")
    report = lint_file(path)
    assert not [d for d in report.diagnostics if d.code.startswith("E0")], report.diagnostics
    assert report.strategy is not None
    # the binder's entry point finds the same rule findings as the linter
    direct = check_strategy(report.strategy, source=report.source, path=path)
    assert {(d.code, d.message) for d in direct} == \
        {(d.code, d.message) for d in report.diagnostics if d.code != "E902"}


PAIRS = [(p, p[:-4] + ".yaml") for p in FILES if p.endswith(".etr") and
         Path(p[:-4] + ".yaml").exists()]


@pytest.mark.parametrize("etr,yaml", PAIRS or [(None, None)],
                         ids=lambda p: Path(p).name if p else "none")
def test_both_syntaxes_get_the_same_findings(etr: str | None, yaml: str | None) -> None:
    if etr is None or yaml is None:
        pytest.skip("no strategy shipped in both syntaxes")
    a, b = lang.load_file(etr).strategy, lang.load_file(yaml).strategy
    if a != b:  # the language layer's own IR-equality test reports this
        pytest.skip(f"{Path(etr).name} and {Path(yaml).name} are not the same strategy")
    assert [(d.code, d.message) for d in check_strategy(a)] == \
        [(d.code, d.message) for d in check_strategy(b)]
