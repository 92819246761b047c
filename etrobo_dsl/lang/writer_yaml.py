"""The canonical YAML form of a strategy, from the IR (layout as in docs/language.md).

Written by hand rather than with ``yaml.dump`` so the layout is stable and readable:
block mappings, shorthands where nothing else is set (``speed: 50 %``,
``finish: final``), short lists in flow style. A scalar is written plain only when
YAML reads it back as the same text (or the same number); otherwise it is quoted.

:func:`lines` yields each output line with the source position of the IR node it came
from (a :class:`~etrobo_dsl.lang.writer_etr.Line`, as the ``.etr`` writer does), so
``convert`` can carry the source's comments across (:mod:`etrobo_dsl.lang.convert_comments`).
Only lines that are statements in ``.etr`` too are placed (``until:``, not ``after:`` or
``if:``, parts of their statement): a comment after a statement stays with it.
"""

from __future__ import annotations

import json
import re
from typing import Iterator

from etrobo_dsl import ir
from etrobo_dsl.lang.writer_etr import Line, _at, _search, action, call, expr

_PLAIN = re.compile(r"(?:[A-Za-z0-9_(]|-[A-Za-z0-9_(])[A-Za-z0-9_ .,()=<>!+*/%-]*\Z")
_FLOW_UNSAFE = re.compile(r"[,\[\]{}]")
_YAML_WORDS = re.compile(
    r"(?:yes|Yes|YES|no|No|NO|on|On|ON|off|Off|OFF|y|Y|n|N|True|TRUE|False|FALSE|null|Null|NULL)\Z")


def scalar(text: str, flow: bool = False) -> str:
    """``text`` as a YAML scalar that reads back as ``text``."""
    plain = (bool(_PLAIN.match(text)) and text == text.strip() and "  " not in text
             and not _YAML_WORDS.match(text) and not (flow and _FLOW_UNSAFE.search(text)))
    if plain:
        return text
    quoted = json.dumps(text, ensure_ascii=False)
    # YAML refuses some raw characters JSON leaves alone (DEL, C1 controls, ...)
    return "".join(c if c.isprintable() or c in "\n\t" else f"\\u{ord(c):04x}" for c in quoted)


def _list(items: list[str], indent: str) -> list[str]:
    """A list value: ``[a, b]`` when short and simple, else one ``- item`` per line."""
    if all(not _FLOW_UNSAFE.search(i) for i in items) and sum(map(len, items)) < 60:
        return [" [" + ", ".join(scalar(i, flow=True) for i in items) + "]"]
    return [""] + [f"{indent}- {scalar(i)}" for i in items]


def _u(text: str) -> Line:
    """A line that stands for no IR node of its own (``params:``, ``goto: x``)."""
    return Line(text, None)


def _key(indent: str, key: str, value: "str | list[str]", first: Line | None = None) -> Iterator[Line]:
    """``key: value`` or ``key:`` followed by the lines of ``value``; the first line
    placed like ``first`` (a line of the source), the list items not placed."""
    if isinstance(value, str):
        head, rest = f"{indent}{scalar(key)}: {value}", []
    else:
        head, rest = f"{indent}{scalar(key)}:{value[0]}", value[1:]
    yield first._replace(text=head) if first is not None else _u(head)
    yield from map(_u, rest)


def _reqs(indent: str, ids: tuple[str, ...], owner: object, last: int | None = None) -> Iterator[Line]:
    if ids:
        where = Line("", None, _search("req", owner, last))
        yield from _key(indent, "req", _list(list(ids), indent + "  "), where)


def _actions(indent: str, key: str, refs: tuple[ir.ActionRef, ...]) -> Iterator[Line]:
    if refs:
        yield from _key(indent, key, _list([action(a) for a in refs], indent + "  "), _at("", refs[0]))


def name_clashes(s: ir.Strategy) -> list[str]:
    """Names given twice where YAML needs them as mapping keys (params, profiles,
    machines, states, machine params): YAML cannot hold such a strategy."""
    groups: list[tuple[str, str, list[str]]] = [
        ("param", "", [p.name for p in s.params]), ("profile", "", [p.name for p in s.profiles]),
        ("machine", "", [m.name for m in s.machines])]
    for m in s.machines:  # (what, whose: "" for the strategy's own, names)
        groups.append(("state", f"of machine '{m.name}'", [st.name for st in m.states]))
        groups.append(("param", f"of machine '{m.name}'", [p.name for p in m.params]))
    out = []
    for kind, owner, names in groups:
        seen: set[str] = set()
        for n in names:
            if n in seen:
                out.append(f"'{n}' is the name of two of the {kind}s {owner}" if owner
                           else f"two of the {kind}s are named '{n}'")
            seen.add(n)
    return out


def write_yaml(s: ir.Strategy) -> str:
    """The canonical YAML text of ``s``; refuses (:class:`StrategyError`) a strategy
    with a name given twice, which YAML mapping keys cannot hold."""
    clashes = name_clashes(s)
    if clashes:
        from etrobo_dsl.errors import StrategyError

        raise StrategyError(f"cannot write YAML: {clashes[0]} (YAML keys must differ); "
                            "rename one first ('etrobo-dsl lint' shows where)")
    return "\n".join(line.text for line in lines(s)) + "\n"


def lines(s: ir.Strategy) -> Iterator[Line]:
    """Every line of the canonical YAML, with the source position it came from
    (call :func:`write_yaml` first: it refuses what YAML cannot hold)."""
    yield from _strategy(s)


def _first_block_line(s: ir.Strategy) -> int | None:
    from etrobo_dsl.lang.writer_etr import _first_block_line

    return _first_block_line(s)


def _strategy(s: ir.Strategy) -> Iterator[Line]:
    yield _at(f"strategy: {scalar(s.name)}", s)
    if s.robot:
        yield Line(f"robot: {scalar(s.robot)}", None, _search("robot", s))
    if s.course:
        yield Line(f"course: {scalar(s.course)}", None, _search("course", s))
    if s.target is not None:
        yield _at(f"target: {scalar(expr(s.target))}", s.target)
    yield from _reqs("", s.reqs, s, _first_block_line(s))
    if s.params:
        yield _u("params:")
        for p in s.params:
            yield from _param(p)
    if s.calibration is not None:
        c = s.calibration
        yield _at("calibration:", c)
        for key in ("black", "white", "threshold"):
            yield _at(f"  {key}: {scalar(expr(getattr(c, key)))}", getattr(c, key))
        yield from _reqs("  ", c.reqs, c)
    if s.profiles:
        yield _u("profiles:")
        for pr in s.profiles:
            if pr.reqs:
                yield _at(f"  {scalar(pr.name)}:", pr)
                yield _u(f"    controller: {scalar(call(pr.controller))}")
                yield from _reqs("    ", pr.reqs, pr)
            else:
                yield _at(f"  {scalar(pr.name)}: {scalar(call(pr.controller))}", pr)
    if s.plan:
        first = s.plan[0].span.line if s.plan[0].span is not None else None
        yield Line("plan:", None, _search("plan", s, first))
        for item in s.plan:
            yield from _plan_item(item)
    if s.machines:
        yield _u("machines:")
        for m in s.machines:
            yield from _machine(m)


def _param(p: ir.Param) -> Iterator[Line]:
    if p.low is None and p.high is None and p.doc is None and not p.reqs:
        yield _at(f"  {scalar(p.name)}: {scalar(expr(p.default))}", p)
        return
    yield _at(f"  {scalar(p.name)}:", p)
    yield _u(f"    value: {scalar(expr(p.default))}")
    if p.low is not None and p.high is not None:
        yield from _key("    ", "range", _list([expr(p.low), expr(p.high)], "      "))
    if p.doc is not None:
        yield _u(f"    doc: {scalar(p.doc)}")
    yield from _reqs("    ", p.reqs, p)


def _plan_item(item: ir.PlanItem) -> Iterator[Line]:
    if isinstance(item, ir.Section):
        yield _at(f"  - section: {scalar(item.name)}", item)
        yield _at(f"    do: {scalar(action(item.do))}", item.do)
        if item.until is not None:
            yield _at(f"    until: {scalar(expr(item.until))}", item.until)
    else:
        yield _at(f"  - run: {scalar(call(item.machine) if item.machine.args else item.machine.func)}", item)
        if item.name:
            yield _u(f"    as: {scalar(item.name)}")
    if item.budget is not None:
        yield _at(f"    budget: {scalar(expr(item.budget))}", item.budget)
    if item.goal:
        yield Line("    goal: true", None, _search("goal", item))
    yield from _reqs("    ", item.reqs, item)


def _transitions(indent: str, transitions: tuple[ir.Transition, ...]) -> Iterator[Line]:
    if not transitions:
        return
    yield _u(f"{indent}transitions:")
    for t in transitions:
        yield _at(f"{indent}  - when: {scalar(expr(t.event))}", t)
        inner = indent + "    "
        if t.guard is not None:
            yield _u(f"{inner}if: {scalar(expr(t.guard))}")
        yield _u(f"{inner}goto: {scalar(t.target)}")
        yield from _actions(inner, "effect", t.effects)
        yield from _reqs(inner, t.reqs, t)


def _machine(m: ir.Machine) -> Iterator[Line]:
    yield _at(f"  {scalar(m.name)}:", m)
    if m.params:
        yield _u("    params:")
        for p in m.params:
            yield _at(f"      {scalar(p.name)}: {scalar(expr(p.default))}", p)
    first_state = m.states[0].span.line if m.states and m.states[0].span is not None else None
    yield from _reqs("    ", m.reqs, m, first_state)
    if m.initial:
        span = m.initial_span
        yield Line(f"    initial: {scalar(m.initial)}", span.line if span else None, None,
                   span.column if span else 0)
    yield from _transitions("    ", m.transitions)
    if m.states:
        yield _u("    states:")
        for st in m.states:
            yield from _state(st)
    if not (m.params or m.reqs or m.initial or m.transitions or m.states):
        yield _u("    states: {}")


def _state(st: ir.State) -> Iterator[Line]:
    name = scalar(st.name)
    if st.final:
        if st.reqs:
            yield _at(f"      {name}:", st)
            yield _u("        final: true")
            yield from _reqs("        ", st.reqs, st)
        else:
            yield _at(f"      {name}: final", st)
        return
    if not (st.do or st.entry or st.exit or st.transitions or st.timeout or st.reqs):
        yield _at(f"      {name}: {{}}", st)
        return
    yield _at(f"      {name}:", st)
    ind = "        "
    yield from _actions(ind, "entry", st.entry)
    if st.do is not None:
        yield _at(f"{ind}do: {scalar(action(st.do))}", st.do)
    yield from _actions(ind, "exit", st.exit)
    yield from _transitions(ind, st.transitions)
    if st.timeout is not None:
        yield _at(f"{ind}timeout:", st.timeout)
        yield _u(f"{ind}  after: {scalar(expr(st.timeout.after))}")
        yield _u(f"{ind}  goto: {scalar(st.timeout.target)}")
    yield from _reqs(ind, st.reqs, st)
