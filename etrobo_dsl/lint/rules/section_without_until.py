"""A plan section has no `until` condition and its action never completes, so it never ends.

A section runs its action until its `until` condition holds. Without one it ends when
its action completes (`straight(distance=...)`, a machine reaching a final state); an
action that never completes by itself (`line_trace`) would run for ever and the next
section's gains would never take over.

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
from etrobo_dsl.ir import Call, Section
from etrobo_dsl.lint.context import LintContext
from etrobo_dsl.lint.util import given_args

CODE = "E502"
NAME = "section-without-until"
SEVERITY = Severity.ERROR


def _completes(ctx: LintContext, call: Call) -> bool:
    if call.func in ctx.machines:
        return True
    prim = ctx.catalog.get(call.func)
    # an unknown primitive is E101's finding, not this rule's
    return prim is None or prim.completes_with(given_args(prim, call))


def check(ctx: LintContext) -> Iterator[Diagnostic]:
    for item in ctx.strategy.plan:
        if isinstance(item, Section) and item.until is None and not _completes(ctx, item.do.call):
            yield Diagnostic(CODE, NAME, SEVERITY, f"section '{item.name}' has no `until` "
                             f"condition and '{item.do.call.func}' never completes, so it never ends", item.span,
                             "add e.g. `until course_distance >= 3900 mm`")
