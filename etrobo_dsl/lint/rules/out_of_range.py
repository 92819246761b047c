"""A value lies outside the range its argument or param allows.

Ranges come from the catalog (a distance or duration may not be negative where the
catalog says `min=0`), from the robot profile (steering ±80 deg and power ±100 % on
the NXTrike) and from a param's own `range`. Values computed from params are
checked with the params' current values, `--set` overrides included.

Failing example (etr):

    strategy demo
    plan {
      section turn { do drive(steer=95 deg, left=60 %, right=10 %, distance=50 mm) until done }
    }

Passing example (etr):

    strategy demo
    plan {
      section turn { do drive(steer=55 deg, left=60 %, right=10 %, distance=50 mm) until done }
    }

Failing example (yaml):

    strategy: demo
    plan:
      - section: turn
        do: drive(steer=95 deg, left=60 %, right=10 %, distance=50 mm)
        until: done

Passing example (yaml):

    strategy: demo
    plan:
      - section: turn
        do: drive(steer=55 deg, left=60 %, right=10 %, distance=50 mm)
        until: done
"""

from __future__ import annotations

from typing import Iterator

from etrobo_dsl.diagnostics import Diagnostic, Severity
from etrobo_dsl.lint.context import LintContext
from etrobo_dsl.lint.rules._view import from_analysis

CODE = "E305"
NAME = "out-of-range"
SEVERITY = Severity.ERROR


def check(ctx: LintContext) -> Iterator[Diagnostic]:
    return from_analysis(ctx, CODE, NAME, SEVERITY)
