"""A non-final state has no transition and no timeout: once entered, it is never left
(only a machine-level transition could still end it).

Give it a transition (`on done -> next`), a `timeout`, or make it `final`.

Failing example (etr):

    strategy demo
    plan { run m() }
    machine m {
      initial a
      state a { do drive(left=30 %, right=30 %, distance=100 mm) on done -> b }
      state b { do stop() }
      final finish
    }

Passing example (etr):

    strategy demo
    plan { run m() }
    machine m {
      initial a
      state a { do drive(left=30 %, right=30 %, distance=100 mm) on done -> b }
      state b { do stop() on done -> finish }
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
            do: drive(left=30 %, right=30 %, distance=100 mm)
            transitions: [{when: done, goto: b}]
          b:
            do: stop()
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
            do: drive(left=30 %, right=30 %, distance=100 mm)
            transitions: [{when: done, goto: b}]
          b:
            do: stop()
            transitions: [{when: done, goto: finish}]
          finish: final
"""

from __future__ import annotations

from typing import Iterator

from etrobo_dsl.diagnostics import Diagnostic, Severity
from etrobo_dsl.lint.context import LintContext

CODE = "E204"
NAME = "dead-end-state"
SEVERITY = Severity.ERROR


def check(ctx: LintContext) -> Iterator[Diagnostic]:
    for m, s in ctx.each_state():
        if not s.final and not s.transitions and s.timeout is None:
            escape = " (only a machine-level transition can leave it)" if m.transitions else ""
            yield Diagnostic(CODE, NAME, SEVERITY, f"state '{s.name}' of machine "
                             f"'{m.name}' has no transition and no timeout{escape}",
                             s.span, "add `on done -> NEXT`, a `timeout`, or make it final")
