"""The canonical YAML form of a strategy, from the IR (layout as in docs/language.md).

Written by hand rather than with ``yaml.dump`` so the layout is stable and readable:
block mappings, shorthands where nothing else is set (``speed: 50 %``,
``finish: final``), short lists in flow style. A scalar is written plain only when
YAML reads it back as the same text (or the same number); otherwise it is quoted.
"""

from __future__ import annotations

import json
import re
from typing import Iterator

from etrobo_dsl import ir
from etrobo_dsl.lang.writer_etr import action, call, expr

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


def _key(indent: str, key: str, value: "str | list[str]") -> Iterator[str]:
    """``key: value`` or ``key:`` followed by the lines of ``value``."""
    if isinstance(value, str):
        yield f"{indent}{scalar(key)}: {value}"
        return
    head, *rest = value
    yield f"{indent}{scalar(key)}:{head}"
    yield from rest


def _reqs(indent: str, ids: tuple[str, ...]) -> Iterator[str]:
    if ids:
        yield from _key(indent, "req", _list(list(ids), indent + "  "))


def _actions(indent: str, key: str, refs: tuple[ir.ActionRef, ...]) -> Iterator[str]:
    if refs:
        yield from _key(indent, key, _list([action(a) for a in refs], indent + "  "))


def name_clashes(s: ir.Strategy) -> list[str]:
    """Names given twice where YAML needs them as mapping keys (params, profiles,
    machines, states, machine params): YAML cannot hold such a strategy."""
    groups: list[tuple[str, list[str]]] = [
        ("param", [p.name for p in s.params]), ("profile", [p.name for p in s.profiles]),
        ("machine", [m.name for m in s.machines])]
    for m in s.machines:
        groups.append((f"state of machine '{m.name}'", [st.name for st in m.states]))
        groups.append((f"param of machine '{m.name}'", [p.name for p in m.params]))
    out = []
    for kind, names in groups:
        seen: set[str] = set()
        for n in names:
            if n in seen:
                out.append(f"two of the {kind}s are named '{n}'" if "of" not in kind
                           else f"'{n}' is the name of two of the {kind.split(' ', 1)[0]}s "
                                f"{kind.split(' ', 1)[1]}")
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
    return "\n".join(_strategy(s)) + "\n"


def _strategy(s: ir.Strategy) -> Iterator[str]:
    yield f"strategy: {scalar(s.name)}"
    if s.robot:
        yield f"robot: {scalar(s.robot)}"
    if s.course:
        yield f"course: {scalar(s.course)}"
    if s.target is not None:
        yield f"target: {scalar(expr(s.target))}"
    yield from _reqs("", s.reqs)
    if s.params:
        yield "params:"
        for p in s.params:
            yield from _param(p)
    if s.calibration is not None:
        c = s.calibration
        yield "calibration:"
        for key in ("black", "white", "threshold"):
            yield f"  {key}: {scalar(expr(getattr(c, key)))}"
        yield from _reqs("  ", c.reqs)
    if s.profiles:
        yield "profiles:"
        for pr in s.profiles:
            if pr.reqs:
                yield f"  {scalar(pr.name)}:"
                yield f"    controller: {scalar(call(pr.controller))}"
                yield from _reqs("    ", pr.reqs)
            else:
                yield f"  {scalar(pr.name)}: {scalar(call(pr.controller))}"
    if s.plan:
        yield "plan:"
        for item in s.plan:
            yield from _plan_item(item)
    if s.machines:
        yield "machines:"
        for m in s.machines:
            yield from _machine(m)


def _param(p: ir.Param) -> Iterator[str]:
    if p.low is None and p.high is None and p.doc is None and not p.reqs:
        yield f"  {scalar(p.name)}: {scalar(expr(p.default))}"
        return
    yield f"  {scalar(p.name)}:"
    yield f"    value: {scalar(expr(p.default))}"
    if p.low is not None and p.high is not None:
        yield from _key("    ", "range", _list([expr(p.low), expr(p.high)], "      "))
    if p.doc is not None:
        yield f"    doc: {scalar(p.doc)}"
    yield from _reqs("    ", p.reqs)


def _plan_item(item: ir.PlanItem) -> Iterator[str]:
    if isinstance(item, ir.Section):
        yield f"  - section: {scalar(item.name)}"
        yield f"    do: {scalar(action(item.do))}"
        if item.until is not None:
            yield f"    until: {scalar(expr(item.until))}"
    else:
        yield f"  - run: {scalar(call(item.machine) if item.machine.args else item.machine.func)}"
        if item.name:
            yield f"    as: {scalar(item.name)}"
    if item.budget is not None:
        yield f"    budget: {scalar(expr(item.budget))}"
    if item.goal:
        yield "    goal: true"
    yield from _reqs("    ", item.reqs)


def _transitions(indent: str, transitions: tuple[ir.Transition, ...]) -> Iterator[str]:
    if not transitions:
        return
    yield f"{indent}transitions:"
    for t in transitions:
        yield f"{indent}  - when: {scalar(expr(t.event))}"
        inner = indent + "    "
        if t.guard is not None:
            yield f"{inner}if: {scalar(expr(t.guard))}"
        yield f"{inner}goto: {scalar(t.target)}"
        yield from _actions(inner, "effect", t.effects)
        yield from _reqs(inner, t.reqs)


def _machine(m: ir.Machine) -> Iterator[str]:
    yield f"  {scalar(m.name)}:"
    if m.params:
        yield "    params:"
        for p in m.params:
            yield f"      {scalar(p.name)}: {scalar(expr(p.default))}"
    yield from _reqs("    ", m.reqs)
    if m.initial:
        yield f"    initial: {scalar(m.initial)}"
    yield from _transitions("    ", m.transitions)
    if m.states:
        yield "    states:"
        for st in m.states:
            yield from _state(st)
    if not (m.params or m.reqs or m.initial or m.transitions or m.states):
        yield "    states: {}"


def _state(st: ir.State) -> Iterator[str]:
    name = scalar(st.name)
    if st.final:
        if st.reqs:
            yield f"      {name}:"
            yield "        final: true"
            yield from _reqs("        ", st.reqs)
        else:
            yield f"      {name}: final"
        return
    if not (st.do or st.entry or st.exit or st.transitions or st.timeout or st.reqs):
        yield f"      {name}: {{}}"
        return
    yield f"      {name}:"
    ind = "        "
    yield from _actions(ind, "entry", st.entry)
    if st.do is not None:
        yield f"{ind}do: {scalar(action(st.do))}"
    yield from _actions(ind, "exit", st.exit)
    yield from _transitions(ind, st.transitions)
    if st.timeout is not None:
        yield f"{ind}timeout:"
        yield f"{ind}  after: {scalar(expr(st.timeout.after))}"
        yield f"{ind}  goto: {scalar(st.timeout.target)}"
    yield from _reqs(ind, st.reqs)
