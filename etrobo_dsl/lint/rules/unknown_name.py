"""A name in an expression is no param, machine parameter, produced value or condition.

Names in conditions and argument values resolve, in this order, to a machine
parameter, a `param`, a value produced by an action (`-> layout`), a condition
primitive (`t_junction`) or a bare enum word (`left`). Anything else is a typo or a
missing declaration.

Failing example (etr):

    strategy demo
    param goal = 1000 mm
    plan {
      section go { do line_trace(edge=left) until course_distance >= gaol }
    }

Passing example (etr):

    strategy demo
    param goal = 1000 mm
    plan {
      section go { do line_trace(edge=left) until course_distance >= goal }
    }

Failing example (yaml):

    strategy: demo
    params:
      goal: 1000 mm
    plan:
      - section: go
        do: line_trace(edge=left)
        until: course_distance >= gaol

Passing example (yaml):

    strategy: demo
    params:
      goal: 1000 mm
    plan:
      - section: go
        do: line_trace(edge=left)
        until: course_distance >= goal
"""

from __future__ import annotations

from typing import Iterator

from etrobo_dsl.diagnostics import Diagnostic, Severity
from etrobo_dsl.lint.context import LintContext
from etrobo_dsl.lint.rules._view import from_analysis

CODE = "E103"
NAME = "unknown-name"
SEVERITY = Severity.ERROR


def check(ctx: LintContext) -> Iterator[Diagnostic]:
    return from_analysis(ctx, CODE, NAME, SEVERITY)
