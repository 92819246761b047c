"""`etrobo-dsl lint --fix`: apply the findings' machine-applicable fixes as span edits.

A fix is a "did you mean" replacement of one misspelt word (a state, primitive,
profile, argument, key, course, robot ...) that a finding carries in ``fixes``. Only
those words change, so comments, layout and line ends stay as they were, in both
syntaxes. A file that does not parse is left alone; a round of edits that repairs none
of the findings it was made for (or breaks the file) is dropped; the rounds stop when nothing is left to fix
(a second run changes nothing).
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import TYPE_CHECKING, Iterable, Mapping, Sequence

from etrobo_dsl.diagnostics import Diagnostic, Fix

if TYPE_CHECKING:
    from etrobo_dsl.ir import Expr
    from etrobo_dsl.lint import LintReport
    from etrobo_dsl.lint.config import LintConfig

#: loader codes after which the file is not a strategy that could be edited safely
UNPARSABLE = frozenset({"E001", "E002", "E007", "E008"})

#: rounds of fixing one file; a fix can reveal another (a misspelt machine hides its states)
MAX_ROUNDS = 5

#: what a fix may replace: one word as written in the file
_WORD = re.compile(r"[A-Za-z_][\w.-]*\Z")

_BOM = "\ufeff"


@dataclass(frozen=True)
class FixResult:
    path: str
    old: str  # the file's text as read (a byte-order mark kept)
    new: str  # the text with the fixes applied (== old when nothing was fixed)
    fixed: int  # findings the fixes repaired
    skipped: str = ""  # why the file was left alone, if it was

    @property
    def changed(self) -> bool:
        return self.new != self.old


def fixable(d: Diagnostic) -> bool:
    """Whether ``--fix`` can repair the finding (it carries a replacement)."""
    return bool(d.fixes)


def count_fixable(reports: Iterable[LintReport]) -> int:
    return sum(1 for r in reports for d in r.diagnostics if fixable(d))


def _line_starts(text: str) -> list[int]:
    starts = [0]
    at = text.find("\n")
    while at >= 0:
        starts.append(at + 1)
        at = text.find("\n", at + 1)
    return starts


def apply_fixes(text: str, fixes: Sequence[Fix]) -> str:
    """``text`` with each fix's span replaced; overlapping, multi-line or non-word edits
    are skipped (the first of two overlapping fixes wins)."""
    starts = _line_starts(text)
    edits: list[tuple[int, int, str]] = []
    for fix in fixes:
        s = fix.span
        if s.line != s.end_line or not 1 <= s.line <= len(starts) or s.column < 1:
            continue
        start = starts[s.line - 1] + s.column - 1
        end = starts[s.line - 1] + s.end_column - 1
        line_end = starts[s.line] - 1 if s.line < len(starts) else len(text)
        if end > line_end or not _WORD.match(text[start:end]) or \
                text[start:end] == fix.replacement:
            continue
        if any(start < e and b < end for b, e, _r in edits):
            continue
        edits.append((start, end, fix.replacement))
    for start, end, replacement in sorted(edits, reverse=True):
        text = text[:start] + replacement + text[end:]
    return text


def _findings(text: str, path: str, overrides: Sequence[str] | Mapping[str, Expr],
              config: LintConfig | None, robot: str | None) -> LintReport:
    from etrobo_dsl.lint import lint_text

    return lint_text(text, path, overrides=overrides, config=config, robot=robot)


def _unparsable(report: LintReport) -> bool:
    return report.strategy is None or any(d.code in UNPARSABLE for d in report.diagnostics)


def fix_text(text: str, path: str, *, overrides: Sequence[str] | Mapping[str, Expr] = (),
             config: LintConfig | None = None, robot: str | None = None) -> FixResult:
    """Apply every fix the findings of ``text`` carry, round after round."""
    bom = _BOM if text.startswith(_BOM) else ""
    body = text[len(bom):]
    report = _findings(body, path, overrides, config, robot)
    if _unparsable(report):
        return FixResult(path, text, text, 0, "it does not parse")
    fixed = 0
    for _round in range(MAX_ROUNDS):
        todo = [d for d in report.diagnostics if fixable(d)]
        if not todo:
            break
        candidate = apply_fixes(body, [f for d in todo for f in d.fixes])
        if candidate == body:
            break
        after = _findings(candidate, path, overrides, config, robot)
        left = {(d.code, d.message) for d in after.diagnostics}
        repaired = sum(1 for d in todo if (d.code, d.message) not in left)
        if _unparsable(after) or repaired == 0:
            break  # the edits did not help: keep the text as it was before them
        fixed += repaired
        body, report = candidate, after
    return FixResult(path, text, bom + body, fixed)


def fix_file(path: str, *, overrides: Sequence[str] | Mapping[str, Expr] = (),
             config: LintConfig | None = None, robot: str | None = None) -> FixResult:
    """:func:`fix_text` on a file's text (nothing is written; see ``write_fixes``)."""
    from etrobo_dsl.lang import load_file

    result = load_file(path)
    if not result.source:
        return FixResult(path, "", "", 0, "it could not be read as text")
    with open(path, "rb") as fh:
        bom = _BOM if fh.read(3) == _BOM.encode("utf-8") else ""
    return fix_text(bom + result.source, path, overrides=overrides, config=config,
                    robot=robot)


def write_fixes(result: FixResult) -> None:
    """Replace the file with the fixed text in one step (never half-written)."""
    from etrobo_dsl.fileio import write_text_atomic

    if result.changed:
        write_text_atomic(result.path, result.new, "fixed strategy")


def unified_diff(result: FixResult) -> str:
    import difflib

    def lines(text: str) -> list[str]:
        out = text.splitlines(keepends=True)
        if out and not out[-1].endswith(("\n", "\r")):
            out[-1] += "\n\\ No newline at end of file\n"
        return out

    return "".join(difflib.unified_diff(lines(result.old), lines(result.new),
                                        result.path, result.path))
