"""`done` is awaited from an action that never completes by itself.

Some actions run until something else ends them: `line_trace` follows the line for
ever (catalog: `completes=False`). Waiting on its `done` waits until the time limit.
Use a detector or reading instead (`t_junction`, `distance >= 300 mm`).

Failing example (etr):

    strategy demo
    plan { run m() }
    machine m {
      initial a
      state a { do line_trace(edge=left) on done -> finish }
      final finish
    }

Passing example (etr):

    strategy demo
    plan { run m() }
    machine m {
      initial a
      state a { do line_trace(edge=left) on distance >= 300 mm -> finish }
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
            do: line_trace(edge=left)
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
            do: line_trace(edge=left)
            transitions: [{when: distance >= 300 mm, goto: finish}]
          finish: final
"""

from __future__ import annotations

from typing import Iterator

from etrobo_dsl.catalog import Kind
from etrobo_dsl.diagnostics import Diagnostic, Severity
from etrobo_dsl.ir import ActionRef, Call, Expr, Name, Section
from etrobo_dsl.lint.context import LintContext
from etrobo_dsl.lint.util import walk_expr

CODE = "E205"
NAME = "done-never-fires"
SEVERITY = Severity.ERROR


def check(ctx: LintContext) -> Iterator[Diagnostic]:
    for cond in ctx.cond_sites:
        if cond.role == "until":
            continue
        if cond.state is not None:
            yield from _check(ctx, cond.expr, cond.state.do)


    for item in ctx.strategy.plan:
        if isinstance(item, Section) and item.until is not None:
            yield from _check(ctx, item.until, item.do)


def _check(ctx: LintContext, expr: Expr, do: ActionRef | None) -> Iterator[Diagnostic]:
    if do is None:
        return
    prim = ctx.catalog.get(do.call.func)
    if prim is None or prim.completes or prim.kind is not Kind.ACTION:
        return  # unknown or not an action: unknown-primitive reports it
    for node in walk_expr(expr):
        if (isinstance(node, Name) and node.id == "done") or \
                (isinstance(node, Call) and node.func == "done"):
            yield Diagnostic(CODE, NAME, SEVERITY, f"{prim.name}() never completes, so "
                             "`done` never fires here", node.span,
                             "wait on a detector or reading instead, e.g. "
                             "`distance >= 300 mm` or `t_junction`")
