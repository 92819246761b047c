"""No transition path leads from the initial state to this state.

An unreachable state is dead code: usually a transition that should go there goes
somewhere else, or the state's name is misspelt in a target. Machine-level
transitions count as reachable from every state.

Failing example (etr):

    strategy demo
    plan { run m() }
    machine m {
      initial a
      state a { do drive(left=30 %, right=30 %, distance=100 mm) on done -> finish }
      state b { do stop() on done -> finish }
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
            transitions: [{when: done, goto: finish}]
          b:
            do: stop()
            transitions: [{when: done, goto: finish}]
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

CODE = "W210"
NAME = "unreachable-state"
SEVERITY = Severity.WARNING


def check(ctx: LintContext) -> Iterator[Diagnostic]:
    for m, graph in ctx.flow.rooted():
        seen: set[str] = set()
        for s in m.states:
            if s.name not in graph.reachable and s.name not in seen:
                seen.add(s.name)
                yield Diagnostic(CODE, NAME, SEVERITY, f"state '{s.name}' of machine "
                                 f"'{m.name}' is unreachable from '{m.initial}'", s.span,
                                 "add a transition to it, or remove it")
