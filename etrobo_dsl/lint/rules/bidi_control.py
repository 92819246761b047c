"""A bidirectional control character in the file can make it read differently from how it runs.

Unicode's embedding, override and isolate controls (U+202A..U+202E, U+2066..U+2069)
reorder how the characters after them are shown, in an editor, a diff or a code
review, while the parser still reads them in file order: a comment can seem to end
early and code can seem to sit inside a comment ("Trojan source", CVE-2021-42574).
A strategy has no use for them, so each line holding one is reported (the terminal
output of every command shows them as escapes such as `\\u202e`). Remove the
character; plain right-to-left text needs none of them.

Failing example (etr):

    strategy demo
    plan {
      section go { do line_trace(edge=left) until course_distance >= 1000 mm }  # \u202egninrut\u202c
    }

Passing example (etr):

    strategy demo
    plan {
      section go { do line_trace(edge=left) until course_distance >= 1000 mm }  # turning
    }

Failing example (yaml):

    strategy: demo
    plan:
      - section: go  # \u2067go back\u2069
        do: line_trace(edge=left)
        until: course_distance >= 1000 mm

Passing example (yaml):

    strategy: demo
    plan:
      - section: go  # go back
        do: line_trace(edge=left)
        until: course_distance >= 1000 mm
"""

from __future__ import annotations

import unicodedata
from typing import Iterator

from etrobo_dsl.diagnostics import Diagnostic, Severity
from etrobo_dsl.ir import Span
from etrobo_dsl.lint.context import LintContext
from etrobo_dsl.textsafe import BIDI_CONTROLS

CODE = "W903"
NAME = "bidi-control"
SEVERITY = Severity.WARNING


def check(ctx: LintContext) -> Iterator[Diagnostic]:
    if not any(ch in ctx.source for ch in BIDI_CONTROLS):
        return
    for number, text in enumerate(ctx.source.split("\n"), start=1):
        columns = [i for i, ch in enumerate(text, start=1) if ch in BIDI_CONTROLS]
        if not columns:
            continue
        ch = text[columns[0] - 1]
        more = f" (and {len(columns) - 1} more on this line)" if len(columns) > 1 else ""
        yield Diagnostic(CODE, NAME, SEVERITY,
                         f"bidirectional control U+{ord(ch):04X} {unicodedata.name(ch, '')}{more}: "
                         "the line is shown in another order than it is read",
                         Span(ctx.path, number, columns[0], number, columns[0] + 1),
                         "remove it; right-to-left text needs no control characters")
