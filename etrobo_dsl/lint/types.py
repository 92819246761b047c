"""Static types of expressions: dimension inference, name resolution, constant folding.

The typing pass (:class:`Analysis`, in :mod:`etrobo_dsl.lint.values`) records
:class:`Problem` values keyed by the name of the rule that reports them, so the
dimension logic exists once and each rule module is a view on it.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

from etrobo_dsl.catalog import Kind, ParamSpec
from etrobo_dsl.diagnostics import Fix
from etrobo_dsl.ir import (ARITHMETIC, COMPARISONS, LOGIC, Binary, Call, Expr, Machine, Name,
                           Number, Param, Span, String, Unary)
from etrobo_dsl.units import CANONICAL, UNITS, Dim, to_canonical, units_of

if TYPE_CHECKING:
    from etrobo_dsl.lint.context import LintContext, Signature


@dataclass(frozen=True, slots=True)
class Ty:
    """The static type of an expression."""

    kind: str  # quantity | bool | profile | value | enum | string | unknown
    dim: Dim | None = None
    bare: bool = False  # a number written without a unit (only bare numbers inside)
    word: str | None = None  # the name, for profile / value / enum

    def describe(self) -> str:
        if self.kind == "quantity":
            if self.dim in (None, Dim.NUMBER):
                return "a plain number"
            article = "an" if self.dim in (Dim.ANGLE, Dim.ANGULAR_SPEED) else "a"
            return f"{article} {dim_text(self.dim)}"
        return {"bool": "a true/false condition", "profile": f"the profile '{self.word}'",
                "value": f"the produced value '{self.word}'", "enum": f"the word '{self.word}'",
                "string": "a string"}.get(self.kind, "an unknown value")


UNKNOWN = Ty("unknown")
BOOL = Ty("bool")
BARE = Ty("quantity", Dim.NUMBER, bare=True)
#: the type of a number written with each unit (one shared value each: Ty is frozen)
_UNIT_TY = {unit: Ty("quantity", dim) for unit, (dim, _factor) in UNITS.items()}


def dim_text(dim: Dim | None) -> str:
    return "plain number" if dim in (None, Dim.NUMBER) else str(dim.value).replace("_", " ")


def expected_text(dim: Dim | None) -> str:
    """``a length (mm, cm, m)`` for messages."""
    if dim in (None, Dim.NUMBER):
        return "a plain number"
    article = "an" if dim in (Dim.ANGLE, Dim.ANGULAR_SPEED) else "a"
    return f"{article} {dim_text(dim)} ({', '.join(units_of(dim))})"


@dataclass(frozen=True, slots=True)
class Problem:
    """One finding of the typing pass; ``kind`` is the reporting rule's NAME."""

    kind: str
    message: str
    span: Span | None
    hint: str | None = None
    fixes: tuple[Fix, ...] = ()


def name_span(span: Span | None, name: str) -> Span | None:
    """The span of an identifier written at the start of ``span`` (``name=value``)."""
    if span is None:
        return None
    return Span(span.file, span.line, span.column, span.line, span.column + len(name))


class Typer:
    """Infers types and folds constants; appends problems to ``sink``."""

    def __init__(self, ctx: LintContext, sink: list[Problem]) -> None:
        self.ctx = ctx
        self.sink = sink
        self._param_ty: dict[tuple[int, str], Ty] = {}
        self._busy: set[tuple[int, str]] = set()
        #: True while typing a condition (`on`, `if`, `until`): readings and detectors
        #: exist only there; the runtime evaluates them against the robot's state
        self.in_condition = False

    def report(self, kind: str, message: str, span: Span | None, hint: str | None = None,
               fixes: tuple[Fix, ...] = ()) -> None:
        self.sink.append(Problem(kind, message, span, hint, fixes))

    # ------------------------------------------------------------------ names
    def declared(self, name: str, machine: Machine | None) -> tuple[Param, Machine | None] | None:
        """The param (machine parameter first) a name refers to, with its owner."""
        if machine is not None:
            for p in machine.params:
                if p.name == name:
                    return p, machine
        found = self.ctx.params.get(name)
        return (found, None) if found is not None else None

    def param_ty(self, param: Param, owner: Machine | None) -> Ty:
        """Type of a declared param: the type of its default (defaults see globals only)."""
        key = (id(owner), param.name)
        if key not in self._param_ty:
            if key in self._busy:  # a param defined through itself: no type
                return UNKNOWN
            self._busy.add(key)
            silent = Typer(self.ctx, [])
            silent._param_ty, silent._busy = self._param_ty, self._busy
            self._param_ty[key] = silent.infer(param.default, None)
            self._busy.discard(key)
        return self._param_ty[key]

    def resolve(self, name: str, machine: Machine | None) -> Ty | None:
        """The type of a bare name, or ``None`` if nothing in scope is called that."""
        found = self.declared(name, machine)
        if found is not None:
            return self.param_ty(*found)
        if name in self.ctx.produced:
            return Ty("value", word=name)
        prim = self.ctx.catalog.get(name)
        if prim is not None and prim.kind is Kind.CONDITION:
            return condition_ty(prim.value)
        if name in self.ctx.profiles:
            return Ty("profile", word=name)
        if name in self.ctx.enum_words:
            return Ty("enum", word=name)
        return None

    # ------------------------------------------------------------------ inference
    def infer(self, expr: Expr, machine: Machine | None) -> Ty:
        if isinstance(expr, Number):
            if expr.unit is None:
                return BARE
            if expr.unit not in UNITS:
                from etrobo_dsl.lint.util import did_you_mean

                hint, best = did_you_mean(expr.unit, UNITS)
                self.report("wrong-dimension", f"unknown unit '{expr.unit}'", expr.span, hint)
                return UNKNOWN
            return _UNIT_TY[expr.unit]
        if isinstance(expr, String):
            return Ty("string")
        if isinstance(expr, Name):
            ty = self.resolve(expr.id, machine)
            if ty is None:
                self._unknown_name(expr, machine)
                return UNKNOWN
            if not self.in_condition and self._is_condition(expr.id, machine):
                self._outside_condition(expr.id, expr)
                return UNKNOWN
            return ty
        if isinstance(expr, Call):
            return self._call(expr, machine)
        if isinstance(expr, Unary):
            inner = self.infer(expr.operand, machine)
            if expr.op == "not":
                self.want_bool(inner, expr.operand, "'not' needs a condition")
                return BOOL
            if inner.kind not in ("quantity", "unknown"):
                self.report("wrong-type", f"cannot negate {inner.describe()}", expr.span)
                return UNKNOWN
            return inner
        if isinstance(expr, Binary):
            return self._binary(expr, machine)
        return UNKNOWN

    def _unknown_name(self, expr: Name, machine: Machine | None) -> None:
        from etrobo_dsl.lint.util import suggestion

        prim = self.ctx.catalog.get(expr.id)
        if prim is not None:
            self.report("unknown-name", f"'{expr.id}' is {prim.kind.value}, not a value or "
                        "condition", expr.span, "conditions are detectors and readings")
            return
        hint, fixes = suggestion(expr.id, self.ctx.names_in_scope(machine), expr.span)
        self.report("unknown-name", f"unknown name '{expr.id}'", expr.span,
                    hint or "declare it with `param` or produce it with `-> name`", fixes)

    def _call(self, call: Call, machine: Machine | None) -> Ty:
        from etrobo_dsl.lint.util import suggestion

        prim = self.ctx.catalog.get(call.func)
        if prim is None or prim.kind is not Kind.CONDITION:
            if prim is not None:
                what = f"'{call.func}' is {'an' if prim.kind is Kind.ACTION else 'a'} " \
                       f"{prim.kind.value}, not a condition"
            elif call.func in self.ctx.machines:
                what = f"'{call.func}' is a machine, not a condition"
            else:
                what = f"unknown condition '{call.func}'"
            span = name_span(call.span, call.func)
            hint, fixes = suggestion(call.func, self.ctx.call_candidates("condition"), span)
            self.report("unknown-primitive", what, span, hint, fixes)
            return UNKNOWN
        if not self.in_condition:
            self._outside_condition(call.func, call)
            return UNKNOWN
        self.check_args(call, self.ctx.signature(call.func), machine)
        return condition_ty(prim.value)

    def _is_condition(self, name: str, machine: Machine | None) -> bool:
        """Whether a bare name resolves to a condition primitive (not a param first)."""
        if self.declared(name, machine) is not None or name in self.ctx.produced:
            return False
        prim = self.ctx.catalog.get(name)
        return prim is not None and prim.kind is Kind.CONDITION

    def _outside_condition(self, name: str, expr: Expr) -> None:
        self.report("wrong-type", f"'{name}' is a condition; it can be used only in `on`, "
                    "`if` and `until`", expr.span,
                    "arguments, params, budgets and timeouts take values known before the "
                    "run: literals, params or machine parameters")

    def check_args(self, call: Call, sig: Signature | None, machine: Machine | None) -> None:
        """Hook: the full analysis checks a condition call's arguments here."""

    def want_bool(self, ty: Ty, expr: Expr, why: str) -> None:
        if ty.kind in ("bool", "unknown"):
            return
        hint = None
        if ty.kind == "quantity" and ty.dim not in (None, Dim.NUMBER):
            hint = f"compare it, e.g. {_example(expr, ty.dim)}"
        self.report("wrong-type", f"{why}; got {ty.describe()}", expr.span, hint)

    def _binary(self, expr: Binary, machine: Machine | None) -> Ty:
        left = self.infer(expr.left, machine)
        right = self.infer(expr.right, machine)
        if expr.op in LOGIC:
            self.want_bool(left, expr.left, f"'{expr.op}' needs conditions on both sides")
            self.want_bool(right, expr.right, f"'{expr.op}' needs conditions on both sides")
            return BOOL
        if "unknown" in (left.kind, right.kind):
            return BOOL if expr.op in COMPARISONS else UNKNOWN
        if expr.op in COMPARISONS:
            if left.kind == "bool" or right.kind == "bool":
                side = expr.left if left.kind == "bool" else expr.right
                self.report("wrong-type", f"'{_text(side)}' is a true/false detector and cannot "
                            f"be compared with '{expr.op}'", expr.span,
                            f"use it on its own: `{_text(side)}` or `not {_text(side)}`")
                return BOOL
            if left.kind == right.kind == "quantity":
                self._same_dim(expr, left, right, "compares")
            elif expr.op not in ("==", "!="):
                self.report("wrong-type", f"cannot compare {left.describe()} with "
                            f"{right.describe()}", expr.span)
            return BOOL
        if left.kind != "quantity" or right.kind != "quantity":
            bad = left if left.kind != "quantity" else right
            self.report("wrong-type", f"arithmetic on {bad.describe()}", expr.span)
            return UNKNOWN
        if expr.op in ("+", "-"):
            return self._same_dim(expr, left, right, "adds" if expr.op == "+" else "subtracts")
        if expr.op == "*":
            if left.dim is Dim.NUMBER:
                return Ty("quantity", right.dim, left.bare and right.bare)
            if right.dim is Dim.NUMBER:
                return Ty("quantity", left.dim, False)
            return UNKNOWN  # a product of two dimensions has no unit of ours
        if self.const(expr.right, machine) == 0:
            self.report("out-of-range", f"'{_text(expr)}' divides by zero", expr.right.span,
                        "the divisor is zero with the params' current values")
            return UNKNOWN
        if right.dim is Dim.NUMBER:
            return Ty("quantity", left.dim, left.bare and right.bare)
        return Ty("quantity", Dim.NUMBER) if left.dim is right.dim else UNKNOWN

    def _same_dim(self, expr: Binary, left: Ty, right: Ty, verb: str) -> Ty:
        if left.dim is right.dim:
            return Ty("quantity", left.dim, left.bare and right.bare)
        if left.bare or right.bare:
            bare_side, other = (expr.left, right) if left.bare else (expr.right, left)
            self.report("missing-unit", f"'{_text(bare_side)}' has no unit; the other side is "
                        f"{expected_text(other.dim)}", bare_side.span,
                        f"write it with a unit, e.g. {_text(bare_side)} "
                        f"{CANONICAL[other.dim or Dim.NUMBER]}")  # no dimension: a plain number
            return Ty("quantity", other.dim)
        self.report("wrong-dimension", f"'{_text(expr)}' {verb} {left.describe()} and "
                    f"{right.describe()}", expr.span,
                    f"give both sides the same dimension: {expected_text(left.dim)}")
        return UNKNOWN

    # ------------------------------------------------------------------ constants
    def const(self, expr: Expr, machine: Machine | None, _depth: int = 0) -> float | None:
        """The value in canonical units when it is known before the run (params folded)."""
        if _depth > 50:
            return None
        if isinstance(expr, Number):
            if expr.unit is not None and expr.unit not in UNITS:
                return None
            return to_canonical(expr.value, expr.unit)
        if isinstance(expr, Name):
            found = self.declared(expr.id, machine)
            if found is None or found[1] is not None:  # machine params vary per call
                return None
            value = self.ctx.overrides.get(expr.id, found[0].default)
            return self.const(value, None, _depth + 1)
        if isinstance(expr, Unary) and expr.op == "-":
            inner = self.const(expr.operand, machine, _depth + 1)
            return None if inner is None else -inner
        if isinstance(expr, Binary) and expr.op in ARITHMETIC:
            a = self.const(expr.left, machine, _depth + 1)
            b = self.const(expr.right, machine, _depth + 1)
            if a is None or b is None:
                return None
            if expr.op == "+":
                return a + b
            if expr.op == "-":
                return a - b
            if expr.op == "*":
                return a * b
            return a / b if b != 0 else None
        return None


def condition_ty(value: Dim | str | None) -> Ty:
    if isinstance(value, Dim):
        return Ty("quantity", value)
    return BOOL


def param_spec_of(ctx: LintContext, param: Param, owner: Machine | None) -> ParamSpec:
    """The argument spec a declared param implies (its default's dimension, its range)."""
    typer = ctx.analysis.typer
    ty = typer.param_ty(param, owner)
    low = typer.const(param.low, None) if param.low is not None else None
    high = typer.const(param.high, None) if param.high is not None else None
    if ty.kind != "quantity":
        return ParamSpec(param.name, kind="any", doc=param.doc or "")
    return ParamSpec(param.name, ty.dim, min=low, max=high, doc=param.doc or "")


def _text(expr: Expr) -> str:
    """A short source-like rendering of an expression for messages."""
    if isinstance(expr, Number):
        value = f"{expr.value:g}"
        return value if expr.unit is None else f"{value} {expr.unit}"
    if isinstance(expr, Name):
        return expr.id
    if isinstance(expr, String):
        return repr(expr.value)
    if isinstance(expr, Call):
        inner = ", ".join((f"{a.name}=" if a.name else "") + _text(a.value) for a in expr.args)
        return f"{expr.func}({inner})"
    if isinstance(expr, Unary):
        return f"not {_text(expr.operand)}" if expr.op == "not" else f"-{_text(expr.operand)}"
    if isinstance(expr, Binary):
        return f"{_text(expr.left)} {expr.op} {_text(expr.right)}"
    return "?"


expr_text = _text


def _example(expr: Expr, dim: Dim) -> str:
    sample = {Dim.LENGTH: "300 mm", Dim.TIME: "2 s", Dim.ANGLE: "90 deg", Dim.PERCENT: "50 %",
              Dim.SPEED: "200 mm/s", Dim.ANGULAR_SPEED: "90 deg/s"}.get(dim, "1")
    return f"{_text(expr)} >= {sample}"
