"""The linter never crashes: mutated strategies in both syntaxes give diagnostics with
valid locations, whatever the loader could make of them."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from etrobo_dsl.lint import lint_text
from etrobo_dsl.lint.engine import all_rules

pytest.importorskip("etrobo_dsl.lang")
ROOT = Path(__file__).resolve().parents[2]


def _seeds() -> list[tuple[str, str]]:
    seeds = [(syntax, text) for r in all_rules()
             for (_kind, syntax), text in r.examples().items()]
    for p in sorted((ROOT / "strategies").glob("*_course.*")):
        seeds.append(("etr" if p.suffix == ".etr" else "yaml", p.read_text(encoding="utf-8")))
    return seeds


SEEDS = _seeds()
WORDS = ["done", "finish", "-", "0", "1 s", "mm", "->", "(", ")", "{", "}", ":", "  ", "\n",
         "state", "machine", "final", "layout", "t_junction", "profile", "run", "x()", "and",
         "not", "[", "]", "- ", "#", "etrobo: ignore[E1]", "budget 200 s", "req R"]


@st.composite
def mutated(draw: st.DrawFn) -> tuple[str, str]:
    syntax, text = draw(st.sampled_from(SEEDS))
    for _ in range(draw(st.integers(1, 4))):
        if not text:
            break
        i = draw(st.integers(0, len(text) - 1))
        j = draw(st.integers(i, min(len(text), i + 12)))
        op = draw(st.sampled_from(["delete", "insert", "replace", "dup_line"]))
        if op == "delete":
            text = text[:i] + text[j:]
        elif op == "insert":
            text = text[:i] + draw(st.sampled_from(WORDS)) + text[i:]
        elif op == "replace":
            text = text[:i] + draw(st.sampled_from(WORDS)) + text[j:]
        else:
            lines = text.splitlines(keepends=True)
            k = draw(st.integers(0, len(lines) - 1))
            text = "".join(lines[:k + 1] + lines[k:])
    return syntax, text


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(mutated())
def test_mutated_strategies_lint_without_crashing(case: tuple[str, str]) -> None:
    syntax, text = case
    report = lint_text(text, f"m.{syntax}")
    n_lines = max(1, len(text.splitlines()))
    for d in report.diagnostics:
        assert d.code and d.name and d.message
        if d.span is not None and d.span.file == f"m.{syntax}":
            assert 1 <= d.span.line <= n_lines + 1, d
            assert d.span.column >= 1, d
