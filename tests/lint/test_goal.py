"""E401 counts the budgets up to the `goal` item only; E404: a second `goal` item."""

from __future__ import annotations

import pytest

from etrobo_dsl.lint import lint_text

from tests.lint.cases import SYNTAXES


def plan(syntax: str, items: list[tuple[str, str, bool]], target: str = "45 s") -> str:
    """Sections (name, budget, goal?) in a row along the course."""
    if syntax == "etr":
        lines = ["strategy demo", f"target {target}", "plan {"]
        for i, (name, budget, goal) in enumerate(items, start=1):
            lines.append(f"  section {name} {{ do line_trace(edge=left) until course_distance >= "
                         f"{i * 1000} mm budget {budget}{' goal' if goal else ''} }}")
        return "\n".join(lines + ["}"]) + "\n"
    lines = ["strategy: demo", f"target: {target}", "plan:"]
    for i, (name, budget, goal) in enumerate(items, start=1):
        lines += [f"  - section: {name}", "    do: line_trace(edge=left)",
                  f"    until: course_distance >= {i * 1000} mm", f"    budget: {budget}"]
        if goal:
            lines.append("    goal: true")
    return "\n".join(lines) + "\n"


def _codes(text: str, syntax: str) -> list[str]:
    return [d.code for d in lint_text(text, f"t.{syntax}").diagnostics]


@pytest.mark.parametrize("syntax", SYNTAXES)
def test_budgets_after_the_goal_do_not_count(syntax: str) -> None:
    # the R course's shape: 20 s + 20 s to the goal gate, then 30 s for Figure L
    items = [("gate_r", "20 s", False), ("to_goal", "20 s", True), ("figure_l", "30 s", False)]
    assert "E401" not in _codes(plan(syntax, items), syntax)
    # without the mark every budget counts: 70 s > 45 s
    unmarked = [(n, b, False) for n, b, _ in items]
    report = lint_text(plan(syntax, unmarked), f"t.{syntax}")
    (d,) = [d for d in report.diagnostics if d.code == "E401"]
    assert "70 s" in d.message and "`goal`" in (d.hint or "")
    assert d.span is not None and d.span.line == (6 if syntax == "etr" else 15)


@pytest.mark.parametrize("syntax", SYNTAXES)
def test_budgets_up_to_the_goal_still_must_fit(syntax: str) -> None:
    items = [("gate_r", "30 s", False), ("to_goal", "20 s", True), ("figure_l", "30 s", False)]
    report = lint_text(plan(syntax, items), f"t.{syntax}")
    (d,) = [d for d in report.diagnostics if d.code == "E401"]
    assert "50 s" in d.message and "`goal`" not in (d.hint or "")
    assert d.span is not None and d.span.line == (5 if syntax == "etr" else 11)


@pytest.mark.parametrize("syntax", SYNTAXES)
def test_the_goal_item_itself_counts(syntax: str) -> None:
    items = [("gate_r", "20 s", False), ("to_goal", "30 s", True)]
    assert "E401" in _codes(plan(syntax, items), syntax)


@pytest.mark.parametrize("syntax", SYNTAXES)
def test_second_goal_is_an_error_naming_the_first(syntax: str) -> None:
    items = [("a", "10 s", True), ("b", "10 s", False), ("c", "10 s", True)]
    report = lint_text(plan(syntax, items), f"t.{syntax}")
    (d,) = [d for d in report.diagnostics if d.code == "E404"]
    assert d.name == "second-goal" and d.is_error
    assert "section 'c' is marked `goal`, but section 'a' (line 4)" in d.message
    assert d.span is not None and d.span.line == (6 if syntax == "etr" else 13)
    one = [("a", "10 s", True), ("b", "10 s", False), ("c", "10 s", False)]
    assert "E404" not in _codes(plan(syntax, one), syntax)


def test_second_goal_on_run_items() -> None:
    text = ("strategy demo\nplan {\n  run m as first goal\n  run m as second goal\n}\n"
            "machine m { initial a state a { do stop() on done -> f } final f }\n")
    (d,) = [d for d in lint_text(text, "t.etr").diagnostics if d.code == "E404"]
    assert "run 'second' is marked `goal`, but run 'first' (line 3)" in d.message
