"""A transition can never fire: an earlier one of the same state fires whenever it could.

A state's transitions are checked in order and the first that holds is taken, after
the machine-level ones. After `on done -> a`, a later `on done -> b` is never taken;
nor is anything after an `on true -> ...`, nor a state's transition on the same
condition as a machine-level one. The later transition is reported; usually its event or its
target is not the one meant (or the two should be one transition with a guard).

Failing example (etr):

    strategy demo
    plan { run m() }
    machine m {
      initial a
      state a {
        do drive(left=30 %, right=30 %, distance=100 mm)
        on done -> b
        on done -> finish
      }
      state b { do stop() on done -> finish }
      final finish
    }

Passing example (etr):

    strategy demo
    plan { run m() }
    machine m {
      initial a
      state a {
        do drive(left=30 %, right=30 %, distance=100 mm)
        on done if course_distance < 500 mm -> b
        on done -> finish
      }
      state b { do stop() on done -> finish }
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
            do: drive(left=30 %, right=30 %, distance=100 mm)
            transitions:
              - {when: done, goto: b}
              - {when: done, goto: finish}
          b:
            do: stop()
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
            do: drive(left=30 %, right=30 %, distance=100 mm)
            transitions:
              - {when: done, if: course_distance < 500 mm, goto: b}
              - {when: done, goto: finish}
          b:
            do: stop()
            transitions: [{when: done, goto: finish}]
          finish: final
"""

from __future__ import annotations

from typing import Iterator, Sequence

from etrobo_dsl.diagnostics import Diagnostic, Severity
from etrobo_dsl.ir import Binary, Expr, Name, Transition
from etrobo_dsl.lint.context import LintContext
from etrobo_dsl.lint.types import expr_text

CODE = "W214"
NAME = "shadowed-transition"
SEVERITY = Severity.WARNING


def check(ctx: LintContext) -> Iterator[Diagnostic]:
    for m in ctx.strategy.machines:
        yield from _shadowed(m.transitions, "machine-level transition")
        for s in m.states:
            yield from _shadowed(s.transitions, "transition", m.transitions)


def _shadowed(transitions: Sequence[Transition], what: str,
              first: Sequence[Transition] = ()) -> Iterator[Diagnostic]:
    """``first``: transitions checked before all of these (the machine-level ones)."""
    for j, later in enumerate(transitions):
        for earlier in list(first) + list(transitions[:j]):
            why = _covers(earlier, later)
            if why is None:
                continue
            line = f" (line {earlier.span.line})" if earlier.span is not None else ""
            yield Diagnostic(CODE, NAME, SEVERITY, f"this {what} to '{later.target}' never "
                             f"fires: the earlier `on {expr_text(earlier.event)} -> "
                             f"{earlier.target}`{line} {why}", later.span,
                             "change its event, give the earlier one a guard (`if ...`), or "
                             "remove one of them")
            break


def _covers(earlier: Transition, later: Transition) -> str | None:
    """Why ``earlier`` is taken whenever ``later`` could be, or ``None``."""
    if earlier.guard is None and _always(earlier.event):
        return "always holds"
    if earlier.event == later.event and (earlier.guard is None or earlier.guard == later.guard):
        return "has the same condition" if earlier.guard == later.guard else \
            "has the same event and no guard"
    return None


def _always(expr: Expr) -> bool:
    if isinstance(expr, Name):
        return expr.id == "true"
    if isinstance(expr, Binary) and expr.op == "or":
        return _always(expr.left) or _always(expr.right)
    if isinstance(expr, Binary) and expr.op == "and":
        return _always(expr.left) and _always(expr.right)
    return False
