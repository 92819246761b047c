"""`done` is awaited from an action that never completes by itself.

Some actions run until something else ends them: `line_trace` follows the line for
ever (catalog: `completes=False`). Others complete only when given a bound: `drive`
stops after its `distance` or `time` and, given neither, drives on for ever (catalog:
`completes_when`). Waiting on such a `done` waits until the time limit. Use a detector
or reading instead (`t_junction`, `distance >= 300 mm`), or give the bound.

Failing example (etr):

    strategy demo
    plan { run m() }
    machine m {
      initial a
      state a { do line_trace(edge=left) on done -> back }
      state back { do drive(left=-30 %, right=-30 %) on done -> finish }
      final finish
    }

Passing example (etr):

    strategy demo
    plan { run m() }
    machine m {
      initial a
      state a { do line_trace(edge=left) on distance >= 300 mm -> back }
      state back { do drive(left=-30 %, right=-30 %, distance=15 mm) on done -> finish }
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
            transitions: [{when: done, goto: back}]
          back:
            do: drive(left=-30 %, right=-30 %)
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
            transitions: [{when: distance >= 300 mm, goto: back}]
          back:
            do: drive(left=-30 %, right=-30 %, distance=15 mm)
            transitions: [{when: done, goto: finish}]
          finish: final
"""

from __future__ import annotations

from typing import Iterator

from etrobo_dsl.catalog import Kind
from etrobo_dsl.diagnostics import Diagnostic, Severity
from etrobo_dsl.ir import ActionRef, Call, Expr, Name, Section
from etrobo_dsl.lint.context import LintContext
from etrobo_dsl.lint.util import given_args, walk_expr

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
    if prim is None or prim.kind is not Kind.ACTION:
        return  # unknown or not an action: unknown-primitive reports it
    if prim.completes_with(given_args(prim, do.call)):
        return
    known = {p.name for p in prim.params}
    if any(a.name is not None and a.name not in known for a in do.call.args):
        return  # unknown-argument reports the misspelt argument; it may be the one meant
    if prim.completes:  # completes only with one of completes_when, none given
        wanted = " or ".join(f"`{n}`" for n in prim.completes_when)
        why = f"{prim.name}() without {wanted} never completes"
        hint = f"give {prim.name}() {wanted}, or wait on a detector or reading instead"
    else:
        why = f"{prim.name}() never completes"
        hint = "wait on a detector or reading instead, e.g. `distance >= 300 mm` or `t_junction`"
    for node in walk_expr(expr):
        if (isinstance(node, Name) and node.id == "done") or \
                (isinstance(node, Call) and node.func == "done"):
            yield Diagnostic(CODE, NAME, SEVERITY, f"{why}, so `done` never fires here",
                             node.span, hint)
