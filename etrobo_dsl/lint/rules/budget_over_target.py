"""The plan's time budgets add up to more than the strategy's `target` (REQ02).

A budget is a checkpoint: the time from the end of the previous budgeted item (or the
start) to the end of this one. The budgets of one course run in sequence, so their
sum is the time at the last checkpoint and must fit in the course target (the seed:
R course 45 s, L course 80 s).

The target is the run time from the start to the goal gate. Items after the goal
gate (the seed's Figure L, "within 30 s after the goal gate") have budgets of their
own that do not count toward it: mark the item that passes the goal gate with
`goal`, and only the budgets up to and including it are added up.

Failing example (etr):

    strategy demo
    target 30 s
    plan {
      section a { do line_trace(edge=left) until course_distance >= 1000 mm budget 20 s }
      section b { do line_trace(edge=left) until course_distance >= 2000 mm budget 20 s }
    }

Passing example (etr):

    strategy demo
    target 30 s
    plan {
      section a { do line_trace(edge=left) until course_distance >= 1000 mm budget 20 s goal }
      section b { do line_trace(edge=left) until course_distance >= 2000 mm budget 20 s }
    }

Failing example (yaml):

    strategy: demo
    target: 30 s
    plan:
      - {section: a, do: line_trace(edge=left), until: course_distance >= 1000 mm, budget: 20 s}
      - {section: b, do: line_trace(edge=left), until: course_distance >= 2000 mm, budget: 20 s}

Passing example (yaml):

    strategy: demo
    target: 30 s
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
from etrobo_dsl.units import format_quantity

CODE = "E401"
NAME = "budget-over-target"
SEVERITY = Severity.ERROR


def check(ctx: LintContext) -> Iterator[Diagnostic]:
    st = ctx.strategy
    target = ctx.analysis.time_of(st.target) if st.target is not None else None
    if target is None:
        return
    total = 0.0
    for item in _to_goal(st.plan):
        if item.budget is None:
            continue
        budget = ctx.analysis.time_of(item.budget)
        if budget is None:
            continue
        total += budget
        if total > target + 1e-9:
            yield Diagnostic(CODE, NAME, SEVERITY,
                             f"the budgets up to here add up to {format_quantity(total, 's')}, "
                             f"more than the target {format_quantity(target, 's')}",
                             item.budget.span,
                             "shorten the budgets or raise the target (REQ02)" +
                             ("" if any(i.goal for i in st.plan) else
                              "; if later items run after the goal gate, mark the item "
                              "that passes it with `goal`"))
            return


def _to_goal(plan: tuple[PlanItem, ...]) -> tuple[PlanItem, ...]:
    """The items the target covers: up to and including the first `goal` item (a second
    one is E404's finding), or the whole plan when none is marked."""
    for i, item in enumerate(plan):
        if item.goal:
            return plan[:i + 1]
    return plan
