"""State-machine diagrams (mermaid ``stateDiagram-v2`` and Graphviz dot), drawn the way
the seed draws its UML state machines: an initial marker, states with their do/entry/
exit actions, final states, and arrows labelled ``event [guard] / effect``. A timeout
is an arrow labelled ``after 8 s``; a machine-level transition is drawn from every
state (dashed in dot, marked "(any state)" in mermaid).
"""

from __future__ import annotations

from dataclasses import dataclass

from etrobo_dsl.errors import UsageError
from etrobo_dsl.ir import ActionRef, Expr, Machine, Strategy, Transition


@dataclass(frozen=True)
class Edge:
    src: str
    dst: str
    label: str
    machine_level: bool = False


def _expr(e: Expr) -> str:
    from etrobo_dsl.lang.writer_etr import expr  # the canonical printer of the language

    return expr(e)


def _action(a: ActionRef) -> str:
    from etrobo_dsl.lang.writer_etr import action

    return action(a)


def transition_label(t: Transition) -> str:
    """``event [guard] / effect, effect``."""
    text = _expr(t.event)
    if t.guard is not None:
        text += f" [{_expr(t.guard)}]"
    if t.effects:
        text += " / " + ", ".join(_action(e) for e in t.effects)
    return text


def edges(m: Machine) -> list[Edge]:
    out: list[Edge] = []
    for s in m.states:
        if s.final:
            continue
        for t in m.transitions:
            out.append(Edge(s.name, t.target, transition_label(t), True))
        for t in s.transitions:
            out.append(Edge(s.name, t.target, transition_label(t)))
        if s.timeout is not None:
            out.append(Edge(s.name, s.timeout.target, f"after {_expr(s.timeout.after)}"))
    return out


def state_lines(m: Machine, name: str) -> list[str]:
    s = m.state(name)
    if s is None:
        return []
    lines = [f"entry / {_action(a)}" for a in s.entry]
    if s.do is not None:
        lines.append(f"do / {_action(s.do)}")
    lines += [f"exit / {_action(a)}" for a in s.exit]
    return lines


def select(strategy: Strategy, machine: str | None) -> list[Machine]:
    if machine is None:
        if not strategy.machines:
            raise UsageError(f"strategy '{strategy.name}' has no state machines to draw")
        return list(strategy.machines)
    found = strategy.machine(machine)
    if found is None:
        import difflib

        close = difflib.get_close_matches(machine, [m.name for m in strategy.machines], n=1)
        raise UsageError(f"no machine '{machine}' in strategy '{strategy.name}'",
                         hint=f"did you mean '{close[0]}'?" if close else
                         "machines: " + ", ".join(m.name for m in strategy.machines))
    return [found]


# --------------------------------------------------------------------------- mermaid
def _mm(text: str) -> str:
    """Escape text for a mermaid label (``#`` and ``;`` end statements)."""
    return text.replace("#", "#35;").replace(";", "#59;").replace(":", "#58;")


def to_mermaid(strategy: Strategy, machine: str | None = None) -> str:
    machines = select(strategy, machine)
    nested = len(machines) > 1
    out = ["stateDiagram-v2"]
    for m in machines:
        pad = "    " if nested else "  "
        if nested:
            out.append(f"  state {m.name} {{")
        ident = {s.name: (f"{m.name}__{s.name}" if nested else f"s_{s.name}") for s in m.states}
        for s in m.states:
            out.append(f'{pad}state "{_mm(s.name)}" as {ident[s.name]}')
            for line in state_lines(m, s.name):
                out.append(f"{pad}{ident[s.name]} : {_mm(line)}")
        if m.initial in ident:
            out.append(f"{pad}[*] --> {ident[m.initial]}")
        for e in edges(m):
            dst = ident.get(e.dst, f"missing_{e.dst}")
            label = e.label + (" (any state)" if e.machine_level else "")
            out.append(f"{pad}{ident[e.src]} --> {dst} : {_mm(label)}")
        for s in m.states:
            if s.final:
                out.append(f"{pad}{ident[s.name]} --> [*]")
        if nested:
            out.append("  }")
    return "\n".join(out) + "\n"


# --------------------------------------------------------------------------- dot
def _q(text: str) -> str:
    """A dot string literal; newlines become dot's ``\\l`` (left-aligned line break)."""
    body = text.replace("\\", "\\\\").replace('"', '\\"')
    return '"' + body.replace("\n", "\\l") + ("\\l" if "\n" in text else "") + '"'


def to_dot(strategy: Strategy, machine: str | None = None) -> str:
    machines = select(strategy, machine)
    out = [f"digraph {_q(strategy.name)} {{", "  rankdir=LR;", "  compound=true;",
           '  node [shape=box, style=rounded, fontname="Helvetica"];',
           '  edge [fontname="Helvetica", fontsize=10];']
    for m in machines:
        out.append(f"  subgraph {_q('cluster_' + m.name)} {{")
        out.append(f"    label={_q(m.name)};")
        ident = {s.name: f"{m.name}.{s.name}" for s in m.states}
        init = f"{m.name}.__initial"
        out.append(f"    {_q(init)} [shape=point, width=0.15, label=\"\"];")
        for s in m.states:
            if s.final:
                out.append(f"    {_q(ident[s.name])} [shape=doublecircle, label={_q(s.name)}];")
                continue
            label = "\n".join([s.name] + state_lines(m, s.name))
            out.append(f"    {_q(ident[s.name])} [label={_q(label)}];")
        if m.initial in ident:
            out.append(f"    {_q(init)} -> {_q(ident[m.initial])};")
        for e in edges(m):
            dst = ident.get(e.dst, f"{m.name}.{e.dst}")
            style = ", style=dashed" if e.machine_level else ""
            out.append(f"    {_q(ident[e.src])} -> {_q(dst)} [label={_q(e.label)}{style}];")
        out.append("  }")
    out.append("}")
    return "\n".join(out) + "\n"
