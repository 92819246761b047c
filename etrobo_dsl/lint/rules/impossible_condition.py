"""A condition can never hold: its comparisons leave a reading no value.

`on distance >= 300 mm and distance < 100 mm` never fires, whatever the robot does:
no distance is both. Each alternative of the condition (the parts joined by `or`) is
checked by interval reasoning over every reading it compares (`distance`, `sonar`,
`course_distance`, `elapsed` ...), units converted (`30 cm` is `300 mm`), params
folded to their values. A transition's event and guard are checked together, and so
is a section's `until` (a section whose `until` never holds never ends). Usually one
bound is the wrong way round or one number has the wrong unit.

Failing example (etr):

    strategy demo
    plan { run m() }
    machine m {
      initial a
      state a {
        do line_trace(edge=left)
        on distance >= 300 mm and distance < 100 mm -> finish
        timeout 5 s -> finish
      }
      final finish
    }

Passing example (etr):

    strategy demo
    plan { run m() }
    machine m {
      initial a
      state a {
        do line_trace(edge=left)
        on distance >= 100 mm and distance < 300 mm -> finish
        timeout 5 s -> finish
      }
      final finish
    }

Failing example (yaml):

    strategy: demo
    plan:
      - run: m
    machines:
      m:
        initial: a
        states:
          a:
            do: line_trace(edge=left)
            transitions: [{when: distance >= 300 mm and distance < 100 mm, goto: finish}]
            timeout: {after: 5 s, goto: finish}
          finish: final

Passing example (yaml):

    strategy: demo
    plan:
      - run: m
    machines:
      m:
        initial: a
        states:
          a:
            do: line_trace(edge=left)
            transitions: [{when: distance >= 100 mm and distance < 300 mm, goto: finish}]
            timeout: {after: 5 s, goto: finish}
          finish: final
"""

from __future__ import annotations

from typing import Iterator

from etrobo_dsl.diagnostics import Diagnostic, Severity
from etrobo_dsl.ir import Binary, Expr, Machine, Section, Span
from etrobo_dsl.lint.context import LintContext
from etrobo_dsl.lint.intervals import impossible
from etrobo_dsl.lint.types import expr_text

CODE = "W213"
NAME = "impossible-condition"
SEVERITY = Severity.WARNING


def check(ctx: LintContext) -> Iterator[Diagnostic]:
    for m in ctx.strategy.machines:
        for t in list(m.transitions) + [t for s in m.states for t in s.transitions]:
            cond = t.event if t.guard is None else Binary("and", t.event, t.guard)
            where = t.event.span if t.guard is None else t.span
            yield from _check(ctx, cond, m, where, f"`on ... -> {t.target}` never fires")
    for item in ctx.strategy.plan:
        if isinstance(item, Section) and item.until is not None:
            yield from _check(ctx, item.until, None, item.until.span,
                              f"section '{item.name}' never ends")


def _check(ctx: LintContext, cond: Expr, machine: Machine | None, where: Span | None,
           effect: str) -> Iterator[Diagnostic]:
    reading = impossible(ctx, cond, machine)
    if reading is not None:
        yield Diagnostic(CODE, NAME, SEVERITY, f"'{expr_text(cond)}' can never hold: no "
                         f"value of {reading} satisfies it, so {effect}", where,
                         f"check the bounds on {reading}: one is the wrong way round, or "
                         "has the wrong unit")
