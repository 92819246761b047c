"""A non-final state has no transition and no timeout: once entered, it is never left.

Give it a transition (`on done -> next`), a `timeout`, or make it `final`. In a machine
with a machine-level transition (`on elapsed >= 5 s -> finish` before the states) a
state without transitions is not a dead end: it is the way to write "do this until the
machine-level transition fires".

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
from etrobo_dsl.lint.flow import is_dead_end

CODE = "E204"
NAME = "dead-end-state"
SEVERITY = Severity.ERROR


def check(ctx: LintContext) -> Iterator[Diagnostic]:
    for m, s in ctx.each_state():
        if is_dead_end(m, s):
            yield Diagnostic(CODE, NAME, SEVERITY, f"state '{s.name}' of machine "
                             f"'{m.name}' has no transition and no timeout",
                             ctx.word_span(s.span, s.name) or s.span, "add `on done -> NEXT`, a `timeout`, or make it final")
