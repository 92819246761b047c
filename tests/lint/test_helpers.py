"""The helpers the rules share: suggestions with fixes, state exits, rooted graphs."""

from __future__ import annotations

from etrobo_dsl.ir import Span
from etrobo_dsl.lang import load_text
from etrobo_dsl.lint.context import LintContext
from etrobo_dsl.lint.flow import exits
from etrobo_dsl.lint.util import suggestion

WHERE = Span("t.etr", 3, 5, 3, 10)


def _context(text: str) -> LintContext:
    loaded = load_text(text, "t.etr")
    assert loaded.strategy is not None and not loaded.diagnostics
    return LintContext(loaded.strategy, source=text, path="t.etr")

MACHINES = """strategy demo
plan { run m() run n() }
machine m {
  initial a
  state a { do stop() on done -> b timeout 2 s -> finish }
  state b { do stop() on done -> finish }
  final finish
}
machine n {
  initial nowhere
  state x { do stop() on done -> done_x }
  final done_x
}
"""


def test_suggestion_offers_the_close_name_with_a_fix() -> None:
    hint, fixes = suggestion("fnish", ["a", "finish"], WHERE, "states")
    assert hint == "did you mean 'finish'?"
    assert [(f.span, f.replacement) for f in fixes] == [(WHERE, "finish")]


def test_suggestion_without_a_span_gives_no_fix() -> None:
    hint, fixes = suggestion("fnish", ["finish"], None)
    assert hint == "did you mean 'finish'?" and fixes == ()


def test_suggestion_lists_the_candidates_when_nothing_is_close() -> None:
    assert suggestion("zzz", {"a": 1, "b": 2}, WHERE, "states") == ("states: a, b", ())
    assert suggestion("zzz", ["a", "b"], WHERE) == (None, ())
    assert suggestion("zzz", [], WHERE, "states") == (None, ())


def test_exits_are_transitions_then_timeout() -> None:
    ctx = _context(MACHINES)
    a = ctx.strategy.machines[0].states[0]
    assert [target for target, _span in exits(a)] == ["b", "finish"]
    assert all(span is not None for _target, span in exits(a))


def test_rooted_skips_a_machine_whose_initial_is_not_a_state() -> None:
    ctx = _context(MACHINES)
    assert [m.name for m, _graph in ctx.flow.rooted()] == ["m"]
    assert [(m.name, s.name) for m, s in ctx.each_state()] == [
        ("m", "a"), ("m", "b"), ("m", "finish"), ("n", "x"), ("n", "done_x")]
