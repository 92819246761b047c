"""No sequence of transitions leads from the initial state to a final state.

The machine has a final state, but whatever happens it can never get there: the
plan never moves on. (A machine without any final state is `no-final-state`.)

Failing example (etr):

    strategy demo
    plan { run m() }
    machine m {
      initial a
      state a { do drive(left=30 %, right=30 %, distance=100 mm) on done -> b }
      state b { do drive(left=30 %, right=30 %, distance=100 mm) on done -> a }
      final finish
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
            do: drive(left=30 %, right=30 %, distance=100 mm)
            transitions: [{when: done, goto: finish}]
          finish: final
"""

from __future__ import annotations

from typing import Iterator

from etrobo_dsl.diagnostics import Diagnostic, Severity
from etrobo_dsl.lint.context import LintContext

CODE = "E203"
NAME = "no-path-to-final"
SEVERITY = Severity.ERROR


def check(ctx: LintContext) -> Iterator[Diagnostic]:
    for m, graph in ctx.flow.rooted():
        if graph.finals and m.initial not in graph.reaches_final:
            finals = ", ".join(sorted(graph.finals))
            yield Diagnostic(CODE, NAME, SEVERITY, f"machine '{m.name}' can never reach a "
                             f"final state ({finals}) from '{m.initial}'",
                             m.initial_span or m.span,
                             "add a transition that leads to a final state")
