"""The `course` header names no shipped course.

Courses are data files in `etrobo_dsl/data/courses/` (`etrobo-dsl courses` lists
them); the simulator and the scorer need the course the strategy was written for.
The check is skipped while no course is installed.

Failing example (etr):

    strategy demo
    course RR
    plan {
      section go { do line_trace(edge=left) until course_distance >= 1000 mm }
    }

Passing example (etr):

    strategy demo
    course R
    plan {
      section go { do line_trace(edge=left) until course_distance >= 1000 mm }
    }

Failing example (yaml):

    strategy: demo
    course: RR
    plan:
      - section: go
        do: line_trace(edge=left)
        until: course_distance >= 1000 mm

Passing example (yaml):

    strategy: demo
    course: R
    plan:
      - section: go
        do: line_trace(edge=left)
        until: course_distance >= 1000 mm
"""

from __future__ import annotations

from typing import Iterator

from etrobo_dsl.diagnostics import Diagnostic, Severity
from etrobo_dsl.lint.context import LintContext
from etrobo_dsl.lint.util import suggestion

CODE = "E501"
NAME = "unknown-course"
SEVERITY = Severity.ERROR


def check(ctx: LintContext) -> Iterator[Diagnostic]:
    name = ctx.strategy.course
    known = ctx.course_names
    if not name or not known or name in known:
        return
    span = ctx.word_span(ctx.strategy.span, name)
    hint, fixes = suggestion(name, known, span, "courses")
    yield Diagnostic(CODE, NAME, SEVERITY, f"unknown course '{name}'", span or ctx.strategy.span,
                     hint, fixes)
