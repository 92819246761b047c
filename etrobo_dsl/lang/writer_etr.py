"""The canonical text form (``.etr``) of a strategy, from the IR.

:func:`lines` yields each output line with the source line of the node it came from;
:mod:`etrobo_dsl.lang.comments` uses that to put comments back. Order and layout are
fixed (header, params, calibration, profiles, plan, machines; two-space indent), so
formatting is idempotent. A ``req`` list goes where the grammar attaches it to the
right owner: a state's and a machine's come first in their block.
"""

from __future__ import annotations

from typing import Iterator, NamedTuple

from etrobo_dsl import ir
from etrobo_dsl.locate import is_path
from etrobo_dsl.units import format_quantity

#: binding strength; an operand weaker than its place needs parentheses
_PREC = {"or": 1, "and": 2, "not": 3, "<": 4, "<=": 4, ">": 4, ">=": 4, "==": 4, "!=": 4,
         "+": 5, "-": 5, "*": 6, "/": 6}
_UNARY_MINUS, _ATOM = 7, 8


class Line(NamedTuple):
    text: str  # with indentation; "" for a blank line
    source_line: int | None  # line of the node in the source, when known
    #: else where to look for it: (first word of the statement, first line, last line)
    search: tuple[str, int, int] | None = None
    source_column: int = 0  # column of the node on source_line (0: unknown)


def _at(text: str, node: object) -> Line:
    """A line made from ``node``, placed at the node's start."""
    span = getattr(node, "span", None)
    return Line(text, span.line, None, span.column) if span is not None else Line(text, None)


def _close(text: str, node: object) -> Line:
    """The closing brace of ``node``'s block."""
    span = getattr(node, "span", None)
    return Line(text, span.end_line, None, span.end_column - 1) if span is not None else Line(text, None)


_EOF = 1 << 30


def _search(word: str, owner: object, last: int | None = None) -> tuple[str, int, int] | None:
    """Find a statement without a node of its own (``req``, ``robot``) inside ``owner``."""
    span = getattr(owner, "span", None)
    if span is None:
        return None
    return (word, span.line, last if last is not None else span.end_line)


def _ref(text: str) -> str:
    """A ``robot``/``course`` value: a shipped name bare, a path quoted."""
    return quote(text) if is_path(text) else text


def quote(text: str) -> str:
    """A double-quoted string literal for ``text``."""
    escaped = (text.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n")
               .replace("\t", "\\t").replace("\r", "\\r"))
    return f'"{escaped}"'


def _prec(e: ir.Expr) -> int:
    if isinstance(e, ir.Binary):
        return _PREC.get(e.op, 1)
    if isinstance(e, ir.Unary):
        return 3 if e.op == "not" else _UNARY_MINUS
    if isinstance(e, ir.Number) and (e.value < 0 or str(e.value).startswith("-")):
        return _UNARY_MINUS
    return _ATOM


def expr(e: ir.Expr, need: int = 0) -> str:
    """Text of an expression; parenthesised when it binds weaker than ``need``."""
    if isinstance(e, ir.Number):
        text = format_quantity(e.value, e.unit)
    elif isinstance(e, ir.Name):
        text = e.id
    elif isinstance(e, ir.String):
        text = quote(e.value)
    elif isinstance(e, ir.Call):
        text = call(e)
    elif isinstance(e, ir.Unary):
        if e.op == "not":
            text = "not " + expr(e.operand, 3)
        else:
            # `-(15 mm)`, not `-15 mm`, which would read back as the literal -15 mm
            inner = expr(e.operand, _UNARY_MINUS)
            text = "-" + (f"({inner})" if isinstance(e.operand, ir.Number) else inner)
    elif isinstance(e, ir.Binary):
        p = _PREC.get(e.op, 1)
        if p == 4:  # comparisons do not chain
            text = f"{expr(e.left, 5)} {e.op} {expr(e.right, 5)}"
        else:
            text = f"{expr(e.left, p)} {e.op} {expr(e.right, p + 1)}"
    else:
        raise TypeError(f"not an expression: {e!r}")
    return f"({text})" if _prec(e) < need else text


def call(c: ir.Call) -> str:
    args = ", ".join(f"{a.name}={expr(a.value)}" if a.name else expr(a.value) for a in c.args)
    return f"{c.func}({args})"


def action(a: ir.ActionRef) -> str:
    return call(a.call) + (f" -> {a.bind}" if a.bind else "")


def reqs(ids: tuple[str, ...]) -> str:
    return "req " + ", ".join(ids)


def _with_reqs(text: str, ids: tuple[str, ...]) -> str:
    return f"{text} {reqs(ids)}" if ids else text


def _line(node: object) -> int | None:
    span = getattr(node, "span", None)
    return span.line if span is not None else None


def _end(node: object) -> int | None:
    span = getattr(node, "span", None)
    return span.end_line if span is not None else None


def transition(t: ir.Transition) -> str:
    text = "on " + expr(t.event)
    if t.guard is not None:
        text += " if " + expr(t.guard)
    text += " -> " + t.target
    if t.effects:
        text += " / " + ", ".join(action(a) for a in t.effects)
    return _with_reqs(text, t.reqs)


def param(p: ir.Param) -> str:
    text = f"param {p.name} = {expr(p.default)}"
    if p.low is not None and p.high is not None:
        text += f" range {expr(p.low)} .. {expr(p.high)}"
    if p.doc is not None:
        text += " " + quote(p.doc)
    return _with_reqs(text, p.reqs)


def lines(s: ir.Strategy) -> Iterator[Line]:
    """Every line of the canonical text, with the source line it came from."""
    yield _at(f"strategy {s.name}", s)
    if s.robot:
        yield Line(f"robot {_ref(s.robot)}", None, _search("robot", s))
    if s.course:
        yield Line(f"course {_ref(s.course)}", None, _search("course", s))
    if s.target is not None:
        yield _at(f"target {expr(s.target)}", s.target)
    if s.reqs:
        yield Line(reqs(s.reqs), None, _search("req", s, _first_block_line(s)))
    if s.params:
        yield Line("", None)
        for p in s.params:
            yield _at(param(p), p)
    if s.calibration is not None:
        c = s.calibration
        yield Line("", None)
        yield _at("calibration {", c)
        for key in ("black", "white", "threshold"):
            value = getattr(c, key)
            yield _at(f"  {key} = {expr(value)}", value)
        if c.reqs:
            yield Line("  " + reqs(c.reqs), None, _search("req", c))
        yield _close("}", c)
    if s.profiles:
        yield Line("", None)
        for pr in s.profiles:
            yield _at(_with_reqs(f"profile {pr.name} = {call(pr.controller)}", pr.reqs), pr)
    if s.plan:
        yield Line("", None)
        yield from _plan(s.plan, s)
    for m in s.machines:
        yield Line("", None)
        yield from _machine(m)


def _first_block_line(s: ir.Strategy) -> int | None:
    """The first line of a block-level statement: the strategy's own `req` is above it."""
    found = [n.span.line for n in (*s.params, s.calibration, *s.profiles, *s.plan, *s.machines)
             if n is not None and n.span is not None]
    return min(found) if found else None


def _plan(plan: tuple[ir.PlanItem, ...], s: ir.Strategy) -> Iterator[Line]:
    yield Line("plan {", None, _search("plan", s, _line(plan[0])))
    for item in plan:
        if isinstance(item, ir.Section):
            yield _at(f"  section {item.name} {{", item)
            yield _at(f"    do {action(item.do)}", item.do)
            if item.until is not None:
                yield _at(f"    until {expr(item.until)}", item.until)
            if item.budget is not None:
                yield _at(f"    budget {expr(item.budget)}", item.budget)
            if item.goal:
                yield Line("    goal", None, _search("goal", item))
            if item.reqs:
                yield Line("    " + reqs(item.reqs), None, _search("req", item))
            yield _close("  }", item)
        else:
            text = f"  run {call(item.machine) if item.machine.args else item.machine.func}"
            if item.name:
                text += f" as {item.name}"
            if item.budget is not None:
                text += f" budget {expr(item.budget)}"
            if item.goal:
                text += " goal"
            yield _at(_with_reqs(text, item.reqs), item)
    last = _end(plan[-1])
    yield Line("}", None, ("}", last + 1, _EOF) if last else None)


def _machine(m: ir.Machine) -> Iterator[Line]:
    params = ""
    if m.params:
        params = "(" + ", ".join(f"{p.name} = {expr(p.default)}" for p in m.params) + ")"
    yield _at(f"machine {m.name}{params} {{", m)
    if m.reqs:
        first_state = _line(m.states[0]) if m.states else None
        yield Line("  " + reqs(m.reqs), None, _search("req", m, first_state))
    if m.initial:
        span = m.initial_span
        yield Line(f"  initial {m.initial}", span.line if span else None, None, span.column if span else 0)
    for t in m.transitions:
        yield _at("  " + transition(t), t)
    previous_final = False
    for i, st in enumerate(m.states):
        if not (st.final and previous_final) and (i or m.reqs or m.initial or m.transitions):
            yield Line("", None)
        previous_final = st.final
        if st.final:
            yield _at("  " + _with_reqs(f"final {st.name}", st.reqs), st)
            continue
        yield from _state(st)
    yield _close("}", m)


def _state(st: ir.State) -> Iterator[Line]:
    body: list[Line] = []
    if st.reqs:
        body.append(Line("    " + reqs(st.reqs), None, _search("req", st)))
    if st.entry:
        body.append(_at("    entry " + ", ".join(action(a) for a in st.entry), st.entry[0]))
    if st.do is not None:
        body.append(_at(f"    do {action(st.do)}", st.do))
    if st.exit:
        body.append(_at("    exit " + ", ".join(action(a) for a in st.exit), st.exit[0]))
    for t in st.transitions:
        body.append(_at("    " + transition(t), t))
    if st.timeout is not None:
        to = st.timeout
        body.append(_at(f"    timeout {expr(to.after)} -> {to.target}", to))
    if not body:
        yield _at(f"  state {st.name} {{}}", st)
        return
    yield _at(f"  state {st.name} {{", st)
    yield from body
    yield _close("  }", st)


def write_etr(s: ir.Strategy) -> str:
    """The canonical text form of ``s``."""
    return "\n".join(line.text for line in lines(s)) + "\n"
