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

from etrobo_dsl.diagnostics import Diagnostic, Fix, Severity
from etrobo_dsl.lint.context import LintContext
from etrobo_dsl.lint.util import did_you_mean

CODE = "E501"
NAME = "unknown-course"
SEVERITY = Severity.ERROR


def check(ctx: LintContext) -> Iterator[Diagnostic]:
    name = ctx.strategy.course
    known = ctx.course_names
    if not name or not known or name in known:
        return
    hint, best = did_you_mean(name, known)
    span = ctx.word_span(ctx.strategy.span, name)
    yield Diagnostic(CODE, NAME, SEVERITY, f"unknown course '{name}'", span or ctx.strategy.span,
                     hint or "courses: " + ", ".join(known),
                     (Fix(span, best),) if span and best else ())
