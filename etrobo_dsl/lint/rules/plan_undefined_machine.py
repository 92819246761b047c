"""A plan `run` item names a machine the file does not define.

Failing example (etr):

    strategy demo
    plan { run figure_m() }
    machine figure_l {
      initial a
      state a { do drive(left=30 %, right=30 %, distance=100 mm) on done -> finish }
      final finish
    }

Passing example (etr):

    strategy demo
    plan { run figure_l() }
    machine figure_l {
      initial a
      state a { do drive(left=30 %, right=30 %, distance=100 mm) on done -> finish }
      final finish
    }

Failing example (yaml):

    strategy: demo
    plan:
      - run: figure_m
    machines:
      figure_l:
        initial: a
        states:
          a:
            do: drive(left=30 %, right=30 %, distance=100 mm)
            transitions: [{when: done, goto: finish}]
          finish: final

Passing example (yaml):

    strategy: demo
    plan:
      - run: figure_l
    machines:
      figure_l:
        initial: a
        states:
          a:
            do: drive(left=30 %, right=30 %, distance=100 mm)
            transitions: [{when: done, goto: finish}]
          finish: final
"""

from __future__ import annotations

from typing import Iterator

from etrobo_dsl.diagnostics import Diagnostic, Severity
from etrobo_dsl.lint.context import LintContext
from etrobo_dsl.lint.rules._view import from_analysis

CODE = "E503"
NAME = "plan-undefined-machine"
SEVERITY = Severity.ERROR


def check(ctx: LintContext) -> Iterator[Diagnostic]:
    return from_analysis(ctx, CODE, NAME, SEVERITY)
