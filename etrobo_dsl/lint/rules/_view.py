"""Rules that report what the shared typing pass found (see ``lint/values.py``)."""

from __future__ import annotations

from typing import Iterator

from etrobo_dsl.diagnostics import Diagnostic, Severity
from etrobo_dsl.lint.context import LintContext


def from_analysis(ctx: LintContext, code: str, name: str, severity: Severity) -> Iterator[Diagnostic]:
    for p in ctx.analysis.problems(name):
        yield Diagnostic(code, name, severity, p.message, p.span, p.hint, p.fixes)
