"""The `course` header names no shipped course, or a course file that is missing or malformed.

Courses are data files in `etrobo_dsl/data/courses/` (`etrobo-dsl courses` lists
them); your own course is a quoted path, relative to the strategy file
(`course "../mine/R_x.yaml"`). The simulator and the scorer need the course the
strategy was written for. The check of shipped names is skipped while no course is
installed.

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
from etrobo_dsl.locate import course_file_problem, is_path

CODE = "E501"
NAME = "unknown-course"
SEVERITY = Severity.ERROR


def check(ctx: LintContext) -> Iterator[Diagnostic]:
    ref = ctx.course_ref
    if ref and is_path(ref):
        problem = course_file_problem(ref)
        if problem is not None:
            written = ctx.strategy.course if ctx.course_override is None else None
            span = ctx.word_span(ctx.strategy.span, written) if written else None
            hint = (f"'{written}' is read as {ref}: a relative path starts at the strategy "
                    "file's directory" if written and written != ref else None)
            yield Diagnostic(CODE, NAME, SEVERITY, problem, span or ctx.strategy.span, hint)
        return
    name = ref
    known = ctx.course_names
    if not name or not known or name in known:
        return
    span = ctx.word_span(ctx.strategy.span, name)
    hint, fixes = suggestion(name, known, span, "courses")
    yield Diagnostic(CODE, NAME, SEVERITY, f"unknown course '{name}'", span or ctx.strategy.span,
                     hint, fixes)
