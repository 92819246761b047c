"""A param, profile or machine is declared but nothing uses it.

An unused declaration is usually a leftover or a typo elsewhere (the section that
should use `curve` uses `straight`). A param you only sweep from the command line
still has to be used somewhere to have an effect.

Failing example (etr):

    strategy demo
    profile curve = pid(kp=1.2)
    plan {
      section go { do line_trace(edge=left) until course_distance >= 1000 mm }
    }

Passing example (etr):

    strategy demo
    profile curve = pid(kp=1.2)
    plan {
      section go { do line_trace(edge=left, profile=curve) until course_distance >= 1000 mm }
    }

Failing example (yaml):

    strategy: demo
    profiles:
      curve: pid(kp=1.2)
    plan:
      - section: go
        do: line_trace(edge=left)
        until: course_distance >= 1000 mm

Passing example (yaml):

    strategy: demo
    profiles:
      curve: pid(kp=1.2)
    plan:
      - section: go
        do: line_trace(edge=left, profile=curve)
        until: course_distance >= 1000 mm
"""

from __future__ import annotations

from typing import Iterator

from etrobo_dsl.diagnostics import Diagnostic, Severity
from etrobo_dsl.ir import Call, Name
from etrobo_dsl.lint.context import LintContext

CODE = "W110"
NAME = "unused-definition"
SEVERITY = Severity.WARNING

_MISSPELT = ("unknown-name", "unknown-profile", "unknown-primitive", "plan-undefined-machine")


def check(ctx: LintContext) -> Iterator[Diagnostic]:
    names: set[str] = set()
    called: set[str] = set()
    for node, _machine in ctx.expr_nodes:
        if isinstance(node, Name):
            names.add(node.id)
        elif isinstance(node, Call):
            called.add(node.func)
    # a misspelt use is meant for the definition its "did you mean" names: that finding
    # (unknown name, profile, primitive, machine) is the one report of the mistake
    meant = {f.replacement for kind in _MISSPELT for p in ctx.analysis.problems(kind)
             for f in p.fixes}
    names |= meant
    called |= meant
    st = ctx.strategy
    for p in st.params:
        if p.name not in names:
            yield Diagnostic(CODE, NAME, SEVERITY, f"param '{p.name}' is never used", p.span,
                             "use it in an argument or condition, or remove it")
    for prof in st.profiles:
        if prof.name not in names:
            yield Diagnostic(CODE, NAME, SEVERITY, f"profile '{prof.name}' is never used",
                             prof.span, f"use it: line_trace(profile={prof.name})")
    for m in st.machines:
        if m.name not in called:
            yield Diagnostic(CODE, NAME, SEVERITY, f"machine '{m.name}' is never run",
                             m.span, f"run it from the plan (`run {m.name}`) or call it from "
                             "a state")
