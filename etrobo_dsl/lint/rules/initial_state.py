"""A machine has no `initial` state, or its `initial` names a state it does not have.

A machine starts in its initial state; without one (or with a misspelt one) it has
nowhere to begin.

Failing example (etr):

    strategy demo
    plan { run m() }
    machine m {
      initial strat
      state start { do drive(left=30 %, right=30 %, distance=100 mm) on done -> finish }
      final finish
    }

Passing example (etr):

    strategy demo
    plan { run m() }
    machine m {
      initial start
      state start { do drive(left=30 %, right=30 %, distance=100 mm) on done -> finish }
      final finish
    }

Failing example (yaml):

    strategy: demo
    plan:
      - run: m
    machines:
      m:
        initial: strat
        states:
          start:
            do: drive(left=30 %, right=30 %, distance=100 mm)
            transitions: [{when: done, goto: finish}]
          finish: final

Passing example (yaml):

    strategy: demo
    plan:
      - run: m
    machines:
      m:
        initial: start
        states:
          start:
            do: drive(left=30 %, right=30 %, distance=100 mm)
            transitions: [{when: done, goto: finish}]
          finish: final
"""

from __future__ import annotations

from typing import Iterator

from etrobo_dsl.diagnostics import Diagnostic, Severity
from etrobo_dsl.lint.context import LintContext
from etrobo_dsl.lint.util import suggestion

CODE = "E201"
NAME = "initial-state"
SEVERITY = Severity.ERROR


def check(ctx: LintContext) -> Iterator[Diagnostic]:
    for m in ctx.strategy.machines:
        states = ctx.states(m)
        first = next((s.name for s in m.states if not s.final), None)
        if m.initial is None:
            yield Diagnostic(CODE, NAME, SEVERITY, f"machine '{m.name}' has no initial state",
                             m.span, f"add `initial {first}`" if first else "add `initial NAME`")
        elif m.initial not in states:
            hint, fixes = suggestion(m.initial, states, m.initial_span, "states")
            yield Diagnostic(CODE, NAME, SEVERITY, f"initial state '{m.initial}' is not a "
                             f"state of machine '{m.name}'", m.initial_span or m.span,
                             hint, fixes)
