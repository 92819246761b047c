"""Machines call each other in a cycle, or run more than 16 deep one inside another.

A sub-machine call runs the callee to a final state; a machine that (indirectly)
calls itself nests without end. A chain of distinct machines may nest at most 16
deep (the plan's machine is the first); the runtime refuses the same depth.

Failing example (etr):

    strategy demo
    plan { run a() }
    machine a {
      initial s
      state s { do b() on done -> finish }
      final finish
    }
    machine b {
      initial s
      state s { do a() on done -> finish }
      final finish
    }

Passing example (etr):

    strategy demo
    plan { run a() }
    machine a {
      initial s
      state s { do b() on done -> finish }
      final finish
    }
    machine b {
      initial s
      state s { do stop() on done -> finish }
      final finish
    }

Failing example (yaml):

    strategy: demo
    plan:
      - run: a
    machines:
      a:
        initial: s
        states:
          s: {do: b(), transitions: [{when: done, goto: finish}]}
          finish: final
      b:
        initial: s
        states:
          s: {do: a(), transitions: [{when: done, goto: finish}]}
          finish: final

Passing example (yaml):

    strategy: demo
    plan:
      - run: a
    machines:
      a:
        initial: s
        states:
          s: {do: b(), transitions: [{when: done, goto: finish}]}
          finish: final
      b:
        initial: s
        states:
          s: {do: stop(), transitions: [{when: done, goto: finish}]}
          finish: final
"""

from __future__ import annotations

from typing import Iterator

from etrobo_dsl.diagnostics import Diagnostic, Severity
from etrobo_dsl.ir import Section, Span
from etrobo_dsl.lang.limits import MAX_MACHINE_DEPTH, machine_depth_message
from etrobo_dsl.lint.context import LintContext

CODE = "E206"
NAME = "machine-recursion"
SEVERITY = Severity.ERROR


def check(ctx: LintContext) -> Iterator[Diagnostic]:
    calls = ctx.flow.calls
    for cycle in ctx.flow.call_cycles():
        members = set(cycle)
        first = cycle[0]
        span = next((sp for callee, sp in calls.get(first, ()) if callee in members), None)
        path = " -> ".join(cycle + [first])
        yield Diagnostic(CODE, NAME, SEVERITY, f"machines call each other in a cycle: {path}",
                         span or ctx.machines[first].span,
                         "break the cycle: a sub-machine must not call back into its caller")
    yield from _too_deep(ctx)


def _too_deep(ctx: LintContext) -> Iterator[Diagnostic]:
    """The first call in each too-deep chain from the plan, as the runtime binds them."""
    calls = ctx.flow.calls
    roots: list[tuple[str, Span | None]] = []
    for item in ctx.strategy.plan:
        call = item.do.call if isinstance(item, Section) else item.machine
        if call.func in ctx.machines and ctx.catalog.get(call.func) is None:
            roots.append((call.func, call.span))
    seen: set[tuple[str, int]] = set()
    stack = [(name, 1, span) for name, span in roots]
    while stack:  # depth first, without recursion (a chain may be long)
        name, depth, span = stack.pop()
        if depth > MAX_MACHINE_DEPTH:
            message, hint = machine_depth_message(name, depth)
            yield Diagnostic(CODE, NAME, SEVERITY, message, span, hint)
            return
        if (name, depth) in seen:
            continue
        seen.add((name, depth))
        stack.extend((callee, depth + 1, sp) for callee, sp in calls.get(name, ()))
