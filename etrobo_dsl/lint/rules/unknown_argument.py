"""A call passes an argument the primitive or machine does not take.

Each primitive's arguments are listed by `etrobo-dsl primitives`; a machine's are its
declared parameters (`machine figure_l(back = 15 mm)`). An argument given twice, or
more positional arguments than the call takes, is reported too.

Failing example (etr):

    strategy demo
    plan {
      section go { do line_trace(edge=left, sped=40 %) until course_distance >= 1000 mm }
    }

Passing example (etr):

    strategy demo
    plan {
      section go { do line_trace(edge=left, speed=40 %) until course_distance >= 1000 mm }
    }

Failing example (yaml):

    strategy: demo
    plan:
      - section: go
        do: line_trace(edge=left, sped=40 %)
        until: course_distance >= 1000 mm

Passing example (yaml):

    strategy: demo
    plan:
      - section: go
        do: line_trace(edge=left, speed=40 %)
        until: course_distance >= 1000 mm
"""

from __future__ import annotations

from typing import Iterator

from etrobo_dsl.diagnostics import Diagnostic, Severity
from etrobo_dsl.lint.context import LintContext
from etrobo_dsl.lint.rules._view import from_analysis

CODE = "E106"
NAME = "unknown-argument"
SEVERITY = Severity.ERROR


def check(ctx: LintContext) -> Iterator[Diagnostic]:
    return from_analysis(ctx, CODE, NAME, SEVERITY)
