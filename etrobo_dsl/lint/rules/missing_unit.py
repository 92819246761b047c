"""A number without a unit where a physical quantity is expected.

`1000` could be millimetres or centimetres; the linter never guesses. Write the unit
(`1000 mm`, `1 m`); units of one dimension convert (mm/cm/m, deg/rad, ms/s).

Failing example (etr):

    strategy demo
    plan {
      section go { do line_trace(edge=left) until course_distance >= 1000 }
    }

Passing example (etr):

    strategy demo
    plan {
      section go { do line_trace(edge=left) until course_distance >= 1000 mm }
    }

Failing example (yaml):

    strategy: demo
    plan:
      - section: go
        do: line_trace(edge=left)
        until: course_distance >= 1000

Passing example (yaml):

    strategy: demo
    plan:
      - section: go
        do: line_trace(edge=left)
        until: course_distance >= 1000 mm
"""

from __future__ import annotations

from typing import Iterator

from etrobo_dsl.diagnostics import Diagnostic, Severity
from etrobo_dsl.lint.context import LintContext
from etrobo_dsl.lint.rules._view import from_analysis

CODE = "E303"
NAME = "missing-unit"
SEVERITY = Severity.ERROR


def check(ctx: LintContext) -> Iterator[Diagnostic]:
    return from_analysis(ctx, CODE, NAME, SEVERITY)
