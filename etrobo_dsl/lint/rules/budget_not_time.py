"""A section or run `budget`, or the strategy `target`, is not a positive time.

Budgets and targets are times (`20 s`, `1500 ms`); a length or a bare number cannot be
checked against the run's clock.

Failing example (etr):

    strategy demo
    plan {
      section a { do line_trace(edge=left) until course_distance >= 1000 mm budget 20 mm }
    }

Passing example (etr):

    strategy demo
    plan {
      section a { do line_trace(edge=left) until course_distance >= 1000 mm budget 20 s }
    }

Failing example (yaml):

    strategy: demo
    plan:
      - {section: a, do: line_trace(edge=left), until: course_distance >= 1000 mm, budget: 20 mm}

Passing example (yaml):

    strategy: demo
    plan:
      - {section: a, do: line_trace(edge=left), until: course_distance >= 1000 mm, budget: 20 s}
"""

from __future__ import annotations

from typing import Iterator

from etrobo_dsl.diagnostics import Diagnostic, Severity
from etrobo_dsl.ir import Expr
from etrobo_dsl.lint.context import LintContext
from etrobo_dsl.lint.types import expr_text
from etrobo_dsl.units import Dim

CODE = "E402"
NAME = "budget-not-time"
SEVERITY = Severity.ERROR


def check(ctx: LintContext) -> Iterator[Diagnostic]:
    st = ctx.strategy
    items: list[tuple[str, Expr]] = [("target", st.target)] if st.target is not None else []
    items += [(f"budget of '{getattr(i, 'name', None) or getattr(i, 'label', '')}'", i.budget)
              for i in st.plan if i.budget is not None]
    for what, expr in items:
        ty, value = ctx.analysis.times.get(id(expr), (None, None))
        if ty is None or ty.kind == "unknown":
            continue
        if ty.kind != "quantity" or ty.dim is not Dim.TIME:
            yield Diagnostic(CODE, NAME, SEVERITY, f"the {what} must be a time (ms, s); got "
                             f"{ty.describe()}", expr.span,
                             f"write a time, e.g. {expr_text(expr).split()[0]} s")
        elif value is not None and value <= 0:
            yield Diagnostic(CODE, NAME, SEVERITY, f"the {what} must be positive; got "
                             f"'{expr_text(expr)}'", expr.span)
