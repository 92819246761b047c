"""A call leaves out an argument the primitive requires.

Required arguments have no default (`etrobo-dsl primitives` marks them): `drive`
needs both wheel powers, `turn` its angle, `pid` its `kp`.

Failing example (etr):

    strategy demo
    plan {
      section back { do drive(left=-30 %, distance=15 mm) until done }
    }

Passing example (etr):

    strategy demo
    plan {
      section back { do drive(left=-30 %, right=-30 %, distance=15 mm) until done }
    }

Failing example (yaml):

    strategy: demo
    plan:
      - section: back
        do: drive(left=-30 %, distance=15 mm)
        until: done

Passing example (yaml):

    strategy: demo
    plan:
      - section: back
        do: drive(left=-30 %, right=-30 %, distance=15 mm)
        until: done
"""

from __future__ import annotations

from typing import Iterator

from etrobo_dsl.diagnostics import Diagnostic, Severity
from etrobo_dsl.lint.context import LintContext
from etrobo_dsl.lint.rules._view import from_analysis

CODE = "E301"
NAME = "missing-argument"
SEVERITY = Severity.ERROR


def check(ctx: LintContext) -> Iterator[Diagnostic]:
    return from_analysis(ctx, CODE, NAME, SEVERITY)
