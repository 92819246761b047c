"""A `profile=` argument names no profile declared in the file.

Control profiles are declared once (`profile curve = advanced_pid(...)`) and referred
to by name from each section and state that traces the line; a misspelt name would
leave the trace without its gains.

Failing example (etr):

    strategy demo
    profile curve = pid(kp=1.2)
    plan {
      section go { do line_trace(edge=left, profile=curv) until course_distance >= 1000 mm }
    }

Passing example (etr):

    strategy demo
    profile curve = pid(kp=1.2)
    plan {
      section go { do line_trace(edge=left, profile=curve) until course_distance >= 1000 mm }
    }

Failing example (yaml):

    strategy: demo
    profiles:
      curve: pid(kp=1.2)
    plan:
      - section: go
        do: line_trace(edge=left, profile=curv)
        until: course_distance >= 1000 mm

Passing example (yaml):

    strategy: demo
    profiles:
      curve: pid(kp=1.2)
    plan:
      - section: go
        do: line_trace(edge=left, profile=curve)
        until: course_distance >= 1000 mm
"""

from __future__ import annotations

from typing import Iterator

from etrobo_dsl.diagnostics import Diagnostic, Severity
from etrobo_dsl.lint.context import LintContext
from etrobo_dsl.lint.rules._view import from_analysis

CODE = "E102"
NAME = "unknown-profile"
SEVERITY = Severity.ERROR


def check(ctx: LintContext) -> Iterator[Diagnostic]:
    return from_analysis(ctx, CODE, NAME, SEVERITY)
