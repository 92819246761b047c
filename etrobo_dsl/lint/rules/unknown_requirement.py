"""A `req` tag names an id the requirements file does not have.

With a requirements file (`--requirements FILE`, or `requirements = "..."` under
`[tool.etrobo-dsl]` in pyproject.toml), every `req` id on the strategy, its params,
calibration, profiles, plan items, machines, states and transitions must be one of
its requirement or spec ids, so the traceability matrix has no dangling links.

Example (etr), with a requirements file that defines REQ01-11 but no REQ01-99:

    strategy demo
    param back_up = 15 mm req REQ01-99
    plan {
      section back { do drive(left=-30 %, right=-30 %, distance=back_up) until done }
    }

`req REQ01-11` passes. In YAML: `params: {back_up: {value: 15 mm, req: [REQ01-99]}}`.
"""

from __future__ import annotations

from typing import Iterator

from etrobo_dsl.diagnostics import Diagnostic, Severity
from etrobo_dsl.ir import Span
from etrobo_dsl.lint.context import LintContext
from etrobo_dsl.lint.util import suggestion

CODE = "E601"
NAME = "unknown-requirement"
SEVERITY = Severity.ERROR


def tagged(ctx: LintContext) -> Iterator[tuple[str, Span | None]]:
    """Every (requirement id, element span) the strategy tags."""
    st = ctx.strategy
    elements: list[object] = [st, *st.params, *st.profiles, *st.plan]
    if st.calibration is not None:
        elements.append(st.calibration)
    for m in st.machines:
        elements += [m, *m.params, *m.transitions]
        for s in m.states:
            elements += [s, *s.transitions]
    for element in elements:
        for rid in getattr(element, "reqs", ()):
            yield rid, getattr(element, "span", None)


def check(ctx: LintContext) -> Iterator[Diagnostic]:
    reqs = ctx.requirements
    if reqs is None:
        return
    known = reqs.ids
    for rid, span in tagged(ctx):
        if rid in known:
            continue
        where = ctx.word_span(span, rid)
        hint, fixes = suggestion(rid, known, where)
        yield Diagnostic(CODE, NAME, SEVERITY, f"requirement '{rid}' is not in {reqs.path}",
                         where or span, hint, fixes)
