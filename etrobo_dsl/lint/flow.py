"""Graphs of the strategy: state transitions, machine calls, and the run's timeline.

All algorithms are linear in states + transitions (breadth-first searches, one
Tarjan pass), so a 2,000-state file lints in milliseconds.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass, field
from functools import cached_property
from typing import TYPE_CHECKING, Iterable, Iterator

from etrobo_dsl.ir import Machine, Section, Span, State

if TYPE_CHECKING:
    from etrobo_dsl.lint.context import LintContext

Node = tuple[str, str]  # ("section", name#index) or (machine, state)


def bfs(starts: Iterable[str], edges: dict[str, list[str]]) -> set[str]:
    seen = set(starts)
    queue = deque(seen)
    while queue:
        for nxt in edges.get(queue.popleft(), ()):
            if nxt not in seen:
                seen.add(nxt)
                queue.append(nxt)
    return seen


def exits(state: State) -> list[tuple[str, Span | None]]:
    """Where a state can go, as (target, span): its transitions, then its timeout."""
    out = [(t.target, t.span) for t in state.transitions]
    if state.timeout is not None:
        out.append((state.timeout.target, state.timeout.span))
    return out


#: the node a state whose exits are already a finding (an unknown target, a dead end)
#: leads to in the graphs the reachability rules search: it goes to every state, final
#: ones included, so one mistake is reported once, by its own rule
ANY = "*"


def is_dead_end(machine: Machine, state: State) -> bool:
    """A non-final state nothing can leave: no transition, no timeout, and no
    machine-level transition (dead-end-state's finding)."""
    return not (state.final or state.transitions or state.timeout is not None
                or machine.transitions)


@dataclass
class MachineGraph:
    machine: Machine
    edges: dict[str, list[str]]  # state -> known targets, machine-level ones included
    states: set[str]
    finals: set[str]
    #: states with an exit to an unknown state, or no exit at all (E104, E204 findings):
    #: the author meant them to go somewhere, so reachability treats them as going anywhere
    open: set[str] = field(default_factory=set)

    def _meant(self) -> dict[str, list[str]]:
        if not self.open:
            return self.edges
        meant = {src: list(targets) for src, targets in self.edges.items()}
        for src in self.open:
            meant.setdefault(src, []).append(ANY)
        meant[ANY] = sorted(self.states)
        return meant

    @cached_property
    def reachable(self) -> set[str]:
        """States the initial state can lead to, as the author meant the machine."""
        init = self.machine.initial
        if init is None or init not in self.states:
            return set()
        return bfs([init], self._meant()) - {ANY}

    @cached_property
    def reaches_final(self) -> set[str]:
        """States from which some final state can be reached (as meant, see ``open``)."""
        reverse: dict[str, list[str]] = {}
        for src, targets in self._meant().items():
            for t in targets:
                reverse.setdefault(t, []).append(src)
        return bfs(self.finals, reverse) - {ANY}


class Flow:
    def __init__(self, ctx: LintContext) -> None:
        self.ctx = ctx

    @cached_property
    def graphs(self) -> dict[int, MachineGraph]:
        out: dict[int, MachineGraph] = {}
        for m in self.ctx.strategy.machines:
            states = self.ctx.states(m)
            level = [t.target for t in m.transitions if t.target in states]
            unknown_level = any(t.target not in states for t in m.transitions)
            edges: dict[str, list[str]] = {}
            open_: set[str] = set()
            for s in m.states:
                if s.final:
                    continue
                every = [target for target, _span in exits(s)]
                targets = [target for target in every if target in states]
                edges.setdefault(s.name, []).extend(targets + level)
                if unknown_level or len(targets) < len(every) or is_dead_end(m, s):
                    open_.add(s.name)
            finals = {s.name for s in m.states if s.final}
            out[id(m)] = MachineGraph(m, edges, set(states), finals, open_)
        return out

    def graph(self, machine: Machine) -> MachineGraph:
        return self.graphs[id(machine)]

    def rooted(self) -> Iterator[tuple[Machine, MachineGraph]]:
        """Every machine whose initial state is one of its states, with its graph, in file
        order. A machine without one is initial-state's (E201) finding; the flow rules
        skip it, as from no initial state every state would look unreachable."""
        for m in self.ctx.strategy.machines:
            graph = self.graph(m)
            if m.initial in graph.states:
                yield m, graph

    # ------------------------------------------------------------------ machine calls
    @cached_property
    def calls(self) -> dict[str, list[tuple[str, Span | None]]]:
        """machine -> machines its states call as sub-machines (with the call span)."""
        out: dict[str, list[tuple[str, Span | None]]] = {}
        machines = self.ctx.machines
        for m, s in self.ctx.each_state():
            if s.do is not None and s.do.call.func in machines \
                    and self.ctx.catalog.get(s.do.call.func) is None:
                out.setdefault(m.name, []).append((s.do.call.func, s.do.call.span))
        return out

    def call_cycles(self) -> list[list[str]]:
        """Strongly connected components of the call graph that are cycles (Tarjan)."""
        graph = {k: [t for t, _ in v] for k, v in self.calls.items()}
        index: dict[str, int] = {}
        low: dict[str, int] = {}
        stack: list[str] = []
        on_stack: set[str] = set()
        cycles: list[list[str]] = []
        counter = 0
        for root in graph:
            if root in index:
                continue
            work = [(root, iter(graph.get(root, ())))]
            index[root] = low[root] = counter
            counter += 1
            stack.append(root)
            on_stack.add(root)
            while work:
                node, it = work[-1]
                advanced = False
                for nxt in it:
                    if nxt not in index:
                        index[nxt] = low[nxt] = counter
                        counter += 1
                        stack.append(nxt)
                        on_stack.add(nxt)
                        work.append((nxt, iter(graph.get(nxt, ()))))
                        advanced = True
                        break
                    if nxt in on_stack:
                        low[node] = min(low[node], index[nxt])
                if advanced:
                    continue
                work.pop()
                if work:
                    low[work[-1][0]] = min(low[work[-1][0]], low[node])
                if low[node] == index[node]:
                    comp: list[str] = []
                    while True:
                        top = stack.pop()
                        on_stack.discard(top)
                        comp.append(top)
                        if top == node:
                            break
                    if len(comp) > 1 or node in graph.get(node, ()):
                        cycles.append(sorted(comp))
        return cycles

    # ------------------------------------------------------------------ the timeline
    @cached_property
    def timeline(self) -> dict[str, list[str]]:
        """Execution-order edges over sections and machine states (context-insensitive).

        Nodes are ``"§<index>"`` for plan sections and ``"<machine>.<state>"``. A run
        item enters its machine's initial state and leaves from its final states; a
        sub-machine call goes to the callee's initial state and returns from its finals
        to the calling state.
        """
        ctx = self.ctx
        edges: dict[str, list[str]] = {}

        def add(a: str, b: str) -> None:
            edges.setdefault(a, []).append(b)

        def entry_exit(m: Machine) -> tuple[list[str], list[str]]:
            init = [f"{m.name}.{m.initial}"] if m.initial in ctx.states(m) else []
            return init, [f"{m.name}.{s.name}" for s in m.states if s.final]

        frontier: list[str] = []
        for i, item in enumerate(ctx.strategy.plan):
            if isinstance(item, Section):
                entries = exits = [f"§{i}"]
            else:
                m = ctx.machines.get(item.machine.func)
                entries, exits = entry_exit(m) if m is not None else ([], [])
            if not entries:
                continue
            for a in frontier:
                for b in entries:
                    add(a, b)
            frontier = exits
        for m in ctx.strategy.machines:
            graph = self.graph(m)
            for src, targets in graph.edges.items():
                for t in targets:
                    add(f"{m.name}.{src}", f"{m.name}.{t}")
            for s in m.states:
                callee = ctx.machines.get(s.do.call.func) if s.do is not None else None
                if callee is not None and ctx.catalog.get(callee.name) is None:
                    entries, exits = entry_exit(callee)
                    for b in entries:
                        add(f"{m.name}.{s.name}", b)
                    for a in exits:
                        add(a, f"{m.name}.{s.name}")
        return edges

    @cached_property
    def _section_index(self) -> dict[int, int]:
        return {id(item): i for i, item in enumerate(self.ctx.strategy.plan)}

    def node_of(self, section: Section | None, machine: Machine | None,
                state_name: str | None) -> str | None:
        """Timeline node of a site, or ``None`` (machine-level transitions have none)."""
        if section is not None:
            index = self._section_index.get(id(section))
            return None if index is None else f"§{index}"
        if machine is not None and state_name is not None:
            return f"{machine.name}.{state_name}"
        return None

    def after(self, nodes: Iterable[str]) -> set[str]:
        """Nodes that can run after one of ``nodes`` (one or more timeline steps)."""
        starts = [n for node in nodes for n in self.timeline.get(node, ())]
        return bfs(starts, self.timeline)
