"""A `--set NAME=VALUE` override names a param the strategy does not declare.

Overrides (from `lint`, `sim`, `trials` and `sweep`) replace a `param`'s default and
are checked exactly like it (dimension, range); a misspelt name would silently sweep
nothing, so it is an error with a "did you mean". An override may use the params
declared before its own, not its own or a later one (they are bound in file order).

Example: for a strategy declaring `param back_up = 15 mm range 0 mm .. 30 mm`,

    etrobo-dsl lint figure_l.etr --set bak_up=20mm    # E306: did you mean 'back_up'?
    etrobo-dsl lint figure_l.etr --set back_up=20s    # E304: expects a length
    etrobo-dsl lint figure_l.etr --set back_up=40mm   # E305: out of range 0 mm .. 30 mm
    etrobo-dsl lint figure_l.etr --set back_up=back_up   # E306: uses the param it replaces
    etrobo-dsl lint figure_l.etr --set back_up=20mm   # clean
"""

from __future__ import annotations

from typing import Iterator

from etrobo_dsl.diagnostics import Diagnostic, Severity
from etrobo_dsl.lint.context import LintContext
from etrobo_dsl.lint.rules._view import from_analysis

CODE = "E306"
NAME = "unknown-override"
SEVERITY = Severity.ERROR


def check(ctx: LintContext) -> Iterator[Diagnostic]:
    return from_analysis(ctx, CODE, NAME, SEVERITY)
