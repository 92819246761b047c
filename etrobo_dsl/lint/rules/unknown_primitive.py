"""A call names no action, condition or controller in the catalog, and no machine.

Actions (`do`, `entry`, `exit`, effects) must be catalog actions or machines of the
file; conditions (`on`, `until`, guards) must be catalog conditions; a profile's
controller must be `pid` or `advanced_pid`. `etrobo-dsl primitives` lists them all.
The hint suggests the closest name, and the fix replaces it.

Failing example (etr):

    strategy demo
    plan {
      section go { do line_trase(edge=left) until course_distance >= 1000 mm }
    }

Passing example (etr):

    strategy demo
    plan {
      section go { do line_trace(edge=left) until course_distance >= 1000 mm }
    }

Failing example (yaml):

    strategy: demo
    plan:
      - section: go
        do: line_trase(edge=left)
        until: course_distance >= 1000 mm

Passing example (yaml):

    strategy: demo
    plan:
      - section: go
        do: line_trace(edge=left)
        until: course_distance >= 1000 mm
"""

from __future__ import annotations

import dataclasses
from typing import Iterator

from etrobo_dsl.diagnostics import Diagnostic, Severity
from etrobo_dsl.lint.context import LintContext
from etrobo_dsl.lint.rules._view import from_analysis

CODE = "E101"
NAME = "unknown-primitive"
SEVERITY = Severity.ERROR

#: a name the catalog lacks is often a plugin's primitive (an ``etrobo_dsl.primitives``
#: entry point, see examples/04_custom_primitive) whose package is not installed in
#: this environment: say so, since a typo is not the only cause
PLUGIN_HINT = ("if it comes from a plugin package, install that package (pip install PACKAGE); "
               "`etrobo-dsl primitives` lists the primitives installed")


def check(ctx: LintContext) -> Iterator[Diagnostic]:
    for d in from_analysis(ctx, CODE, NAME, SEVERITY):
        # "unknown action or machine 'x'", "unknown condition 'x'", "unknown controller
        # 'x'": the name is in no catalog (a misplaced known name says what it is
        # instead). A close name ("did you mean") is the likelier cause and stays alone.
        if d.message.startswith("unknown ") and not d.hint:
            d = dataclasses.replace(d, hint=f"no installed primitive has this name; {PLUGIN_HINT}")
        yield d
