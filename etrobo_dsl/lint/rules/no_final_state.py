"""A machine has no final state, so it never finishes.

A `run` item hands over to the next plan item when its machine reaches a final state,
and a sub-machine's `done` fires the same way; a machine with no `final` state
holds the robot until the course's time limit.

Failing example (etr):

    strategy demo
    plan { run m() }
    machine m {
      initial a
      state a { do drive(left=30 %, right=30 %, distance=100 mm) on done -> b }
      state b { do drive(left=30 %, right=30 %, distance=100 mm) on done -> a }
    }

Passing example (etr):

    strategy demo
    plan { run m() }
    machine m {
      initial a
      state a { do drive(left=30 %, right=30 %, distance=100 mm) on done -> b }
      state b { do drive(left=30 %, right=30 %, distance=100 mm) on done -> finish }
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
            do: drive(left=30 %, right=30 %, distance=100 mm)
            transitions: [{when: done, goto: a}]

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
            do: drive(left=30 %, right=30 %, distance=100 mm)
            transitions: [{when: done, goto: finish}]
          finish: final
"""

from __future__ import annotations

from typing import Iterator

from etrobo_dsl.diagnostics import Diagnostic, Severity
from etrobo_dsl.lint.context import LintContext

CODE = "E202"
NAME = "no-final-state"
SEVERITY = Severity.ERROR


def check(ctx: LintContext) -> Iterator[Diagnostic]:
    for m in ctx.strategy.machines:
        if m.states and not any(s.final for s in m.states):
            yield Diagnostic(CODE, NAME, SEVERITY, f"machine '{m.name}' has no final state",
                             m.span, "add `final finish` and a transition to it")
