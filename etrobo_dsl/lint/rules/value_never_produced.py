"""An argument that takes a produced value names a value no action produces.

Some actions produce a value (`read_barcode() -> layout`) that later actions consume
(`plan_route(layout=layout)`). The consuming argument must name a value bound by
`-> NAME` somewhere in the file (or a machine parameter that passes one through).

Failing example (etr):

    strategy demo
    plan { run m() }
    machine m {
      initial route
      state route { do plan_route(layout=layout) on done -> finish }
      final finish
    }

Passing example (etr):

    strategy demo
    plan { run m() }
    machine m {
      initial read
      state read  { do read_barcode() -> layout on done -> route }
      state route { do plan_route(layout=layout) on done -> finish }
      final finish
    }

Failing example (yaml):

    strategy: demo
    plan:
      - run: m
    machines:
      m:
        initial: route
        states:
          route:
            do: plan_route(layout=layout)
            transitions: [{when: done, goto: finish}]
          finish: final

Passing example (yaml):

    strategy: demo
    plan:
      - run: m
    machines:
      m:
        initial: read
        states:
          read:
            do: read_barcode() -> layout
            transitions: [{when: done, goto: route}]
          route:
            do: plan_route(layout=layout)
            transitions: [{when: done, goto: finish}]
          finish: final
"""

from __future__ import annotations

from typing import Iterator

from etrobo_dsl.diagnostics import Diagnostic, Severity
from etrobo_dsl.lint.context import LintContext
from etrobo_dsl.lint.rules._view import from_analysis

CODE = "E207"
NAME = "value-never-produced"
SEVERITY = Severity.ERROR


def check(ctx: LintContext) -> Iterator[Diagnostic]:
    return from_analysis(ctx, CODE, NAME, SEVERITY)
