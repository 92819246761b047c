"""A quantity has the wrong dimension: a time where a length is expected, a reading
compared with a value of another dimension (`distance >= 3 s`), arithmetic between
different dimensions, or a unit the language does not know.

Failing example (etr):

    strategy demo
    plan {
      section go { do line_trace(edge=left) until course_distance >= 3 s }
    }

Passing example (etr):

    strategy demo
    plan {
      section go { do line_trace(edge=left) until course_distance >= 3000 mm }
    }

Failing example (yaml):

    strategy: demo
    plan:
      - section: go
        do: line_trace(edge=left)
        until: course_distance >= 3 s

Passing example (yaml):

    strategy: demo
    plan:
      - section: go
        do: line_trace(edge=left)
        until: course_distance >= 3000 mm
"""

from __future__ import annotations

from typing import Iterator

from etrobo_dsl.diagnostics import Diagnostic, Severity
from etrobo_dsl.lint.context import LintContext
from etrobo_dsl.lint.rules._view import from_analysis

CODE = "E304"
NAME = "wrong-dimension"
SEVERITY = Severity.ERROR


def check(ctx: LintContext) -> Iterator[Diagnostic]:
    return from_analysis(ctx, CODE, NAME, SEVERITY)
