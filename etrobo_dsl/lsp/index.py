"""Where every name of a strategy is defined and used, by source span.

The editor features (go to definition, find references, rename, hover, the outline)
all ask the same question: which name is written at this line and column, and where
else is the same thing written? :class:`Index` answers it from the IR and the source
text, for both syntaxes (the IR's spans are the same kind in both).

Names are scoped the way the language scopes them: a state or a machine parameter
belongs to its machine (two machines may each have a state ``finish``); params,
profiles and machines are file-wide. A machine parameter shadows a file param of the
same name inside its machine.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Iterator

from etrobo_dsl import ir
from etrobo_dsl.catalog import Catalog, default_catalog
from etrobo_dsl.ir import Span

#: the kinds of named things an editor can jump between and rename
RENAMEABLE = ("state", "machine", "profile", "param")
_WORD = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")
_ARROW = re.compile(r"->|\bgoto\s*:")


@dataclass(frozen=True, slots=True)
class Occurrence:
    """One place a name is written: its definition or a use."""

    kind: str  # state | machine | profile | param | section | primitive | argument
    name: str
    scope: str  # "" file-wide; the machine's name for its states and parameters
    span: Span  # the name token itself
    definition: bool = False
    #: for an argument: the called primitive or machine
    owner: str = ""

    def contains(self, line: int, column: int) -> bool:
        s = self.span
        return s.line == line and s.column <= column <= s.end_column


@dataclass(frozen=True, slots=True)
class Symbol:
    """A definition, for the outline: its name token and its whole extent."""

    kind: str
    name: str
    scope: str
    span: Span
    full: Span
    children: tuple["Symbol", ...] = ()


class Index:
    """Definitions and uses of the names in ``strategy`` (loaded from ``source``)."""

    def __init__(self, strategy: ir.Strategy, source: str, catalog: Catalog | None = None) -> None:
        self.strategy = strategy
        self.catalog = catalog if catalog is not None else default_catalog()
        self.lines = source.splitlines()
        self.occurrences: list[Occurrence] = []
        self.symbols: list[Symbol] = []
        self._build()

    # ------------------------------------------------------------------ queries
    def at(self, line: int, column: int) -> Occurrence | None:
        """The name written at 1-based ``line``/``column`` (the column just after a
        name counts too, where an editor's cursor stands after typing it)."""
        best: Occurrence | None = None
        for occ in self.occurrences:
            if occ.contains(line, column):
                if best is None or occ.span.column >= best.span.column:
                    best = occ
        return best

    def definition(self, occ: Occurrence) -> Occurrence | None:
        for o in self.occurrences:
            if o.definition and o.kind == occ.kind and o.name == occ.name and o.scope == occ.scope:
                return o
        return None

    def references(self, occ: Occurrence, include_definition: bool = True) -> list[Occurrence]:
        """Every occurrence of the thing ``occ`` names, in file order."""
        same = [o for o in self.occurrences
                if o.kind == occ.kind and o.name == occ.name and o.scope == occ.scope
                and (include_definition or not o.definition)]
        return sorted(same, key=lambda o: (o.span.line, o.span.column))

    def names(self, kind: str, scope: str = "") -> list[str]:
        """Defined names of ``kind`` (states and machine params: of machine ``scope``)."""
        seen: dict[str, None] = {}
        for o in self.occurrences:
            if o.definition and o.kind == kind and (kind not in ("state",) or o.scope == scope):
                if kind == "param" and o.scope not in ("", scope):
                    continue
                seen[o.name] = None
        return list(seen)

    def machine_at(self, line: int) -> ir.Machine | None:
        for m in self.strategy.machines:
            if m.span is not None and m.span.line <= line <= m.span.end_line:
                return m
        return None

    # ------------------------------------------------------------------ building
    def _add(self, kind: str, name: str, scope: str, span: Span | None, *,
             definition: bool = False, owner: str = "") -> Span | None:
        if span is None:
            return None
        self.occurrences.append(Occurrence(kind, name, scope, span, definition, owner))
        return span

    def _word(self, span: Span | None, word: str, start: int = 0) -> Span | None:
        """Where ``word`` is first written as a whole word inside ``span``, at or after
        column offset ``start`` on the span's first line."""
        if span is None or not word:
            return None
        for line_no in range(span.line, min(span.end_line, len(self.lines)) + 1):
            text = self.lines[line_no - 1]
            lo = span.column - 1 + start if line_no == span.line else 0
            hi = span.end_column - 1 if line_no == span.end_line else len(text)
            for m in _WORD.finditer(text, lo, max(lo, hi)):
                if m.group() == word:
                    return Span(span.file, line_no, m.start() + 1, line_no, m.end() + 1)
        return None

    def _target(self, span: Span | None, target: str) -> Span | None:
        """The target token of a transition or timeout: the word after ``->`` (text) or
        ``goto:`` (YAML)."""
        if span is None:
            return None
        for line_no in range(span.line, min(span.end_line, len(self.lines)) + 1):
            text = self.lines[line_no - 1]
            lo = span.column - 1 if line_no == span.line else 0
            hi = span.end_column - 1 if line_no == span.end_line else len(text)
            arrow = _ARROW.search(text, lo, max(lo, hi))
            if arrow is not None:
                word = _WORD.search(text, arrow.end())
                if word is not None and word.group() == target:
                    return Span(span.file, line_no, word.start() + 1, line_no, word.end() + 1)
        return self._word(span, target)

    def _build(self) -> None:
        s = self.strategy
        params = {p.name for p in s.params}
        profiles = {p.name for p in s.profiles}
        for p in s.params:
            name_span = self._add("param", p.name, "", self._word(p.span, p.name), definition=True)
            self._symbol("param", p.name, "", name_span, p.span)
            self._exprs(p.default, p.low, p.high, params=params, local=set(), scope="")
        for prof in s.profiles:
            name_span = self._add("profile", prof.name, "", self._word(prof.span, prof.name),
                                  definition=True)
            self._symbol("profile", prof.name, "", name_span, prof.span)
            self._call(prof.controller, params=params, local=set(), scope="", profiles=profiles)
        if s.calibration is not None:
            c = s.calibration
            self._exprs(c.black, c.white, c.threshold, params=params, local=set(), scope="")
        if s.target is not None:
            self._exprs(s.target, params=params, local=set(), scope="")
        for item in s.plan:
            self._plan_item(item, params, profiles)
        for m in s.machines:
            self._machine(m, params, profiles)

    def _symbol(self, kind: str, name: str, scope: str, span: Span | None, full: Span | None,
                children: tuple[Symbol, ...] = ()) -> Symbol | None:
        if span is None:
            return None
        sym = Symbol(kind, name, scope, span, full or span, children)
        if not scope or kind == "machine":
            self.symbols.append(sym)
        return sym

    def _plan_item(self, item: ir.PlanItem, params: set[str], profiles: set[str]) -> None:
        if isinstance(item, ir.Section):
            span = self._word(item.span, item.name)
            self._add("section", item.name, "", span, definition=True)
            self._symbol("section", item.name, "", span, item.span)
            self._action(item.do, params=params, local=set(), scope="", profiles=profiles)
            self._exprs(item.until, item.budget, params=params, local=set(), scope="")
        else:
            call_span = self._call(item.machine, params=params, local=set(), scope="",
                                   profiles=profiles)
            self._exprs(item.budget, params=params, local=set(), scope="")
            self._symbol("run", item.label, "", call_span, item.span)

    def _machine(self, m: ir.Machine, params: set[str], profiles: set[str]) -> None:
        name_span = self._add("machine", m.name, "", self._word(m.span, m.name), definition=True)
        local = {p.name for p in m.params}
        for p in m.params:
            self._add("param", p.name, m.name, self._word(p.span, p.name), definition=True)
            self._exprs(p.default, p.low, p.high, params=params, local=set(), scope="")
        if m.initial:
            self._add("state", m.initial, m.name, m.initial_span)
        for t in m.transitions:
            self._transition(t, m.name, params, local, profiles)
        children: list[Symbol] = []
        for st in m.states:
            span = self._add("state", st.name, m.name, self._word(st.span, st.name), definition=True)
            sym = self._symbol("state", st.name, m.name, span, st.span)
            if sym is not None:
                children.append(sym)
            for ref in ((st.do,) if st.do else ()) + st.entry + st.exit:
                self._action(ref, params=params, local=local, scope=m.name, profiles=profiles)
            for t in st.transitions:
                self._transition(t, m.name, params, local, profiles)
            if st.timeout is not None:
                self._exprs(st.timeout.after, params=params, local=local, scope=m.name)
                self._add("state", st.timeout.target, m.name,
                          self._target(st.timeout.span, st.timeout.target))
        self._symbol("machine", m.name, "", name_span, m.span, tuple(children))

    def _transition(self, t: ir.Transition, scope: str, params: set[str], local: set[str],
                    profiles: set[str]) -> None:
        self._exprs(t.event, t.guard, params=params, local=local, scope=scope)
        for eff in t.effects:
            self._action(eff, params=params, local=local, scope=scope, profiles=profiles)
        self._add("state", t.target, scope, self._target(t.span, t.target))

    def _action(self, ref: ir.ActionRef, **kw: object) -> None:
        self._call(ref.call, **kw)  # type: ignore[arg-type]

    def _call(self, call: ir.Call, *, params: set[str], local: set[str], scope: str,
              profiles: set[str] | None = None) -> Span | None:
        machine = self.strategy.machine(call.func)
        func_span = None
        if call.span is not None:
            func_span = Span(call.span.file, call.span.line, call.span.column,
                             call.span.line, call.span.column + len(call.func))
            self._add("machine" if machine is not None else "primitive", call.func, "", func_span)
        primitive = self.catalog.get(call.func)
        for arg in call.args:
            if arg.name and arg.span is not None:
                arg_span = Span(arg.span.file, arg.span.line, arg.span.column,
                                arg.span.line, arg.span.column + len(arg.name))
                if machine is not None:
                    self._add("param", arg.name, machine.name, arg_span)
                else:
                    self._add("argument", arg.name, "", arg_span, owner=call.func)
            spec = primitive.param(arg.name) if primitive is not None and arg.name else None
            if spec is not None and spec.kind == "profile" and isinstance(arg.value, ir.Name):
                self._add("profile", arg.value.id, "", arg.value.span)
                continue
            self._exprs(arg.value, params=params, local=local, scope=scope)
        return func_span

    def _exprs(self, *exprs: ir.Expr | None, params: set[str], local: set[str], scope: str) -> None:
        for e in exprs:
            for node in _walk(e):
                if isinstance(node, ir.Name):
                    if node.id in local:
                        self._add("param", node.id, scope, node.span)
                    elif node.id in params:
                        self._add("param", node.id, "", node.span)
                elif isinstance(node, ir.Call):
                    self._call(node, params=params, local=local, scope=scope)


def _walk(e: ir.Expr | None) -> Iterator[ir.Expr]:
    """The expression and its sub-expressions, calls not descended into (the caller
    handles a call's arguments itself)."""
    stack = [e] if e is not None else []
    while stack:
        node = stack.pop()
        yield node
        if isinstance(node, ir.Binary):
            stack += [node.right, node.left]
        elif isinstance(node, ir.Unary):
            stack.append(node.operand)
