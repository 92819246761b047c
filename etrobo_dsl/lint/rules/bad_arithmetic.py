"""Arithmetic that cannot give a number: a division by zero, or a result too large or
too small for a number.

A divisor that is a value minus itself (`distance / (distance - distance)`) always
divides by zero (a divisor that is 0 before the run, `x / 0 mm`, is E305); constant
arithmetic whose result overflows to infinity (`1e300 mm * 1e300`) or rounds to 0
from non-zero values is as wrong as the literal `1e400 mm`, which is a syntax error. A
division that reaches 0 only while the robot runs ends that run with a `run_error`
failure at the division.

Failing example (etr):

    strategy demo
    plan {
      section go {
        do line_trace(edge=left)
        until distance / (distance - distance) >= 1
      }
    }

Passing example (etr):

    strategy demo
    plan {
      section go {
        do line_trace(edge=left)
        until distance / (distance + 1 mm) >= 1
      }
    }

Failing example (yaml):

    strategy: demo
    plan:
      - section: go
        do: line_trace(edge=left)
        until: distance / (distance - distance) >= 1

Passing example (yaml):

    strategy: demo
    plan:
      - section: go
        do: line_trace(edge=left)
        until: distance / (distance + 1 mm) >= 1
"""

from __future__ import annotations

import math
from dataclasses import fields
from typing import Any, Iterator

from etrobo_dsl.diagnostics import Diagnostic, Severity
from etrobo_dsl.ir import ARITHMETIC, Binary, Expr, Machine, Span
from etrobo_dsl.lint.context import LintContext
from etrobo_dsl.lint.types import expr_text
from etrobo_dsl.lint.util import walk_expr

CODE = "E307"
NAME = "bad-arithmetic"
SEVERITY = Severity.ERROR


def check(ctx: LintContext) -> Iterator[Diagnostic]:
    typer = ctx.analysis.typer
    nodes: list[tuple[Expr, Machine | None]] = list(ctx.expr_nodes)
    nodes += [(n, None) for e in ctx.overrides.values() for n in walk_expr(e)]
    for node, machine in nodes:
        if not isinstance(node, Binary) or node.op not in ARITHMETIC:
            continue
        a, b = typer.const(node.left, machine), typer.const(node.right, machine)
        if node.op == "/" and _self_minus(node.right):  # a constant 0 divisor is E305
            yield _diag(f"division by zero: the divisor '{expr_text(node.right)}' is a value minus "
                        "itself, always 0", node.right.span, "divide by a value that cannot be 0")
            continue
        if a is None or b is None or not (math.isfinite(a) and math.isfinite(b)) or (node.op == "/" and b == 0):
            continue  # unknown before the run, or reported where it became infinite
        value = _apply(node.op, a, b)
        if not math.isfinite(value):
            yield _diag(f"'{expr_text(node)}' is too large (it overflows to infinity)", node.span,
                        "write it with another unit or values nearer 1")
        elif value == 0 and a != 0 and b != 0 and node.op in ("*", "/"):
            yield _diag(f"'{expr_text(node)}' is too small (it rounds to 0)", node.span,
                        "write it with another unit or values nearer 1")


def _apply(op: str, a: float, b: float) -> float:
    if op == "+":
        return a + b
    if op == "-":
        return a - b
    if op == "*":
        return a * b
    return a / b


def _self_minus(expr: Expr) -> bool:
    return isinstance(expr, Binary) and expr.op == "-" and _same(expr.left, expr.right)


def _same(a: Any, b: Any) -> bool:
    """The same expression, wherever it is written (spans ignored)."""
    if type(a) is not type(b):
        return False
    if isinstance(a, tuple):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b))
    if not hasattr(a, "__dataclass_fields__"):
        return bool(a == b)
    return all(_same(getattr(a, f.name), getattr(b, f.name)) for f in fields(a) if f.name != "span")


def _diag(message: str, span: Span | None, hint: str) -> Diagnostic:
    return Diagnostic(CODE, NAME, SEVERITY, message, span, hint)
