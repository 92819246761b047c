"""Findings as values: one record feeds every output format (text, json, github, sarif)."""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum

from etrobo_dsl.ir import Span, Strategy


class Severity(str, Enum):
    ERROR = "error"
    WARNING = "warning"
    INFO = "info"


@dataclass(frozen=True, slots=True)
class Fix:
    """A suggested replacement of the text at ``span`` (a 'did you mean')."""

    span: Span
    replacement: str


@dataclass(frozen=True, slots=True)
class Diagnostic:
    code: str  # stable code, e.g. "E201"
    name: str  # readable name, e.g. "unknown-primitive"
    severity: Severity
    message: str
    span: Span | None
    hint: str | None = None
    fixes: tuple[Fix, ...] = field(default=())

    @property
    def is_error(self) -> bool:
        return self.severity is Severity.ERROR


def has_errors(diags: "list[Diagnostic] | tuple[Diagnostic, ...]") -> bool:
    return any(d.is_error for d in diags)


@dataclass(frozen=True)
class LintReport:
    """One file's lint result (:mod:`etrobo_dsl.lint`): its text, its findings and, when
    it loaded, its strategy. Defined here so a cached result
    (:mod:`etrobo_dsl.lintcache`) is built without importing the linter."""

    path: str
    source: str
    diagnostics: tuple[Diagnostic, ...]
    strategy: Strategy | None = None

    @property
    def has_errors(self) -> bool:
        return any(d.is_error for d in self.diagnostics)
