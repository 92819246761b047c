"""A call names no action, condition or controller in the catalog, and no machine.

Actions (`do`, `entry`, `exit`, effects) must be catalog actions or machines of the
file; conditions (`on`, `until`, guards) must be catalog conditions; a profile's
controller must be `pid` or `advanced_pid`. `etrobo-dsl primitives` lists them all.
The hint suggests the closest name, and the fix replaces it.

Failing example (etr):

    strategy demo
    plan {
      section go { do line_trase(edge=left) until course_distance >= 1000 mm }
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
        do: line_trase(edge=left)
        until: course_distance >= 1000 mm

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

CODE = "E101"
NAME = "unknown-primitive"
SEVERITY = Severity.ERROR


def check(ctx: LintContext) -> Iterator[Diagnostic]:
    return from_analysis(ctx, CODE, NAME, SEVERITY)
