"""The `target`, or the budgets without a target, exceed the course's time limit.

A run ends at the course's time limit (the course file's `time_limit_s`; 120 s, the
2015 rules' limit per run, when the course does not say — docs/facts.md). A target or a
budget total above it can never be met.

Failing example (etr):

    strategy demo
    target 150 s
    plan {
      section go { do line_trace(edge=left) until course_distance >= 1000 mm }
    }

Passing example (etr):

    strategy demo
    target 45 s
    plan {
      section go { do line_trace(edge=left) until course_distance >= 1000 mm }
    }

Failing example (yaml):

    strategy: demo
    target: 150 s
    plan:
      - section: go
        do: line_trace(edge=left)
        until: course_distance >= 1000 mm

Passing example (yaml):

    strategy: demo
    target: 45 s
    plan:
      - section: go
        do: line_trace(edge=left)
        until: course_distance >= 1000 mm
"""

from __future__ import annotations

from typing import Iterator

from etrobo_dsl.diagnostics import Diagnostic, Severity
from etrobo_dsl.lint.context import LintContext
from etrobo_dsl.units import format_quantity

CODE = "E403"
NAME = "over-time-limit"
SEVERITY = Severity.ERROR

#: docs/facts.md: "Time limit 120 s per run" (2015 Advanced class rules)
DEFAULT_TIME_LIMIT_S = 120.0


def check(ctx: LintContext) -> Iterator[Diagnostic]:
    st = ctx.strategy
    limit = ctx.course_time_limit()
    source = f"course '{st.course}'" if limit is not None else "the contest rules"
    limit = DEFAULT_TIME_LIMIT_S if limit is None else limit
    shown = format_quantity(limit, "s")
    if st.target is not None:
        target = ctx.analysis.time_of(st.target)
        if target is not None and target > limit:
            yield Diagnostic(CODE, NAME, SEVERITY, f"target {format_quantity(target, 's')} is "
                             f"longer than the time limit {shown} of {source}", st.target.span,
                             "a run ends at the time limit; aim below it")
        return
    total = 0.0
    for item in st.plan:
        budget = ctx.analysis.time_of(item.budget) if item.budget is not None else None
        total += budget or 0.0
        if total > limit:
            # an item without a budget crosses only a limit of zero or less (a course file's)
            span = item.budget.span if item.budget is not None else item.span
            yield Diagnostic(CODE, NAME, SEVERITY, f"the budgets up to here add up to "
                             f"{format_quantity(total, 's')}, longer than the time limit "
                             f"{shown} of {source}", span,
                             "shorten the budgets, or set a `target` for the course")
            return
