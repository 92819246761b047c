"""The one scanner of ``# etrobo: ...`` comments in a strategy's source.

The linter's suppressions (``# etrobo: ignore[CODES]``, :mod:`etrobo_dsl.lint.suppress`)
and the robustness report's explanations (``# etrobo: narrow[NAME] REASON``,
:mod:`etrobo_dsl.lang.narrow`) are both such comments. Both syntaxes use ``#``
comments, so one scanner serves .etr and YAML files: each caller gives the pattern of
its own comment and gets every match with its 1-based line number.
"""

from __future__ import annotations

import re
from typing import Iterator

#: every directive comment has this in it (a cheap test before the pattern)
MARK = "etrobo:"


def directives(source: str, pattern: re.Pattern[str]) -> Iterator[tuple[int, re.Match[str]]]:
    """(line number, match) of each match of ``pattern`` on the lines of ``source``
    that hold :data:`MARK`, in line order, left to right on a line."""
    if MARK not in source:
        return
    for number, line in enumerate(source.splitlines(), start=1):
        if MARK in line:
            for m in pattern.finditer(line):
                yield number, m
