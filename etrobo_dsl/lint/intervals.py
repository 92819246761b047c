"""Interval reasoning over conditions: can `distance >= 300 mm and distance < 100 mm` hold?

A condition is split into its alternatives (the `or`s, distributed over the `and`s);
each alternative is a set of comparisons of a reading (`distance`, `sonar`,
`course_distance`) with a value known before the run, in the reading's canonical
unit (mm, s, ...). An alternative whose comparisons leave some reading no value is
impossible; a condition all of whose alternatives are impossible never holds.
Anything else (`not`, a detector, a machine parameter, `!=`) constrains nothing, so
the answer errs towards "can hold".
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

from etrobo_dsl.catalog import Kind
from etrobo_dsl.ir import COMPARISONS, Binary, Call, Expr, Machine, Name
from etrobo_dsl.lint.types import Typer, expr_text
from etrobo_dsl.units import Dim

if TYPE_CHECKING:
    from etrobo_dsl.lint.context import LintContext

#: alternatives a condition may split into before the reasoning gives up (says "can hold")
MAX_ALTERNATIVES = 64

_FLIP = {"<": ">", "<=": ">=", ">": "<", ">=": "<=", "==": "==", "!=": "!="}


@dataclass(frozen=True)
class Interval:
    """Values ``low .. high`` of one reading; ``*_open``: the end itself is excluded."""

    low: float = float("-inf")
    high: float = float("inf")
    low_open: bool = True
    high_open: bool = True

    def meet(self, other: Interval) -> Interval:
        # at equal ends the open one is the tighter
        low, low_open = max((self.low, self.low_open), (other.low, other.low_open))
        high, high_closed = min((self.high, not self.high_open),
                                (other.high, not other.high_open))
        return Interval(low, high, low_open, not high_closed)

    @property
    def empty(self) -> bool:
        return self.low > self.high or (self.low == self.high
                                        and (self.low_open or self.high_open))


def _bound(op: str, value: float) -> Interval | None:
    if op == "<":
        return Interval(high=value)
    if op == "<=":
        return Interval(high=value, high_open=False)
    if op == ">":
        return Interval(low=value)
    if op == ">=":
        return Interval(low=value, low_open=False)
    if op == "==":
        return Interval(value, value, False, False)
    return None


Alternative = dict[str, Interval]  # reading text -> the values the comparisons leave it


class Reasoner:
    def __init__(self, ctx: LintContext, machine: Machine | None) -> None:
        self.ctx = ctx
        self.machine = machine

    def reading(self, expr: Expr) -> str | None:
        """The reading ``expr`` is (its text, arguments included), or ``None``."""
        name = expr.id if isinstance(expr, Name) else expr.func if isinstance(expr, Call) \
            else None
        if name is None or self.ctx.analysis.typer.declared(name, self.machine) is not None:
            return None
        prim = self.ctx.catalog.get(name)
        if prim is None or prim.kind is not Kind.CONDITION or not isinstance(prim.value, Dim):
            return None
        return expr_text(expr)

    def atom(self, expr: Binary) -> tuple[str, Interval] | None:
        """``reading OP value`` (either way round) as the interval it allows; a value
        without the reading's dimension (a missing unit, E303/E304's finding) allows all."""
        typer = self.ctx.analysis.typer
        silent = Typer(self.ctx, [])
        silent.in_condition = True
        for reading_side, value_side, op in ((expr.left, expr.right, expr.op),
                                             (expr.right, expr.left, _FLIP[expr.op])):
            key = self.reading(reading_side)
            if key is None:
                continue
            want, got = silent.infer(reading_side, self.machine), \
                silent.infer(value_side, self.machine)
            if got.kind != "quantity" or got.bare or got.dim is not want.dim:
                continue
            value = typer.const(value_side, self.machine)
            if value is not None:
                bound = _bound(op, value)
                return (key, bound) if bound is not None else None
        return None

    def alternatives(self, expr: Expr) -> list[Alternative] | None:
        """The condition's alternatives, or ``None`` past :data:`MAX_ALTERNATIVES`."""
        if isinstance(expr, Binary) and expr.op == "or":
            left, right = self.alternatives(expr.left), self.alternatives(expr.right)
            if left is None or right is None or len(left) + len(right) > MAX_ALTERNATIVES:
                return None
            return left + right
        if isinstance(expr, Binary) and expr.op == "and":
            left, right = self.alternatives(expr.left), self.alternatives(expr.right)
            if left is None or right is None or len(left) * len(right) > MAX_ALTERNATIVES:
                return None
            return [_meet(a, b) for a in left for b in right]
        if isinstance(expr, Binary) and expr.op in COMPARISONS:
            found = self.atom(expr)
            return [dict([found])] if found is not None else [{}]
        return [{}]


def _meet(a: Alternative, b: Alternative) -> Alternative:
    out = dict(a)
    for key, interval in b.items():
        out[key] = out[key].meet(interval) if key in out else interval
    return out


def impossible(ctx: LintContext, expr: Expr, machine: Machine | None) -> str | None:
    """The reading that no value satisfies when ``expr`` can never hold, else ``None``
    (for a condition with several alternatives: the first one's)."""
    alts = Reasoner(ctx, machine).alternatives(expr)
    if not alts:
        return None
    culprits = [next((k for k, i in alt.items() if i.empty), None) for alt in alts]
    if any(c is None for c in culprits):
        return None
    return culprits[0]
