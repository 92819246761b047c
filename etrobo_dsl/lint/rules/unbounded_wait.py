"""A state or plan section waits on a sensor event that may never come, unbounded.

Detectors such as `t_junction`, `wheel_stall` or `train_passed` depend on the world:
if the robot misses the junction, the state waits until the course's time limit. So do
sensor readings compared with a threshold (`on sonar < 10 cm`, `on light < 20 %`): the
obstacle may never come that close. Readings of time and travel (`elapsed`,
`distance`, `heading`, the encoders) are bounds, not such waits.
A state that leaves only on such events should also have a bound: a `timeout`, a
transition on `elapsed` or `distance` (or another odometry reading), `done` of an
action that completes, or a machine-level escape transition. The finding points at the
transition that can wait for ever. A plan section's `until` is checked the same way
(`until sonar < 10 cm` on a course with nothing to see runs until the watchdog ends
the run): give it a bound too, `until sonar < 10 cm or distance >= 2 m`.

Failing example (etr):

    strategy demo
    plan { run m() }
    machine m {
      initial a
      state a { do line_trace(edge=left) on t_junction -> near }
      state near { do line_trace(edge=left) on sonar < 10 cm -> finish }
      final finish
    }

Passing example (etr):

    strategy demo
    plan { run m() }
    machine m {
      initial a
      state a {
        do line_trace(edge=left)
        on t_junction -> near
        timeout 10 s -> near
      }
      state near {
        do line_trace(edge=left)
        on sonar < 10 cm or distance >= 500 mm -> finish
      }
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
            transitions: [{when: t_junction, goto: near}]
          near:
            do: line_trace(edge=left)
            transitions: [{when: sonar < 10 cm, goto: finish}]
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
            transitions: [{when: t_junction, goto: near}]
            timeout: {after: 10 s, goto: near}
          near:
            do: line_trace(edge=left)
            transitions: [{when: sonar < 10 cm or distance >= 500 mm, goto: finish}]
          finish: final
"""

from __future__ import annotations

from typing import Iterable, Iterator

from etrobo_dsl.catalog import Kind, Primitive
from etrobo_dsl.diagnostics import Diagnostic, Severity
from etrobo_dsl.ir import ActionRef, Binary, Call, Expr, Name, Section, Transition, Unary
from etrobo_dsl.lint.context import LintContext
from etrobo_dsl.lint.util import given_args, walk_expr
from etrobo_dsl.units import Dim

CODE = "W211"
NAME = "unbounded-wait"
SEVERITY = Severity.WARNING


def check(ctx: LintContext) -> Iterator[Diagnostic]:
    for m, s in ctx.each_state():
        # m.transitions: a machine-level escape applies in every state, so none waits for ever
        if m.transitions or s.final or s.timeout is not None or not s.transitions:
            continue
        found = _sensor_event(ctx, s.transitions)
        if found is None:
            continue
        if any(_bounded(ctx, t.event, s.do) and (t.guard is None or _bounded(ctx, t.guard, s.do))
               for t in s.transitions):
            continue
        sensor, culprit = found
        yield Diagnostic(CODE, NAME, SEVERITY, f"state '{s.name}' can wait for ever on "
                         f"{sensor}: nothing bounds it in time or distance",
                         culprit.span or s.span,
                         "add `timeout 10 s -> NEXT` or an `on distance >= ...` fallback")
    for item in ctx.strategy.plan:
        if not isinstance(item, Section) or item.until is None:
            continue
        waits_on = _sensor_in(ctx, item.until)
        if waits_on is None or _bounded(ctx, item.until, item.do):
            continue
        yield Diagnostic(CODE, NAME, SEVERITY, f"section '{item.name}' can wait for ever on "
                         f"{waits_on}: nothing bounds it in time or distance",
                         item.until.span or item.span,
                         "add a bound, e.g. `until sonar < 10 cm or distance >= 500 mm`")


def _sensor_event(ctx: LintContext, transitions: Iterable[Transition]
                  ) -> tuple[str, Transition] | None:
    """The first sensor event or sensor reading a transition waits on, with the transition."""
    for t in transitions:
        sensor = _sensor_in(ctx, t.event)
        if sensor is not None:
            return sensor, t
    return None


def _sensor_in(ctx: LintContext, expr: Expr) -> str | None:
    """The first sensor event or sensor reading ``expr`` waits on, described."""
    for node in walk_expr(expr):
        name = node.id if isinstance(node, Name) else node.func if isinstance(node, Call) \
            else None
        prim = ctx.catalog.get(name) if name else None
        if prim is not None and prim.kind is Kind.CONDITION and prim.sensor_event:
            return prim.name
        if prim is not None and _is_sensor_reading(prim):
            return f"a `{prim.name}` reading"
    return None


def _is_sensor_reading(prim: Primitive) -> bool:
    """A reading that depends on the world (`sonar`, `light`): compared with a threshold,
    it may never cross it. Time and encoder readings (`elapsed`, `distance`, `heading`,
    the encoders) are bounds or progress instead: see :func:`_is_clock`."""
    return (prim.kind is Kind.CONDITION and isinstance(prim.value, Dim) and bool(prim.sensors)
            and "encoders" not in prim.sensors)


def _bounded(ctx: LintContext, expr: Expr, do: ActionRef | None) -> bool:
    """Whether ``expr`` becomes true by time or travel alone, without a sensor event
    (``do``: the action running meanwhile, whose `done` may be the bound)."""
    if isinstance(expr, Binary):
        if expr.op == "or":
            return _bounded(ctx, expr.left, do) or _bounded(ctx, expr.right, do)
        if expr.op == "and":
            return _bounded(ctx, expr.left, do) and _bounded(ctx, expr.right, do)
        return any(_is_clock(ctx, n) for n in walk_expr(expr))
    if isinstance(expr, Unary):
        return False
    name = expr.id if isinstance(expr, Name) else expr.func if isinstance(expr, Call) else None
    if name == "done":
        prim = ctx.catalog.get(do.call.func) if do is not None else None
        sub = do is not None and do.call.func in ctx.machines
        return sub or (prim is not None and do is not None
                       and prim.completes_with(given_args(prim, do.call)))
    return False


def _is_clock(ctx: LintContext, node: Expr) -> bool:
    """A reading that grows by itself: time, or travel measured by the encoders."""
    name = node.id if isinstance(node, Name) else node.func if isinstance(node, Call) else None
    prim = ctx.catalog.get(name) if name else None
    if prim is None or prim.kind is not Kind.CONDITION or prim.sensor_event:
        return False
    return prim.value is Dim.TIME or (prim.value in (Dim.LENGTH, Dim.ANGLE)
                                      and "encoders" in prim.sensors)
