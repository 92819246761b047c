"""Rule records built from the rule modules; the module docstring is the rule's doc.

A rule module has ``CODE``, ``NAME``, ``SEVERITY`` and ``check(ctx)``; optionally
``check_project(contexts)`` for findings over all files linted together. Its
docstring starts with a one-line summary, then says what and why, then gives examples
under headings ``Failing example (etr):`` / ``Passing example (yaml):`` (indented
blocks). The tests lint every example, so the documentation cannot drift.
"""

from __future__ import annotations

import inspect
import re
import textwrap
from dataclasses import dataclass
from types import ModuleType
from typing import TYPE_CHECKING, Callable, Iterable, Sequence

from etrobo_dsl.diagnostics import Diagnostic, Severity

if TYPE_CHECKING:
    from etrobo_dsl.lint.context import LintContext

_EXAMPLE = re.compile(r"^(Failing|Passing) example \((etr|yaml)\):\s*$", re.M)


@dataclass(frozen=True)
class Rule:
    code: str
    name: str
    severity: Severity
    doc: str  # the full documentation text (dedented docstring)
    check: Callable[[LintContext], Iterable[Diagnostic]] | None = None
    check_project: Callable[[Sequence[LintContext]], Iterable[Diagnostic]] | None = None
    origin: str = ""  # "loader" for the E0xx codes the loader emits

    @property
    def summary(self) -> str:
        """The first paragraph of the documentation, on one line."""
        first = self.doc.strip().split("\n\n", 1)[0]
        return " ".join(first.split()) or self.name

    @property
    def family(self) -> str:
        return self.code[1] if len(self.code) > 1 else ""

    def examples(self) -> dict[tuple[str, str], str]:
        """``{("fail"|"pass", "etr"|"yaml"): text}`` from the docstring's example blocks."""
        out: dict[tuple[str, str], str] = {}
        matches = list(_EXAMPLE.finditer(self.doc))
        for i, m in enumerate(matches):
            end = matches[i + 1].start() if i + 1 < len(matches) else len(self.doc)
            block = self.doc[m.end():end]
            lines = block.splitlines()
            body: list[str] = []
            for line in lines:
                if line.strip() and not line.startswith((" ", "\t")):
                    break  # the block ends at the next unindented paragraph
                body.append(line)
            out[("fail" if m.group(1) == "Failing" else "pass", m.group(2))] = \
                textwrap.dedent("\n".join(body)).strip("\n") + "\n"
        return out


def rule_from_module(module: ModuleType) -> Rule:
    severity = module.SEVERITY
    return Rule(
        code=module.CODE, name=module.NAME,
        severity=severity if isinstance(severity, Severity) else Severity(severity),
        doc=inspect.cleandoc(module.__doc__ or ""),
        check=getattr(module, "check", None),
        check_project=getattr(module, "check_project", None),
    )


def syntax_rules() -> list[Rule]:
    """Doc-only rules for the E0xx codes the language loader emits."""
    try:
        from etrobo_dsl.lang import SYNTAX_CODES
    except ImportError:  # the loader is not installed in this tree yet
        return []
    from etrobo_dsl.lint.rules import syntax

    return [Rule(code, name, Severity.ERROR, syntax.doc_for(code, name, text), origin="loader")
            for code, (name, text) in sorted(SYNTAX_CODES.items())]
