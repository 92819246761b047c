"""What the editor shows for one document, computed without any LSP types.

:class:`Analysis` is one version of a document: its lint report (the same findings
``etrobo-dsl lint`` prints, under the same configuration and suppressions), its name
index, and the last strategy that did load, so that a file that does not parse at the
moment still gets an outline and completion for what parsed before. The server
(:mod:`etrobo_dsl.lsp.server`) turns these values into protocol messages; the tests
check them directly and through a real client.
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass, field
from pathlib import Path

from etrobo_dsl import ir
from etrobo_dsl.catalog import Kind, Primitive, default_catalog
from etrobo_dsl.catalog.spec import ParamSpec, RobotLimit
from etrobo_dsl.diagnostics import Diagnostic, Severity
from etrobo_dsl.lang.incremental import IncrementalLoader
from etrobo_dsl.lsp.index import Index, Occurrence, Symbol

#: the keywords of the text syntax (grammar/etr.lark), for completion
KEYWORDS = ("strategy", "robot", "course", "target", "req", "param", "range", "calibration",
            "profile", "plan", "section", "do", "until", "budget", "goal", "run", "as",
            "machine", "initial", "state", "final", "entry", "exit", "on", "if", "timeout",
            "and", "or", "not")
#: the keys of the YAML syntax, for completion at the start of a YAML line
YAML_KEYS = ("strategy", "robot", "course", "target", "req", "params", "calibration",
             "profiles", "plan", "machines", "section", "do", "until", "budget", "goal", "run",
             "as", "initial", "states", "entry", "exit", "transitions", "when", "goto", "if",
             "effect", "timeout", "after", "value", "range", "doc", "controller", "black",
             "white", "threshold")
_REQ_ID = re.compile(r"[A-Za-z][A-Za-z0-9_]*(?:-[A-Za-z0-9_]+)*")


@dataclass
class Analysis:
    """One version of a document."""

    path: str
    text: str
    syntax: str  # "etr" or "yaml"
    diagnostics: tuple[Diagnostic, ...] = ()
    strategy: ir.Strategy | None = None  # this version's, if it loaded
    stale: bool = False  # the index is of an earlier version
    lines: list[str] = field(default_factory=list)
    previous: Index | None = None  # the index of the last version that loaded
    #: keeps this document's parsed statements for the next version's load
    loader: IncrementalLoader = field(default_factory=IncrementalLoader, repr=False)
    _index: Index | None = None

    @property
    def index(self) -> Index | None:
        """The names of this version, or of the last version that loaded (``stale``).
        Built on first use: diagnostics, which follow every change, do not wait for it."""
        if self._index is None and self.strategy is not None:
            self._index = Index(self.strategy, self.text)
        return self._index if self.strategy is not None else self.previous


def syntax_for(path: str, text: str = "") -> str:
    """The syntax of a document: from its suffix, or YAML if it looks like YAML."""
    lower = path.lower()
    if lower.endswith((".yaml", ".yml")):
        return "yaml"
    if lower.endswith(".etr"):
        return "etr"
    return "yaml" if re.search(r"^strategy\s*:", text, re.M) else "etr"


def analyse(path: str, text: str, previous: Analysis | None = None) -> Analysis:
    """Lint ``text`` as the file at ``path`` (its folder's ``[tool.etrobo-dsl]`` applies)."""
    from etrobo_dsl.errors import EtroboError
    from etrobo_dsl.lint import LintConfig, lint_text, load_config

    syntax = syntax_for(path, text)
    suffix = ".yaml" if syntax == "yaml" else ".etr"
    lint_path = path if path.lower().endswith((".etr", ".yaml", ".yml")) else path + suffix
    config_problem: list[Diagnostic] = []
    try:
        config = load_config(Path(path).parent)
    except EtroboError as exc:  # an unreadable pyproject.toml: say so, lint with defaults
        config = LintConfig()
        config_problem.append(Diagnostic("E902", "bad-config", Severity.ERROR, str(exc), None))
    loader = previous.loader if previous is not None else IncrementalLoader()
    report = lint_text(text, lint_path, config=config, loader=loader.load)
    out = Analysis(path, text, syntax, tuple(config_problem) + report.diagnostics,
                   report.strategy, lines=text.splitlines(), loader=loader)
    if report.strategy is None and previous is not None and previous.index is not None:
        out.previous, out.stale = previous.index, True
    return out


# ---------------------------------------------------------------------- the outline
@dataclass(frozen=True)
class Outline:
    kind: str
    name: str
    line: int  # 1-based
    column: int
    end_line: int
    end_column: int
    children: tuple["Outline", ...] = ()


_ETR_HEAD = re.compile(r"^\s*(section|machine|state|final|profile|param|run)\s+([A-Za-z_]\w*)")
_YAML_PLAN = re.compile(r"^\s*-\s*(section|run)\s*:\s*([A-Za-z_]\w*)")


def outline(a: Analysis) -> list[Outline]:
    """Plan items, machines with their states, profiles and params. From the IR when
    this version loaded; otherwise from a line scan, so that a file being edited keeps
    its outline."""
    if a.strategy is not None and a.index is not None and not a.stale:
        return [_from_symbol(s) for s in a.index.symbols]
    return _scan_outline(a)


def _from_symbol(s: Symbol) -> Outline:
    return Outline(s.kind, s.name, s.full.line, s.full.column, s.full.end_line, s.full.end_column,
                   tuple(_from_symbol(c) for c in s.children))


def _scan_outline(a: Analysis) -> list[Outline]:
    out: list[Outline] = []
    machine: tuple[str, int, int, list[Outline]] | None = None
    for n, line in enumerate(a.lines, 1):
        m = (_ETR_HEAD.match(line) if a.syntax == "etr" else _YAML_PLAN.match(line))
        if m is None:
            continue
        kind, name = m.group(1), m.group(2)
        column = m.start(2) + 1
        entry = Outline("state" if kind == "final" else kind, name, n, column, n, m.end(2) + 1)
        if kind == "machine":
            if machine is not None:
                out.append(Outline("machine", machine[0], machine[1], machine[2], n - 1, 1,
                                   tuple(machine[3])))
            machine = (name, n, column, [])
        elif kind in ("state", "final") and machine is not None:
            machine[3].append(entry)
        else:
            out.append(entry)
    if machine is not None:
        out.append(Outline("machine", machine[0], machine[1], machine[2], len(a.lines), 1,
                           tuple(machine[3])))
    return out


# ---------------------------------------------------------------------- hover
def hover(a: Analysis, line: int, column: int) -> str | None:
    """Markdown for what is at ``line``/``column`` (1-based), or ``None``."""
    ix = a.index
    occ = ix.at(line, column) if ix is not None else None
    if occ is not None and ix is not None:
        text = _hover_occurrence(ix, occ)
        if text:
            return text
    return _hover_requirement(a, line, column)


def _hover_occurrence(ix: Index, occ: Occurrence) -> str | None:
    s = ix.strategy
    catalog = ix.catalog
    if occ.kind == "primitive":
        prim = catalog.get(occ.name)
        return primitive_markdown(prim) if prim is not None else None
    if occ.kind == "argument":
        prim = catalog.get(occ.owner)
        spec = prim.param(occ.name) if prim is not None else None
        return f"`{occ.owner}(…{_spec_signature(spec)}…)`\n\n{spec.doc}" if spec else None
    if occ.kind == "param":
        owner = s.machine(occ.scope) if occ.scope else None
        p = next((p for p in (owner.params if owner else s.params) if p.name == occ.name), None)
        return _param_markdown(p, owner) if p is not None else None
    if occ.kind == "profile":
        prof = s.profile(occ.name)
        if prof is None:
            return None
        from etrobo_dsl.lang.writer_etr import call

        return f"profile **{prof.name}**\n\n```etr\n{call(prof.controller)}\n```"
    if occ.kind == "state":
        m = s.machine(occ.scope)
        st = m.state(occ.name) if m is not None else None
        return _state_markdown(m, st) if m is not None and st is not None else None
    if occ.kind == "machine":
        m = s.machine(occ.name)
        return _machine_markdown(m) if m is not None else None
    return None


def _unit_of(spec: ParamSpec) -> str:
    from etrobo_dsl.units import CANONICAL

    if spec.kind == "enum":
        return "|".join(spec.choices)
    if spec.kind != "quantity" or spec.dim is None:
        return spec.kind
    return CANONICAL.get(spec.dim, "") or "number"


def _bound(b: float | RobotLimit | None) -> str:
    if b is None:
        return ""
    if isinstance(b, RobotLimit):
        return f"{'-' if b.negate else ''}robot {b.key}"
    return f"{b:g}"


def _spec_signature(spec: ParamSpec) -> str:
    text = f"{spec.name}: {_unit_of(spec)}"
    if spec.default is not None:
        text += f" = {spec.default}"
    elif spec.required:
        text += " (required)"
    return text


def primitive_markdown(prim: Primitive) -> str:
    """A primitive's signature with units, its doc, its events and whether it completes."""
    args = ", ".join(_spec_signature(p) for p in prim.params)
    lines = [f"```etr\n{prim.name}({args})\n```", f"*{prim.kind.value}*. {prim.doc}".strip()]
    rows = []
    for p in prim.params:
        limits = ""
        if p.min is not None or p.max is not None:
            limits = f" [{_bound(p.min)} .. {_bound(p.max)}]"
        rows.append(f"- `{p.name}` ({_unit_of(p)}{limits}): {p.doc}".rstrip(": "))
    if rows:
        lines.append("\n".join(rows))
    if prim.events:
        lines.append("Events: " + ", ".join(f"`{e}`" for e in prim.events))
    if prim.kind is Kind.ACTION:
        done = ("raises `done` when it completes" if not prim.completes_when else
                "raises `done` when given " + " or ".join(f"`{n}`" for n in prim.completes_when))
        lines.append(done if prim.completes else "runs until a transition leaves it")
    return "\n\n".join(lines)


def _param_markdown(p: ir.Param, machine: ir.Machine | None) -> str:
    from etrobo_dsl.lang.writer_etr import expr

    where = f"parameter of machine **{machine.name}**" if machine else "param"
    text = f"{where} **{p.name}** = `{expr(p.default)}`"
    if p.low is not None and p.high is not None:
        text += f", range `{expr(p.low)} .. {expr(p.high)}`"
    if p.doc:
        text += f"\n\n{p.doc}"
    if p.reqs:
        text += "\n\nreq " + ", ".join(p.reqs)
    return text


def _state_markdown(m: ir.Machine, st: ir.State) -> str:
    from etrobo_dsl.lang.writer_etr import action, transition

    head = f"{'final ' if st.final else ''}state **{st.name}** of machine **{m.name}**"
    if m.initial == st.name:
        head += " (initial)"
    lines = [head]
    if st.do is not None:
        lines.append(f"do `{action(st.do)}`")
    trans = [f"- `{transition(t)}`" for t in st.transitions]
    if st.timeout is not None:
        from etrobo_dsl.lang.writer_etr import expr

        trans.append(f"- `timeout {expr(st.timeout.after)} -> {st.timeout.target}`")
    if trans:
        lines.append("\n".join(trans))
    return "\n\n".join(lines)


def _machine_markdown(m: ir.Machine) -> str:
    from etrobo_dsl.lang.writer_etr import param

    params = ", ".join(param(p).removeprefix("param ") for p in m.params)
    states = ", ".join(("final " if s.final else "") + s.name for s in m.states)
    return f"machine **{m.name}**({params})\n\ninitial `{m.initial}`; states: {states}"


def _hover_requirement(a: Analysis, line: int, column: int) -> str | None:
    if not (1 <= line <= len(a.lines)):
        return None
    text = a.lines[line - 1]
    for m in _REQ_ID.finditer(text):
        if m.start() <= column - 1 <= m.end():
            req = _requirements(a.path)
            item = req.get(m.group()) if req is not None else None
            if item is None:
                return None
            return f"**{item.id}** {item.text}"
    return None


def _requirements(path: str):  # type: ignore[no-untyped-def]
    """The requirements file the folder's configuration names, or one beside the file."""
    from etrobo_dsl.errors import EtroboError
    from etrobo_dsl.lint import load_config
    from etrobo_dsl.requirements import load_requirements

    folder = Path(path).parent
    config = load_config(folder)
    candidates = [config.requirements] if config.requirements else []
    candidates.append(os.fspath(folder / "requirements.yaml"))
    for c in candidates:
        if c and os.path.isfile(c):
            try:
                return load_requirements(c)
            except EtroboError:
                return None
    return None


# ---------------------------------------------------------------------- completion
@dataclass(frozen=True)
class Completion:
    label: str
    kind: str  # keyword | primitive | machine | argument | state | profile | param | unit | condition
    detail: str = ""
    doc: str = ""
    insert: str | None = None


_NUMBER_END = re.compile(r"(?<![\w.])[-+]?\d+(?:\.\d*)?(?:[eE][-+]?\d+)?\s+$|\d\s*$")
_TARGET_END = re.compile(r"(->|goto\s*:)\s*\w*$")
_PROFILE_END = re.compile(r"profile\s*=\s*\w*$")
_CONDITION_END = re.compile(r"(\bon|\buntil|\bif|\bwhen\s*:|\band|\bor|\bnot)\s+\w*$")
_ACTION_END = re.compile(r"(\bdo|\bentry|\bexit|\brun|-\s*run\s*:|\bdo\s*:)\s*\w*$")


def _open_call(before: str) -> str | None:
    """The name of the innermost call whose parenthesis is open at the end of ``before``."""
    depth = 0
    for i in range(len(before) - 1, -1, -1):
        ch = before[i]
        if ch == ")":
            depth += 1
        elif ch == "(":
            if depth == 0:
                m = re.search(r"([A-Za-z_]\w*)\s*$", before[:i])
                return m.group(1) if m else None
            depth -= 1
    return None


def complete(a: Analysis, line: int, column: int) -> list[Completion]:
    """What may be written at ``line``/``column`` (1-based; the cursor stands before
    that column)."""
    text = a.lines[line - 1] if 1 <= line <= len(a.lines) else ""
    before = text[: max(0, column - 1)]
    ix = a.index
    catalog = ix.catalog if ix is not None else default_catalog()
    if _TARGET_END.search(before):
        return _states(a, line)
    if _PROFILE_END.search(before):
        names = [p.name for p in ix.strategy.profiles] if ix is not None else []
        return [Completion(n, "profile", "profile") for n in names]
    if _NUMBER_END.search(before) and not before.rstrip().endswith(("=", "(")):
        from etrobo_dsl.units import UNITS

        return [Completion(u, "unit", dim.value) for u, (dim, _f) in UNITS.items()]
    call = _open_call(before)
    if call is not None and re.search(r"[(,]\s*\w*$", before):
        return _arguments(a, call)
    if _CONDITION_END.search(before):
        out = [Completion(p.name, "condition", _condition_detail(p), p.doc)
               for p in catalog.of_kind(Kind.CONDITION)]
        out += [Completion(n, "param", "param") for n in _param_names(a, line)]
        return out
    if _ACTION_END.search(before):
        out = [Completion(p.name, "primitive", "action", p.doc, insert=f"{p.name}(")
               for p in catalog.of_kind(Kind.ACTION)]
        if ix is not None:
            out += [Completion(m.name, "machine", "machine", insert=f"{m.name}(")
                    for m in ix.strategy.machines]
        return out
    words = YAML_KEYS if a.syntax == "yaml" and not before.strip() else KEYWORDS
    out = [Completion(k, "keyword") for k in words]
    out += [Completion(p.name, "primitive", p.kind.value, p.doc) for p in catalog]
    out += [Completion(n, "param", "param") for n in _param_names(a, line)]
    return out


def _condition_detail(p: Primitive) -> str:
    if p.value is None or p.value == "bool":
        return "detector"
    return f"reading ({p.value})"


def _states(a: Analysis, line: int) -> list[Completion]:
    ix = a.index
    if ix is None:
        return []
    m = ix.machine_at(line)
    if m is None:
        return []
    return [Completion(s.name, "state", ("final state" if s.final else "state") + f" of {m.name}")
            for s in m.states]


def _param_names(a: Analysis, line: int) -> list[str]:
    ix = a.index
    if ix is None:
        return []
    names = [p.name for p in ix.strategy.params]
    m = ix.machine_at(line)
    if m is not None:
        names = [p.name for p in m.params] + [n for n in names if n not in {p.name for p in m.params}]
    return names


def _arguments(a: Analysis, func: str) -> list[Completion]:
    ix = a.index
    catalog = ix.catalog if ix is not None else default_catalog()
    prim = catalog.get(func)
    if prim is not None:
        return [Completion(p.name, "argument", _unit_of(p), p.doc, insert=f"{p.name}=")
                for p in prim.params]
    m = ix.strategy.machine(func) if ix is not None else None
    if m is not None:
        from etrobo_dsl.lang.writer_etr import expr

        return [Completion(p.name, "argument", f"default {expr(p.default)}", insert=f"{p.name}=")
                for p in m.params]
    return []
