"""The requirements traceability matrix (the seed's "requirements + strategy matrix").

Each requirement spec (rows, grouped as in the requirements file) is linked to

* the strategy **elements** that carry its id (``req REQ01-11`` on the strategy, a
  param, the calibration, a profile, a section, a ``run`` item, a machine, a state or
  a transition),
* the **mechanisms** those elements use: the primitives they call, with the catalog's
  ``technology`` (the seed's element technology), and
* the **implementation** of each mechanism: the module and class registered for the
  primitive in :mod:`etrobo_dsl.mechanisms.registry`.

The module works on IR only. The mechanisms registry is imported lazily and only to
read class names (``__module__``/``__qualname__``); the simulator is never imported.
"""

from __future__ import annotations

import csv
import html
import io
from dataclasses import dataclass, field
from typing import Any, Callable, Iterable, Iterator, Sequence

from etrobo_dsl.catalog import Catalog, Kind, default_catalog
from etrobo_dsl.ir import (ActionRef, Arg, Binary, Call, Expr, Machine, Name, RunMachine,
                           Section, Span, State, Strategy, Transition, Unary)

#: mechanisms an element uses without calling a primitive: the runtime applies them
#: (pseudo-primitive -> technology, module, attribute). The calibration block drives
#: light normalisation (REQ03-01..04); every run's motor outputs pass through battery
#: compensation (REQ03-05), so the strategy element itself uses it.
IMPLICIT: dict[str, tuple[str, str, str]] = {
    "calibration": ("light normalisation / calibration",
                    "etrobo_dsl.mechanisms.control.normalise", "Normaliser"),
    "battery_compensation": ("battery compensation",
                             "etrobo_dsl.mechanisms.control.battery", "compensate"),
}


# --------------------------------------------------------------------------- records


@dataclass(frozen=True, slots=True)
class Mechanism:
    """A primitive an element uses, its element technology and its implementation."""

    primitive: str
    technology: str
    implementation: str | None = None  # "package.module.Class", None if unregistered


@dataclass(frozen=True, slots=True)
class Element:
    """A strategy element that carries requirement ids."""

    strategy: str
    kind: str  # strategy | param | calibration | profile | section | run | machine | state | transition
    path: str  # e.g. "machine figure_l / state back"
    reqs: tuple[str, ...]
    primitives: tuple[str, ...]
    span: Span | None = None

    @property
    def label(self) -> str:
        return f"{self.strategy}: {self.path}"


@dataclass(frozen=True, slots=True)
class Spec:
    """One requirement spec as the matrix needs it."""

    requirement: str
    requirement_text: str
    group: str
    id: str
    text: str


@dataclass(frozen=True, slots=True)
class Row:
    spec: Spec
    elements: tuple[Element, ...]
    mechanisms: tuple[Mechanism, ...]

    @property
    def covered(self) -> bool:
        return bool(self.elements)


@dataclass(frozen=True, slots=True)
class Matrix:
    rows: tuple[Row, ...]
    #: requirement-level tags (``req REQ02``) -> elements
    requirement_elements: dict[str, tuple[Element, ...]] = field(default_factory=dict)
    #: ids carried by elements but absent from the requirements file
    unknown: dict[str, tuple[Element, ...]] = field(default_factory=dict)

    @property
    def uncovered(self) -> tuple[Spec, ...]:
        return tuple(r.spec for r in self.rows if not r.covered)


# --------------------------------------------------------------------------- requirements


def _get(obj: Any, name: str, default: Any = None) -> Any:
    if isinstance(obj, dict):
        return obj.get(name, default)
    return getattr(obj, name, default)


def specs_of(requirements: Any) -> list[Spec]:
    """Flatten a requirements tree, in file order.

    Accepts the :func:`etrobo_dsl.requirements.load_requirements` result (requirements
    plus a flat ``specs`` list naming each spec's parent and group) or the raw mapping
    of the requirements file (groups with nested specs).
    """
    flat = None if isinstance(requirements, dict) else getattr(requirements, "specs", None)
    reqs = _get(requirements, "requirements", requirements)
    if flat is not None:
        texts = {str(_get(r, "id", "")): str(_get(r, "text", "") or "") for r in reqs or ()}
        return [Spec(s.parent, texts.get(s.parent, ""), s.group or "", s.id, s.text)
                for s in flat]
    out: list[Spec] = []
    for req in reqs or ():
        rid, rtext = str(_get(req, "id", "")), str(_get(req, "text", "") or "")
        for group in _get(req, "groups", ()) or ():
            gname = str(_get(group, "name", "") or "")
            for spec in _get(group, "specs", ()) or ():
                out.append(Spec(rid, rtext, gname, str(_get(spec, "id", "")),
                                str(_get(spec, "text", "") or "")))
    return out


def requirement_ids(requirements: Any) -> list[str]:
    reqs = _get(requirements, "requirements", requirements)
    return [str(_get(r, "id", "")) for r in reqs or ()]


# --------------------------------------------------------------------------- IR walk


def _expr_calls(expr: Expr | None, catalog: Catalog) -> Iterator[str]:
    """Primitive / machine names an expression uses (``t_junction`` counts as a call)."""
    if expr is None:
        return
    if isinstance(expr, Call):
        yield expr.func
        for a in expr.args:
            yield from _expr_calls(a.value, catalog)
    elif isinstance(expr, Name):
        prim = catalog.get(expr.id)
        if prim is not None and prim.kind is Kind.CONDITION:
            yield expr.id
    elif isinstance(expr, Unary):
        yield from _expr_calls(expr.operand, catalog)
    elif isinstance(expr, Binary):
        yield from _expr_calls(expr.left, catalog)
        yield from _expr_calls(expr.right, catalog)
    elif isinstance(expr, Arg):
        yield from _expr_calls(expr.value, catalog)


def _action_calls(refs: Iterable[ActionRef | None], catalog: Catalog) -> Iterator[str]:
    for ref in refs:
        if ref is not None:
            yield from _expr_calls(ref.call, catalog)


def _transition_calls(t: Transition, catalog: Catalog) -> Iterator[str]:
    yield from _expr_calls(t.event, catalog)
    yield from _expr_calls(t.guard, catalog)
    yield from _action_calls(t.effects, catalog)


def _state_calls(s: State, catalog: Catalog) -> Iterator[str]:
    yield from _action_calls((s.do, *s.entry, *s.exit), catalog)
    for t in s.transitions:
        yield from _transition_calls(t, catalog)


#: engine events, not mechanisms: left out of an element's primitives
ENGINE_EVENTS = frozenset({"done"})

#: how specific an element is: a spec's mechanisms come from its most specific
#: carriers (a state's drive, not every primitive of the machine around it)
SPECIFICITY: dict[str, int] = {"transition": 0, "state": 0, "section": 0, "profile": 0,
                               "param": 0, "calibration": 0, "machine": 1, "run": 2,
                               "strategy": 3}


def _uniq(names: Iterable[str]) -> tuple[str, ...]:
    return tuple(n for n in dict.fromkeys(names) if n not in ENGINE_EVENTS)


def _machine_primitives(strategy: Strategy, machine: Machine, catalog: Catalog,
                        seen: frozenset[str] = frozenset()) -> tuple[str, ...]:
    """Every primitive a machine uses, through the sub-machines it calls."""
    names: list[str] = []
    for t in machine.transitions:
        names += _transition_calls(t, catalog)
    for s in machine.states:
        names += _state_calls(s, catalog)
    return _expand(strategy, names, catalog, seen | {machine.name})


def _expand(strategy: Strategy, names: Iterable[str], catalog: Catalog,
            seen: frozenset[str] = frozenset()) -> tuple[str, ...]:
    """Replace machine names by the primitives those machines use (sub-machines)."""
    out: list[str] = []
    for n in names:
        sub = strategy.machine(n)
        if sub is not None:
            if n not in seen:
                out += _machine_primitives(strategy, sub, catalog, seen)
        else:
            out.append(n)
    return _uniq(out)


def elements_of(strategy: Strategy, catalog: Catalog | None = None) -> list[Element]:
    """Every element of a strategy that carries requirement ids, in file order."""
    cat = catalog or default_catalog()
    name = strategy.name
    out: list[Element] = []

    def add(kind: str, path: str, reqs: tuple[str, ...], calls: Iterable[str],
            span: Span | None) -> None:
        if reqs:
            out.append(Element(name, kind, path, reqs, _expand(strategy, calls, cat), span))

    add("strategy", f"strategy {name}", strategy.reqs, ("battery_compensation",), strategy.span)
    for p in strategy.params:
        add("param", f"param {p.name}", p.reqs, (), p.span)
    if strategy.calibration is not None:
        c = strategy.calibration
        add("calibration", "calibration", c.reqs, ("calibration",), c.span)
    for prof in strategy.profiles:
        add("profile", f"profile {prof.name}", prof.reqs, _expr_calls(prof.controller, cat),
            prof.span)
    for item in strategy.plan:
        if isinstance(item, Section):
            calls = [*_action_calls([item.do], cat), *_expr_calls(item.until, cat)]
            calls += _profiles_used(strategy, item.do, cat)
            add("section", f"section {item.name}", item.reqs, calls, item.span)
        elif isinstance(item, RunMachine):
            add("run", f"run {item.label}", item.reqs, [item.machine.func], item.span)
    for m in strategy.machines:
        add("machine", f"machine {m.name}", m.reqs, _machine_primitives(strategy, m, cat),
            m.span)
        for t in m.transitions:
            add("transition", f"machine {m.name} / on {_event_text(t.event)}", t.reqs,
                _transition_calls(t, cat), t.span)
        for s in m.states:
            calls = [*_state_calls(s, cat), *_profiles_used(strategy, s.do, cat)]
            add("state", f"machine {m.name} / state {s.name}", s.reqs, calls, s.span)
            for t in s.transitions:
                add("transition", f"machine {m.name} / state {s.name} / on "
                    f"{_event_text(t.event)}", t.reqs, _transition_calls(t, cat), t.span)
    return out


def _profiles_used(strategy: Strategy, ref: ActionRef | None, catalog: Catalog) -> list[str]:
    """The controller of a ``profile=NAME`` argument (Advanced PID behind a line trace)."""
    if ref is None:
        return []
    arg = ref.call.arg("profile")
    if arg is not None and isinstance(arg.value, Name):
        prof = strategy.profile(arg.value.id)
        if prof is not None:
            return list(_expr_calls(prof.controller, catalog))
    return []


def _event_text(expr: Expr) -> str:
    if isinstance(expr, Call):
        return expr.func
    if isinstance(expr, Name):
        return expr.id
    if isinstance(expr, Binary):
        return f"{_event_text(expr.left)} {expr.op} ..."
    if isinstance(expr, Unary):
        return f"{expr.op} {_event_text(expr.operand)}"
    return type(expr).__name__.lower()


# --------------------------------------------------------------------------- mechanisms


Resolver = Callable[[str], "str | None"]


def registry_resolver() -> Resolver:
    """Look a primitive's implementation class up in the mechanisms registry (lazily).

    The registry's tables (``ACTIONS``, ``DETECTORS``, ``CONTROLLERS``) map names to
    classes; user packages' implementations come from the catalog's entry points.
    """
    import importlib

    from etrobo_dsl.catalog import USER_IMPLEMENTATIONS

    try:
        registry = importlib.import_module("etrobo_dsl.mechanisms.registry")
    except ImportError:
        registry = None
    tables: list[dict[str, Any]] = [USER_IMPLEMENTATIONS]
    for attr in ("ACTIONS", "DETECTORS", "CONTROLLERS"):
        table = getattr(registry, attr, None)
        if isinstance(table, dict):
            tables.append(table)

    def resolve(name: str) -> str | None:
        if name in IMPLICIT:
            _tech, module, attr = IMPLICIT[name]
            try:
                obj = getattr(importlib.import_module(module), attr)
            except (ImportError, AttributeError):
                return None
            return qualified_name(obj)
        for table in tables:
            if name in table:
                return qualified_name(table[name])
        return None

    return resolve


def qualified_name(obj: Any) -> str | None:
    """``package.module.Class`` of a class or function (of an instance: its class)."""
    target = obj if isinstance(obj, type) or callable(obj) else type(obj)
    module = getattr(target, "__module__", None)
    qual = getattr(target, "__qualname__", None)
    return f"{module}.{qual}" if module and qual else None


def mechanisms_for(primitives: Iterable[str], catalog: Catalog, resolve: Resolver) -> list[Mechanism]:
    out: list[Mechanism] = []
    for name in primitives:
        if name in IMPLICIT:
            out.append(Mechanism(name, IMPLICIT[name][0], resolve(name)))
            continue
        prim = catalog.get(name)
        tech = (prim.technology if prim is not None else "") or name
        out.append(Mechanism(name, tech, resolve(name)))
    return out


# --------------------------------------------------------------------------- the matrix


def build_matrix(strategies: Sequence[Strategy], requirements: Any, *,
                 catalog: Catalog | None = None, resolve: Resolver | None = None) -> Matrix:
    """Link every spec of ``requirements`` to the elements of ``strategies``."""
    cat = catalog or default_catalog()
    res = resolve or registry_resolver()
    elements = [e for s in strategies for e in elements_of(s, cat)]
    specs = specs_of(requirements)
    known = {s.id for s in specs}
    req_ids = set(requirement_ids(requirements))
    rows: list[Row] = []
    for spec in specs:
        els = tuple(e for e in elements if spec.id in e.reqs)
        prims = _uniq(p for e in _most_specific(els) for p in e.primitives)
        rows.append(Row(spec, els, tuple(mechanisms_for(prims, cat, res))))
    by_req = {rid: tuple(e for e in elements if rid in e.reqs) for rid in requirement_ids(requirements)}
    unknown: dict[str, list[Element]] = {}
    for e in elements:
        for rid in e.reqs:
            if rid not in known and rid not in req_ids:
                unknown.setdefault(rid, []).append(e)
    return Matrix(tuple(rows), {k: v for k, v in by_req.items() if v},
                  {k: tuple(v) for k, v in unknown.items()})


def _most_specific(elements: Sequence[Element]) -> list[Element]:
    """The carriers of the finest kind among those that use any primitive."""
    using = [e for e in elements if e.primitives]
    if not using:
        return []
    best = min(SPECIFICITY.get(e.kind, 0) for e in using)
    return [e for e in using if SPECIFICITY.get(e.kind, 0) == best]


# --------------------------------------------------------------------------- output


HEADER = ("requirement", "use case", "spec", "text", "strategy elements", "mechanisms",
          "implementation")


def _cells(row: Row) -> tuple[str, ...]:
    els = "; ".join(e.label for e in row.elements) or "NOT COVERED"
    mechs = "; ".join(f"{m.technology} ({m.primitive})" for m in row.mechanisms) or "-"
    impls = "; ".join(dict.fromkeys(m.implementation or f"{m.primitive}: unregistered"
                                    for m in row.mechanisms)) or "-"
    return (row.spec.requirement, row.spec.group, row.spec.id, row.spec.text, els, mechs, impls)


def render_csv(matrix: Matrix) -> str:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(HEADER)
    for row in matrix.rows:
        w.writerow(_cells(row))
    return buf.getvalue()


def _md(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def render_markdown(matrix: Matrix) -> str:
    lines = ["# Requirements traceability matrix", ""]
    last_req: str | None = None
    for row in matrix.rows:
        if row.spec.requirement != last_req:
            last_req = row.spec.requirement
            lines += ["", f"## {row.spec.requirement} {_md(row.spec.requirement_text)}", ""]
            tagged = matrix.requirement_elements.get(last_req, ())
            if tagged:
                lines += ["Tagged on: " + ", ".join(e.label for e in tagged), ""]
            lines += ["| " + " | ".join(HEADER[1:]) + " |", "|" + "---|" * (len(HEADER) - 1)]
        lines.append("| " + " | ".join(_md(c) for c in _cells(row)[1:]) + " |")
    lines += ["", _summary(matrix)]
    return "\n".join(lines).lstrip("\n") + "\n"


def render_html(matrix: Matrix) -> str:
    esc = html.escape
    out = ["<!DOCTYPE html>", "<html><head><meta charset=\"utf-8\">",
           "<title>Requirements traceability matrix</title>",
           "<style>table{border-collapse:collapse}td,th{border:1px solid #999;padding:4px;"
           "vertical-align:top}.gap{background:#fdd}</style></head><body>",
           "<h1>Requirements traceability matrix</h1>", "<table>",
           "<tr>" + "".join(f"<th>{esc(h)}</th>" for h in HEADER) + "</tr>"]
    for row in matrix.rows:
        cls = "" if row.covered else " class=\"gap\""
        out.append(f"<tr{cls}>" + "".join(f"<td>{esc(c)}</td>" for c in _cells(row)) + "</tr>")
    out += ["</table>", f"<p>{esc(_summary(matrix))}</p>", "</body></html>"]
    return "\n".join(out) + "\n"


def _summary(matrix: Matrix) -> str:
    covered = sum(r.covered for r in matrix.rows)
    text = f"{covered}/{len(matrix.rows)} specs covered"
    if matrix.uncovered:
        text += "; not covered: " + ", ".join(s.id for s in matrix.uncovered)
    if matrix.unknown:
        text += "; unknown ids: " + ", ".join(sorted(matrix.unknown))
    return text + "."


RENDERERS: dict[str, Callable[[Matrix], str]] = {
    "markdown": render_markdown, "csv": render_csv, "html": render_html,
}
