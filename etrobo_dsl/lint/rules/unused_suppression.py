"""An inline suppression comment suppresses nothing.

`# etrobo: ignore[E303, W210]` at the end of a line silences those codes (or rule
names) on that line; `# etrobo: ignore-file[W110]` on a line of its own silences them
in the whole file. A suppression that matches no finding is stale (the problem was
fixed, or the code is misspelt) and hides future findings, so it is reported.

Failing example (etr):

    strategy demo
    plan {
      section go { do line_trace(edge=left) until course_distance >= 1000 mm }  # etrobo: ignore[E303]
    }

Passing example (etr):

    strategy demo
    plan {
      section go { do line_trace(edge=left) until course_distance >= 1000 }  # etrobo: ignore[E303]
    }

Failing example (yaml):

    strategy: demo
    plan:
      - section: go
        do: line_trace(edge=left)
        until: course_distance >= 1000 mm  # etrobo: ignore[E303]

Passing example (yaml):

    strategy: demo
    plan:
      - section: go
        do: line_trace(edge=left)
        until: course_distance >= 1000  # etrobo: ignore[E303]
"""

from __future__ import annotations

from etrobo_dsl.diagnostics import Severity

CODE = "W901"
NAME = "unused-suppression"
SEVERITY = Severity.WARNING
# reported by the engine (lint/engine.py) after all other rules have run
