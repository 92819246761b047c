"""A produced value is consumed where no action can have produced it yet.

Values flow along the run: the plan in order, each machine from its initial state
along its transitions, into sub-machines and back. If no producer of `layout` can
run before the state that reads it, the value is not there when it is needed.

Failing example (etr):

    strategy demo
    plan { run m() }
    machine m {
      initial route
      state route { do plan_route(layout=layout) on done -> read }
      state read  { do read_barcode() -> layout on done -> finish }
      final finish
    }

Passing example (etr):

    strategy demo
    plan { run m() }
    machine m {
      initial read
      state read  { do read_barcode() -> layout on done -> route }
      state route { do plan_route(layout=layout) on done -> finish }
      final finish
    }

Failing example (yaml):

    strategy: demo
    plan:
      - run: m
    machines:
      m:
        initial: route
        states:
          route:
            do: plan_route(layout=layout)
            transitions: [{when: done, goto: read}]
          read:
            do: read_barcode() -> layout
            transitions: [{when: done, goto: finish}]
          finish: final

Passing example (yaml):

    strategy: demo
    plan:
      - run: m
    machines:
      m:
        initial: read
        states:
          read:
            do: read_barcode() -> layout
            transitions: [{when: done, goto: route}]
          route:
            do: plan_route(layout=layout)
            transitions: [{when: done, goto: finish}]
          finish: final
"""

from __future__ import annotations

from typing import Iterator

from etrobo_dsl.diagnostics import Diagnostic, Severity
from etrobo_dsl.ir import Name
from etrobo_dsl.lint.context import LintContext
from etrobo_dsl.lint.util import names_in

CODE = "W212"
NAME = "value-before-produced"
SEVERITY = Severity.WARNING


def check(ctx: LintContext) -> Iterator[Diagnostic]:
    produced = ctx.produced
    if not produced:
        return
    flow = ctx.flow
    sources = {name: [(flow.node_of(s.section, s.machine, s.state.name if s.state else None),
                       s.role) for s in sites] for name, sites in produced.items()}
    after_cache: dict[str, set[str]] = {}
    for site in ctx.action_sites:
        node = flow.node_of(site.section, site.machine, site.state.name if site.state else None)
        if node is None:
            continue
        for arg in site.ref.call.args:
            for name in names_in(arg.value):
                yield from _check(ctx, name, node, site.ref.bind, sources, after_cache)


def _check(ctx: LintContext, name: Name, node: str, bind: str | None,
           sources: dict[str, list[tuple[str | None, str]]], cache: dict[str, set[str]]
           ) -> Iterator[Diagnostic]:
    if name.id not in sources or name.id == bind:
        return
    if name.id in ctx.params:
        return  # a param of that name shadows nothing here; unknown-name covers clashes
    nodes = [n for n, _role in sources[name.id] if n is not None]
    if name.id not in cache:
        cache[name.id] = ctx.flow.after(nodes)
    if node in cache[name.id]:
        return
    if any(n == node and role == "entry" for n, role in sources[name.id]):
        return  # an entry action runs before the state's do, exit and effects
    yield Diagnostic(CODE, NAME, SEVERITY, f"'{name.id}' is used here before any action can "
                     "have produced it", name.span,
                     f"produce it earlier: a state before this one runs `... -> {name.id}`")
