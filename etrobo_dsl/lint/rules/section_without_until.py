"""A plan section has no `until` condition, so it never ends.

A section runs its action until its `until` condition holds; the next section's
gains never take over without one.

Failing example (etr):

    strategy demo
    plan {
      section go { do line_trace(edge=left) }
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
from etrobo_dsl.ir import Section
from etrobo_dsl.lint.context import LintContext

CODE = "E502"
NAME = "section-without-until"
SEVERITY = Severity.ERROR


def check(ctx: LintContext) -> Iterator[Diagnostic]:
    for item in ctx.strategy.plan:
        if isinstance(item, Section) and item.until is None:
            yield Diagnostic(CODE, NAME, SEVERITY, f"section '{item.name}' has no `until` "
                             "condition and never ends", item.span,
                             "add e.g. `until course_distance >= 3900 mm`")
