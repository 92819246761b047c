"""Machines call each other in a cycle (directly or through other machines).

A sub-machine call runs the callee to a final state; a machine that (indirectly)
calls itself nests without end.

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
