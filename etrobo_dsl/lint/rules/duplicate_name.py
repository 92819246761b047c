"""Two definitions share a name: states of one machine, machines, profiles, params,
parameters of one machine, or plan items (section names and `run ... as` labels);
or a machine is named like a catalog primitive.

References by name would be ambiguous, and per-section results (times, budgets,
success rates) are keyed by these names. The first definition is the one used; the
later one is reported.

Failing example (etr):

    strategy demo
    plan {
      section go { do line_trace(edge=left) until course_distance >= 1000 mm }
      section go { do line_trace(edge=right) until course_distance >= 2000 mm }
    }

Passing example (etr):

    strategy demo
    plan {
      section go { do line_trace(edge=left) until course_distance >= 1000 mm }
      section go_on { do line_trace(edge=right) until course_distance >= 2000 mm }
    }

Failing example (yaml):

    strategy: demo
    plan:
      - section: go
        do: line_trace(edge=left)
        until: course_distance >= 1000 mm
      - section: go
        do: line_trace(edge=right)
        until: course_distance >= 2000 mm

Passing example (yaml):

    strategy: demo
    plan:
      - section: go
        do: line_trace(edge=left)
        until: course_distance >= 1000 mm
      - section: go_on
        do: line_trace(edge=right)
        until: course_distance >= 2000 mm
"""

from __future__ import annotations

from typing import Any, Callable, Iterable, Iterator

from etrobo_dsl.diagnostics import Diagnostic, Severity
from etrobo_dsl.ir import Section, Span
from etrobo_dsl.lint.context import LintContext

CODE = "E107"
NAME = "duplicate-name"
SEVERITY = Severity.ERROR


def check(ctx: LintContext) -> Iterator[Diagnostic]:
    st = ctx.strategy
    yield from _dups("machine", ((m.name, m.span) for m in st.machines))
    for m in st.machines:
        if m.name in ctx.catalog:
            yield Diagnostic(CODE, NAME, SEVERITY, f"machine '{m.name}' has the name of the "
                             f"catalog primitive {m.name}()", m.span,
                             "rename the machine: a call would be ambiguous")
    yield from _dups("profile", ((p.name, p.span) for p in st.profiles))
    yield from _dups("param", ((p.name, p.span) for p in st.params))
    yield from _dups("plan item", ((i.name if isinstance(i, Section) else i.label, i.span)
                                   for i in st.plan), "the plan")
    for m in st.machines:
        yield from _dups("state", ((s.name, s) for s in m.states), f"machine '{m.name}'",
                         lambda s: ctx.word_span(s.span, s.name) or s.span)
        yield from _dups("parameter", ((p.name, p.span) for p in m.params),
                         f"machine '{m.name}'")


def _dups(what: str, items: Iterable[tuple[str, Any]], owner: str = "the strategy",
          span_of: Callable[[Any], Span | None] = lambda span: span) -> Iterator[Diagnostic]:
    """One finding per later definition: "state 'go' is defined twice in machine 'm'".
    ``span_of`` finds where a definition is written, for the duplicates only."""
    first: dict[str, Any] = {}
    for name, item in items:
        if name not in first:
            first[name] = item
            continue
        where, span = span_of(first[name]), span_of(item)
        yield Diagnostic(CODE, NAME, SEVERITY, f"{what} '{name}' is defined twice in {owner}",
                         span,
                         f"first defined at line {where.line}; rename one" if where
                         else "rename one")
