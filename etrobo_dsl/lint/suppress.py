"""Inline suppression comments: ``# etrobo: ignore[CODES]`` and ``ignore-file[CODES]``.

Both syntaxes use ``#`` comments: :func:`etrobo_dsl.lang.directives.directives` finds
them, as it finds the robustness report's ``# etrobo: narrow[...]``.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from etrobo_dsl.diagnostics import Diagnostic
from etrobo_dsl.lang.directives import directives

_COMMENT = re.compile(r"#\s*etrobo:\s*(ignore-file|ignore)\[([^\]]*)\]")


@dataclass(frozen=True)
class Suppression:
    line: int
    column: int  # 1-based, of the comment
    end_column: int
    codes: tuple[str, ...]
    whole_file: bool


def find_suppressions(source: str) -> list[Suppression]:
    found: list[Suppression] = []
    for number, m in directives(source, _COMMENT):
        codes = tuple(c.strip() for c in m.group(2).split(",") if c.strip())
        found.append(Suppression(number, m.start() + 1, m.end() + 1, codes, m.group(1) == "ignore-file"))
    return found


def _hit(pattern: str, d: Diagnostic) -> bool:
    return pattern == d.name or pattern.upper() == d.code.upper()


def apply_suppressions(diags: list[Diagnostic], suppressions: list[Suppression]
                       ) -> tuple[list[Diagnostic], list[tuple[Suppression, str]]]:
    """Drop suppressed findings; return the kept ones and the unused (suppression, code)s."""
    if not suppressions:
        return diags, []
    used: set[tuple[int, str]] = set()
    by_line: dict[int, list[tuple[int, Suppression]]] = {}
    whole: list[tuple[int, Suppression]] = []
    for i, s in enumerate(suppressions):
        (whole if s.whole_file else by_line.setdefault(s.line, [])).append((i, s))
    kept: list[Diagnostic] = []
    for d in diags:
        line = d.span.line if d.span is not None else None
        candidates = (by_line.get(line, []) if line is not None else []) + whole
        hit = False
        for i, s in candidates:
            for code in s.codes:
                if _hit(code, d):
                    used.add((i, code))
                    hit = True
        if not hit:
            kept.append(d)
    unused = [(s, code) for i, s in enumerate(suppressions) for code in s.codes
              if (i, code) not in used]
    return kept, unused
