"""More than one plan item is marked `goal`.

`goal` marks the plan item that passes the goal gate: the course `target` (REQ02)
covers the run from the start to there, and the budgets of the items after it (the
seed's Figure L, "within 30 s after the goal gate") do not count toward the target
(E401). A course has one goal gate, so only one item can pass it; with a second
mark it would be unclear where the target ends.

Failing example (etr):

    strategy demo
    target 45 s
    plan {
      section a { do line_trace(edge=left) until course_distance >= 1000 mm budget 20 s goal }
      section b { do line_trace(edge=left) until course_distance >= 2000 mm budget 20 s goal }
    }

Passing example (etr):

    strategy demo
    target 45 s
    plan {
      section a { do line_trace(edge=left) until course_distance >= 1000 mm budget 20 s goal }
      section b { do line_trace(edge=left) until course_distance >= 2000 mm budget 20 s }
    }

Failing example (yaml):

    strategy: demo
    target: 45 s
    plan:
      - {section: a, do: line_trace(edge=left), until: course_distance >= 1000 mm, budget: 20 s,
         goal: true}
      - {section: b, do: line_trace(edge=left), until: course_distance >= 2000 mm, budget: 20 s,
         goal: true}

Passing example (yaml):

    strategy: demo
    target: 45 s
    plan:
      - {section: a, do: line_trace(edge=left), until: course_distance >= 1000 mm, budget: 20 s,
         goal: true}
      - {section: b, do: line_trace(edge=left), until: course_distance >= 2000 mm, budget: 20 s}
"""

from __future__ import annotations

from typing import Iterator

from etrobo_dsl.diagnostics import Diagnostic, Severity
from etrobo_dsl.ir import PlanItem
from etrobo_dsl.lint.context import LintContext

CODE = "E404"
NAME = "second-goal"
SEVERITY = Severity.ERROR


def _what(item: PlanItem) -> str:
    return f"run '{item.label}'" if hasattr(item, "label") else f"section '{item.name}'"


def check(ctx: LintContext) -> Iterator[Diagnostic]:
    goals = [item for item in ctx.strategy.plan if item.goal]
    if not goals:
        return
    first = goals[0]
    for item in goals[1:]:
        line = f" (line {first.span.line})" if first.span is not None else ""
        yield Diagnostic(CODE, NAME, SEVERITY,
                         f"{_what(item)} is marked `goal`, but {_what(first)}{line} already "
                         "passes the goal gate",
                         item.span,
                         "keep `goal` only on the item that passes the goal gate; the target "
                         "(REQ02) counts the budgets up to it")
