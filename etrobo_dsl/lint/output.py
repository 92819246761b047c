"""Output formats, all from the same :class:`Diagnostic` records: text, json, github.

SARIF lives in :mod:`etrobo_dsl.lint.sarif`.
"""

from __future__ import annotations

import json
import re
from typing import TYPE_CHECKING, Any, Sequence

from etrobo_dsl.diagnostics import Diagnostic, Severity
from etrobo_dsl.textsafe import BIDI_CONTROLS, escape_controls, escape_span

if TYPE_CHECKING:
    from etrobo_dsl.lint import LintReport

FORMATS = ("text", "json", "github", "sarif")


def format_diagnostics(reports: Sequence[LintReport], fmt: str = "text",
                       color: bool = False) -> str:
    if fmt == "json":
        return _json_safe(json.dumps([to_json(d, r.path) for r in reports for d in r.diagnostics],
                                     indent=2, ensure_ascii=False)) + "\n"
    if fmt == "github":
        return "".join(github_line(d, r.path) + "\n" for r in reports for d in r.diagnostics)
    if fmt == "sarif":
        from etrobo_dsl.lint.sarif import to_sarif

        return _json_safe(json.dumps(to_sarif(reports), indent=2, ensure_ascii=False)) + "\n"
    if fmt == "text":
        return format_text(reports, color)
    raise ValueError(f"unknown format {fmt!r}")


def _where(d: Diagnostic, path: str) -> tuple[str, int, int, int, int]:
    s = d.span
    if s is None:
        return path, 1, 1, 1, 1
    return s.file or path, s.line, s.column, s.end_line, s.end_column


def to_json(d: Diagnostic, path: str) -> dict[str, Any]:
    file, line, col, end_line, end_col = _where(d, path)
    return {
        "path": file, "line": line, "column": col, "end_line": end_line, "end_column": end_col,
        "code": d.code, "name": d.name, "severity": d.severity.value, "message": d.message,
        "hint": d.hint,
        "fixes": [{"line": f.span.line, "column": f.span.column, "end_line": f.span.end_line,
                   "end_column": f.span.end_column, "replacement": f.replacement}
                  for f in d.fixes],
    }


def _escape_data(text: str) -> str:
    return text.replace("%", "%25").replace("\r", "%0D").replace("\n", "%0A")


def _escape_prop(text: str) -> str:
    return _escape_data(_safe(text)).replace(":", "%3A").replace(",", "%2C")


def github_line(d: Diagnostic, path: str) -> str:
    """A GitHub Actions workflow command (``::error file=...,line=...::message``)."""
    file, line, col, end_line, end_col = _where(d, path)
    level = {"error": "error", "warning": "warning"}.get(d.severity.value, "notice")
    props = (f"file={_escape_prop(file)},line={line},col={col},endLine={end_line},"
             f"endColumn={end_col},title={_escape_prop(f'{d.code} {d.name}')}")
    message = _safe(d.message) + (f"\nhint: {_safe(d.hint)}" if d.hint else "")
    return f"::{level} {props}::{_escape_data(message)}"


_STYLE = {Severity.ERROR: "bold red", Severity.WARNING: "bold yellow", Severity.INFO: "bold cyan"}


def _caret(line_text: str, col: int, end_line: int, line: int, end_col: int) -> str:
    start = max(col - 1, 0)
    stop = end_col - 1 if end_line == line else len(line_text)
    width = max(stop - start, 1)
    # keep tabs so the caret lines up under the source text
    pad = "".join("\t" if ch == "\t" else " " for ch in line_text[:start])
    return pad + "^" + "~" * (width - 1)


#: widest source line shown in full under a finding; a longer one (generated or
#: minified text, one 9,000-character line) is cut to this many characters around the caret
SNIPPET_WIDTH = 100


def _clip(text: str, col: int, stop: int) -> tuple[str, int, int]:
    """``text`` cut to :data:`SNIPPET_WIDTH` around columns ``col`` .. ``stop`` (1-based,
    ``stop`` exclusive), with ``…`` where text was cut; returns the columns shifted to match."""
    if len(text) <= SNIPPET_WIDTH:
        return text, col, stop
    begin = max(0, min(col - 1 - SNIPPET_WIDTH // 4, len(text) - SNIPPET_WIDTH))
    end = begin + SNIPPET_WIDTH
    lead = "…" if begin > 0 else ""
    tail = "…" if end < len(text) else ""
    shift = begin - len(lead)
    return lead + text[begin:end] + tail, col - shift, min(stop, end + 1) - shift


def format_text(reports: Sequence[LintReport], color: bool = False) -> str:
    out: list[str] = []
    counts = {Severity.ERROR: 0, Severity.WARNING: 0, Severity.INFO: 0}
    files = 0
    for report in reports:
        lines = report.source.splitlines() if report.source else []
        other: dict[str, list[str]] = {}
        if report.diagnostics:
            files += 1
        for d in report.diagnostics:
            counts[d.severity] += 1
            file, line, col, end_line, end_col = _where(d, report.path)
            src = lines
            if d.span is not None and file != report.path:
                src = other.setdefault(file, _read_lines(file))
            file, message = _safe(file), _safe(d.message)
            head = f"{file}:{line}:{col}: {d.code} [{d.name}] {message}"
            if color:
                head = _paint(head, d, file, line, col, message)
            out.append(head)
            if d.span is not None and 0 < line <= len(src):
                stop = end_col if end_line == line else len(src[line - 1]) + 1
                text, col_shown, stop_shown = _clip(src[line - 1], col, stop)
                text, col_shown, stop_shown = escape_span(text, col_shown, stop_shown)
                out.append(f"  {text}")
                caret = _caret(text, col_shown, line, line, stop_shown)
                out.append(f"  {_paint_plain(caret, _STYLE[d.severity]) if color else caret}")
            if d.hint:
                out.append(f"  hint: {_safe(d.hint)}")
    out.append(summary(counts, files, len(reports)))
    fixable = sum(1 for r in reports for d in r.diagnostics if d.fixes)
    if fixable:
        out.append(f"{fixable} of them {'is' if fixable == 1 else 'are'} fixable with "
                   "`etrobo-dsl lint --fix` (`--diff` shows the edits).")
    return "\n".join(out) + "\n"


def summary(counts: dict[Severity, int], files_with: int, total_files: int) -> str:
    if not any(counts.values()):
        noun = "file" if total_files == 1 else "files"
        return f"All clean: {total_files} {noun} checked."
    parts = []
    for sev, noun in ((Severity.ERROR, "error"), (Severity.WARNING, "warning"),
                      (Severity.INFO, "note")):
        n = counts[sev]
        if n:
            parts.append(f"{n} {noun}{'' if n == 1 else 's'}")
    return f"Found {', '.join(parts)} in {files_with} of {total_files} " \
           f"file{'' if total_files == 1 else 's'}."


def _read_lines(path: str) -> list[str]:
    try:
        with open(path, encoding="utf-8", errors="replace") as fh:
            return fh.read().splitlines()
    except OSError:
        return []


def _paint_plain(text: str, style: str) -> str:
    from rich.text import Text

    return _render(Text(text, style=style))


def _paint(head: str, d: Diagnostic, file: str, line: int, col: int, message: str) -> str:
    from rich.text import Text

    t = Text()
    t.append(f"{file}:{line}:{col}:", style="bold")
    t.append(" ")
    t.append(d.code, style=_STYLE[d.severity])
    t.append(f" [{d.name}] ", style="dim")
    t.append(message)
    return _render(t)


def _safe(text: str) -> str:
    """User text (a path, a message quoting a name) with control characters shown as
    escapes: a strategy must not be able to drive the terminal (etrobo_dsl/textsafe.py)."""
    return escape_controls(text)


def _json_safe(text: str) -> str:
    """JSON text with the characters a terminal obeys that ``json.dumps`` leaves raw
    (DEL, C1 controls, bidirectional controls, U+2028/U+2029) written as ``\\uXXXX``:
    the same data for a JSON reader, nothing active when it is printed."""
    return _JSON_UNSAFE.sub(lambda m: f"\\u{ord(m.group()):04x}", text)


_JSON_UNSAFE = re.compile("[\x7f-\x9f\u2028\u2029" + BIDI_CONTROLS + "]")


def _render(text: object) -> str:
    from rich.console import Console

    console = Console(force_terminal=True, color_system="standard", width=10_000,
                      highlight=False, soft_wrap=True)
    with console.capture() as cap:
        console.print(text, end="")
    return cap.get()
