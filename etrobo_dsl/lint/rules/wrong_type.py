"""A value has the wrong kind: a word where a quantity belongs, a profile where a
power belongs, an enum word outside its choices, a reading used as a condition,
a true/false detector compared with a number, or a bound value from an action
that produces none.

Each argument's kind is in the catalog (`etrobo-dsl primitives`): a quantity with a
dimension, one of a set of words (`edge=left|right`), a profile name, or a value
produced by an earlier action.

Failing example (etr):

    strategy demo
    plan {
      section go { do line_trace(edge=middle) until course_distance >= 1000 mm }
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
        do: line_trace(edge=middle)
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

CODE = "E302"
NAME = "wrong-type"
SEVERITY = Severity.ERROR


def check(ctx: LintContext) -> Iterator[Diagnostic]:
    return from_analysis(ctx, CODE, NAME, SEVERITY)
