"""A transition or timeout goes to a state the machine does not have.

Every `-> TARGET` (and `goto:` in YAML) must name a state of the same machine;
states of other machines are not reachable by a transition (call the other machine
as a sub-machine instead).

Failing example (etr):

    strategy demo
    plan { run m() }
    machine m {
      initial a
      state a { do drive(left=30 %, right=30 %, distance=100 mm) on done -> fnish }
      final finish
    }

Passing example (etr):

    strategy demo
    plan { run m() }
    machine m {
      initial a
      state a { do drive(left=30 %, right=30 %, distance=100 mm) on done -> finish }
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
            transitions:
              - when: done
                goto: fnish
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
            transitions:
              - when: done
                goto: finish
          finish: final
"""

from __future__ import annotations

from typing import Iterator

from etrobo_dsl.diagnostics import Diagnostic, Severity
from etrobo_dsl.ir import Span
from etrobo_dsl.lint.context import LintContext
from etrobo_dsl.lint.flow import exits
from etrobo_dsl.lint.util import suggestion

CODE = "E104"
NAME = "unknown-state"
SEVERITY = Severity.ERROR


def check(ctx: LintContext) -> Iterator[Diagnostic]:
    for m in ctx.strategy.machines:
        states = ctx.states(m)
        targets: list[tuple[str, Span | None]] = [(t.target, t.span) for t in m.transitions]
        for s in m.states:
            targets += exits(s)
        for target, span in targets:
            if target in states:
                continue
            at = ctx.word_span(span, target, last=True)
            hint, fixes = suggestion(target, states, at, "states")
            yield Diagnostic(CODE, NAME, SEVERITY,
                             f"machine '{m.name}' has no state '{target}'", at or span, hint,
                             fixes)
