"""Compile IR expressions into small closures (never ``eval``/``exec``/``compile``).

An expression is compiled once, at bind time, into a :class:`Compiled`: either a
constant (folded: literals, params, machine arguments known at bind time) or a
zero-argument closure. Closures read detector results from :class:`Slot` objects that
the engine refreshes once per tick, so evaluating a condition costs a few attribute
reads and one comparison: no name lookups, no dict access, no allocation.

Quantities are canonical floats (mm, deg, s, %, mm/s, deg/s; :mod:`etrobo_dsl.units`).
Name resolution, innermost first: machine parameters, strategy params, values
produced by actions (``layout``), condition primitives (``t_junction`` is
``t_junction()``), the condition ``done``, enum words (``left``, ``true``).
"""

from __future__ import annotations

import operator
from dataclasses import dataclass
from typing import Any, Callable

from etrobo_dsl import ir
from etrobo_dsl.catalog import Catalog, Kind, Primitive
from etrobo_dsl.errors import StrategyError
from etrobo_dsl.units import UNITS, to_canonical

_COMPARE: dict[str, Callable[[Any, Any], bool]] = {
    "<": operator.lt, "<=": operator.le, ">": operator.gt, ">=": operator.ge,
    "==": operator.eq, "!=": operator.ne,
}
_ARITH: dict[str, Callable[[Any, Any], Any]] = {
    "+": operator.add, "-": operator.sub, "*": operator.mul, "/": operator.truediv,
}
_WORDS: dict[str, object] = {"true": True, "false": False}


class Slot:
    """One detector in use in a state or section; ``v`` is its latest result."""

    __slots__ = ("detector", "v", "update", "name", "span")

    def __init__(self, detector: Any, name: str, span: ir.Span | None) -> None:
        self.detector = detector
        self.update = detector.update  # bound once: the per-tick path calls this
        self.v: Any = False
        self.name = name
        self.span = span


@dataclass(slots=True)
class Compiled:
    """A compiled expression: ``fn()`` gives its value; constants also carry ``value``."""

    fn: Callable[[], Any]
    const: bool = False
    value: Any = None
    slot: Slot | None = None  # set when the expression is exactly one detector's result

    @staticmethod
    def constant(value: Any) -> "Compiled":
        return Compiled(lambda: value, True, value)


class ValueStore(dict[str, Any]):
    """Values produced by actions during the run (``read_barcode() -> layout``)."""


class RunFailure(StrategyError):
    """An expression that cannot be evaluated while the robot runs (a division by
    zero): the run ends there, as a ``run_error`` failure at ``span``."""


def run_error(message: str, span: ir.Span | None, hint: str | None = None) -> StrategyError:
    """A bind-time error the linter did not catch: still located, still with a hint."""
    err = StrategyError(message, span=span)
    err.hint = hint
    return err


class Detectors:
    """The detectors of one condition context (a state or a section), shared by equal
    calls: ``wheel_stall(for=200 ms)`` used twice in a state is one detector."""

    def __init__(self, make: Callable[[Primitive, ir.Call, "Scope"], Any]) -> None:
        self._make = make
        self._by_call: dict[ir.Call, Slot] = {}
        self.slots: list[Slot] = []

    def slot(self, primitive: Primitive, call: ir.Call, scope: "Scope") -> Slot:
        key = ir.Call(call.func, call.args)
        found = self._by_call.get(key)
        if found is None:
            found = Slot(self._make(primitive, call, scope), call.func, call.span)
            self._by_call[key] = found
            self.slots.append(found)
        return found


class Scope:
    """What names mean where an expression is compiled."""

    def __init__(self, catalog: Catalog, params: dict[str, Compiled], values: ValueStore,
                 produced: frozenset[str], locals_: dict[str, Compiled] | None = None,
                 where: str = "the plan") -> None:
        self.catalog = catalog
        self.params = params
        self.values = values
        self.produced = produced
        self.locals = locals_ or {}
        self.where = where

    def child(self, locals_: dict[str, Compiled], where: str) -> "Scope":
        return Scope(self.catalog, self.params, self.values, self.produced, locals_, where)

    def produced_value(self, name: str, span: ir.Span | None) -> Compiled:
        values = self.values

        def read() -> Any:
            try:
                return values[name]
            except KeyError:
                raise run_error(f"value '{name}' is used before any action produced it", span,
                                f"run the action that binds '-> {name}' first") from None

        return Compiled(read)


def compile_expr(expr: ir.Expr, scope: Scope, detectors: Detectors | None = None,
                 done: Callable[[], bool] | None = None) -> Compiled:
    """Compile ``expr``. ``detectors`` is where condition primitives get their slots
    (``None``: conditions are not allowed here); ``done`` reads the action's flag."""
    return _Compiler(scope, detectors, done).expr(expr)


class _Compiler:
    def __init__(self, scope: Scope, detectors: Detectors | None,
                 done: Callable[[], bool] | None) -> None:
        self.scope = scope
        self.detectors = detectors
        self.done = done

    def expr(self, e: ir.Expr) -> Compiled:
        if isinstance(e, ir.Number):
            return self.number(e)
        if isinstance(e, ir.String):
            return Compiled.constant(e.value)
        if isinstance(e, ir.Name):
            return self.name(e)
        if isinstance(e, ir.Call):
            return self.call(e)
        if isinstance(e, ir.Unary):
            return self.unary(e)
        if isinstance(e, ir.Binary):
            return self.binary(e)
        raise run_error(f"cannot evaluate {type(e).__name__}", getattr(e, "span", None))

    def number(self, e: ir.Number) -> Compiled:
        if e.unit is not None and e.unit not in UNITS:
            raise run_error(f"unknown unit '{e.unit}'", e.span)
        return Compiled.constant(to_canonical(e.value, e.unit))

    def name(self, e: ir.Name) -> Compiled:
        s = self.scope
        if e.id in s.locals:
            return s.locals[e.id]
        if e.id in s.params:
            return s.params[e.id]
        if e.id in s.produced:
            return s.produced_value(e.id, e.span)
        if e.id == "done":
            if self.done is None:
                raise run_error("'done' is only meaningful in a state's or section's condition", e.span)
            return Compiled(self.done)
        primitive = s.catalog.get(e.id)
        if primitive is not None and primitive.kind is Kind.CONDITION:
            return self.call(ir.Call(e.id, (), e.span))
        return Compiled.constant(_WORDS.get(e.id, e.id))

    def call(self, e: ir.Call) -> Compiled:
        if e.func == "done" and not e.args:
            return self.name(ir.Name("done", e.span))
        primitive = self.scope.catalog.get(e.func)
        if primitive is None or primitive.kind is not Kind.CONDITION:
            raise run_error(f"'{e.func}' is not a condition", e.span,
                            "conditions are detectors and readings such as t_junction or distance")
        if self.detectors is None:
            raise run_error(f"condition '{e.func}' cannot be used here", e.span,
                            "conditions belong in `on`, `until`, `if` and timeouts")
        slot = self.detectors.slot(primitive, e, self.scope)
        return Compiled(lambda: slot.v, slot=slot)

    def unary(self, e: ir.Unary) -> Compiled:
        inner = self.expr(e.operand)
        if e.op == "-":
            if inner.const:
                return Compiled.constant(-inner.value)
            f = inner.fn
            return Compiled(lambda: -f())
        if e.op == "not":
            if inner.const:
                return Compiled.constant(not inner.value)
            if inner.slot is not None:
                s = inner.slot
                return Compiled(lambda: not s.v)
            f = inner.fn
            return Compiled(lambda: not f())
        raise run_error(f"unknown operator '{e.op}'", e.span)

    def binary(self, e: ir.Binary) -> Compiled:
        left, right = self.expr(e.left), self.expr(e.right)
        if e.op in ("and", "or"):
            return _logic(e.op, left, right)
        op = _COMPARE.get(e.op) or _ARITH.get(e.op)
        if e.op == "/" and not (left.const and right.const):
            op = _divide(e)
        if op is None:
            raise run_error(f"unknown operator '{e.op}'", e.span)
        if left.const and right.const:
            try:
                return Compiled.constant(op(left.value, right.value))
            except (TypeError, ZeroDivisionError) as exc:
                raise run_error(f"cannot evaluate '{e.op}': {exc}", e.span) from None
        return _specialise(op, left, right)


def _divide(e: ir.Binary) -> Callable[[Any, Any], Any]:
    """``/`` that ends the run with a located failure when the divisor is 0."""
    span = e.span

    def divide(a: Any, b: Any) -> Any:
        if b == 0:
            raise RunFailure("division by zero: the divisor became 0 during the run", span=span)
        return a / b

    return divide


def _logic(op: str, left: Compiled, right: Compiled) -> Compiled:
    if left.const and right.const:
        return Compiled.constant(bool(left.value and right.value) if op == "and"
                                 else bool(left.value or right.value))
    lf, rf = left.fn, right.fn
    if op == "and":
        return Compiled(lambda: bool(lf() and rf()))
    return Compiled(lambda: bool(lf() or rf()))


def _specialise(op: Callable[[Any, Any], Any], left: Compiled, right: Compiled) -> Compiled:
    """The common shapes (``distance >= 300 mm``) read the slot directly."""
    if left.slot is not None and right.const:
        s, c = left.slot, right.value
        return Compiled(lambda: op(s.v, c))
    if left.const and right.slot is not None:
        c, s = left.value, right.slot
        return Compiled(lambda: op(c, s.v))
    lf, rf = left.fn, right.fn
    return Compiled(lambda: op(lf(), rf()))
