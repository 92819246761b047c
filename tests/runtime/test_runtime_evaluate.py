"""The expression evaluator: closures agree with a plain recursive reading of the IR,
constants fold, units convert, names resolve in the documented order."""

from __future__ import annotations

import operator
from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from etrobo_dsl import ir
from etrobo_dsl.catalog import default_catalog
from etrobo_dsl.errors import StrategyError
from etrobo_dsl.runtime.evaluate import Compiled, Detectors, Scope, ValueStore, compile_expr
from etrobo_dsl.units import to_canonical

OPS = {"+": operator.add, "-": operator.sub, "*": operator.mul, "<": operator.lt, "<=": operator.le,
       ">": operator.gt, ">=": operator.ge, "==": operator.eq, "!=": operator.ne}


class Reading:
    """A stand-in detector whose value the test sets."""

    def __init__(self) -> None:
        self.value: Any = 0.0

    def reset(self, tick: Any) -> None:
        pass

    def update(self, tick: Any) -> Any:
        return self.value


def scope(params: dict[str, float] | None = None, values: ValueStore | None = None,
          produced: frozenset[str] = frozenset(), locals_: dict[str, Any] | None = None) -> Scope:
    compiled = {k: Compiled.constant(v) for k, v in (params or {}).items()}
    s = Scope(default_catalog(), compiled, values if values is not None else ValueStore(), produced)
    return s.child({k: Compiled.constant(v) for k, v in (locals_ or {}).items()}, "m") if locals_ else s


def reference(e: ir.Expr, env: dict[str, Any]) -> Any:
    """The meaning of an expression, read directly off the IR."""
    if isinstance(e, ir.Number):
        return to_canonical(e.value, e.unit)
    if isinstance(e, ir.Name):
        return env[e.id]
    if isinstance(e, ir.Unary):
        inner = reference(e.operand, env)
        return -inner if e.op == "-" else not inner
    assert isinstance(e, ir.Binary)
    a, b = reference(e.left, env), reference(e.right, env)
    if e.op == "and":
        return bool(a and b)
    if e.op == "or":
        return bool(a or b)
    return OPS[e.op](a, b)


numbers = st.builds(ir.Number, st.integers(-50, 50).map(float), st.sampled_from([None, "mm", "cm", "s", "ms"]))
names = st.sampled_from([ir.Name("p"), ir.Name("distance")])


def exprs() -> st.SearchStrategy[ir.Expr]:
    return st.recursive(
        st.one_of(numbers, names),
        lambda inner: st.one_of(
            st.builds(ir.Unary, st.sampled_from(["-", "not"]), inner),
            st.builds(ir.Binary, st.sampled_from(list(OPS) + ["and", "or"]), inner, inner)),
        max_leaves=8)


@settings(max_examples=300, deadline=None)
@given(exprs(), st.integers(-100, 100).map(float))
def test_compiled_closures_agree_with_the_ir(expr: ir.Expr, reading: float) -> None:
    dets = Detectors(lambda primitive, call, sc: Reading())
    compiled = compile_expr(expr, scope({"p": 7.0}), dets)
    for slot in dets.slots:
        slot.detector.value = reading
        slot.v = slot.update(None)
    assert compiled.fn() == reference(expr, {"p": 7.0, "distance": reading})
    if not dets.slots:
        assert compiled.const and compiled.value == compiled.fn()


def test_units_names_and_words() -> None:
    s = scope({"back_up": 15.0}, locals_={"back": 20.0})
    assert compile_expr(ir.Number(3, "cm"), s).value == 30.0
    assert compile_expr(ir.Number(200, "ms"), s).value == pytest.approx(0.2)
    assert compile_expr(ir.Unary("-", ir.Name("back_up")), s).value == -15.0
    assert compile_expr(ir.Name("back"), s).value == 20.0  # the machine parameter
    assert compile_expr(ir.Name("left"), s).value == "left"  # an enum word
    assert compile_expr(ir.Name("true"), s).value is True


def test_machine_parameters_shadow_params() -> None:
    s = scope({"d": 1.0}, locals_={"d": 2.0})
    assert compile_expr(ir.Name("d"), s).value == 2.0


def test_produced_values_are_read_when_evaluated() -> None:
    values = ValueStore()
    c = compile_expr(ir.Name("layout"), scope(values=values, produced=frozenset({"layout"})))
    assert not c.const
    with pytest.raises(StrategyError, match="before any action produced it"):
        c.fn()
    values["layout"] = (0, 1, 2, 3)
    assert c.fn() == (0, 1, 2, 3)


def test_conditions_need_a_context_and_done_needs_an_action() -> None:
    with pytest.raises(StrategyError, match="cannot be used here"):
        compile_expr(ir.Name("t_junction"), scope())
    with pytest.raises(StrategyError, match="only meaningful"):
        compile_expr(ir.Name("done"), scope())
    flag = {"done": False}
    c = compile_expr(ir.Name("done"), scope(), Detectors(lambda *a: Reading()), lambda: flag["done"])
    assert c.fn() is False
    flag["done"] = True
    assert c.fn() is True


def test_a_detector_named_alone_is_its_call() -> None:
    made: list[ir.Call] = []
    dets = Detectors(lambda primitive, call, sc: made.append(call) or Reading())
    compile_expr(ir.Binary("and", ir.Name("t_junction"), ir.Call("t_junction")), scope(), dets)
    assert len(dets.slots) == 1 and made[0].func == "t_junction"
