"""``etrobo-dsl convert FILE [--to yaml|etr] [-o FILE]``: the same strategy in the other syntax.

The output loads into the same IR as the input (a test checks every shipped
strategy). Comments are carried across to the same nodes (header comments at the top,
a comment above a statement/key above it, a trailing one, such as
``# etrobo: ignore[E401]``, on the line of the element it follows), so the converted
file lints the same. A file with errors is refused with its findings (exit 1).
"""

from __future__ import annotations

import argparse
import sys
from typing import TYPE_CHECKING


if TYPE_CHECKING:
    from etrobo_dsl.lint.suppress import Suppression


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("file", metavar="FILE", help="a strategy (.etr, .yaml or .yml)")
    parser.add_argument("--to", choices=("yaml", "etr"),
                        help="the syntax to write (default: the other one)")
    parser.add_argument("-o", "--output", metavar="FILE",
                        help="write here instead of to stdout ('-': stdout; never the input file)")


def run(args: argparse.Namespace) -> int:
    from etrobo_dsl.cli.cmd_fmt import print_findings, write_atomic
    from etrobo_dsl.diagnostics import has_errors
    from etrobo_dsl.fileio import refuse_same_file
    from etrobo_dsl.lang import check_same_meaning, convert_source, load_file

    result = load_file(args.file)
    if result.strategy is None or has_errors(result.diagnostics):
        print_findings(result.path, result.source, result.diagnostics)
        return 1
    if args.to is None:  # .etr -> yaml, .yaml -> etr
        args.to = "yaml" if result.syntax == "etr" else "etr"
    text = convert_source(result.strategy, result.source, result.syntax, args.to,
                          args.output or f"<{args.to}>")
    if "etrobo:" in result.source:
        text = keep_suppressions(result.source, result.syntax, text, args.to, args.file)
        check_same_meaning(result.strategy, text, args.to, args.output or f"<{args.to}>")
    if args.output:
        refuse_same_file(args.output, args.file)  # by identity: ../d/v.etr is v.etr too
        write_atomic(args.output, text)  # an unwritable path is a usage error (exit 2)
    else:
        sys.stdout.write(text)
    return 0


def keep_suppressions(source: str, syntax: str, text: str, target: str, path: str) -> str:
    """``text`` with each ``# etrobo: ignore[...]`` comment on the output line where the
    findings it silences in ``source`` land, so the converted file lints the same.

    The comments were placed by node (lang/convert_comments.py); the linter decides
    where a finding is reported, which may be another line in the other syntax (a
    one-line ``.etr`` section is four YAML lines). Both texts are linted with their
    suppressions switched off, findings are paired by code and message, and a
    suppression comment that is on the wrong line is moved whole to the right one.
    One whose findings land on several output lines goes to the first, with a note on stderr.
    """
    from etrobo_dsl.lint.suppress import find_suppressions

    before = _raw_findings(source, syntax, path)
    after = _raw_findings(text, target, path)
    rows = text.split("\n")
    placed = {(s.line, s.column): s for s in find_suppressions(text) if not s.whole_file}
    moves: dict[int, int] = {}  # output line of a suppression comment -> line it belongs on
    for sup in find_suppressions(source):
        if sup.whole_file:
            continue
        lines = {after[key][n] for key, n in _hits(before, sup.line, sup.codes) if n < len(after.get(key, ()))}
        here = [s for s in placed.values() if _same_comment(s, sup, source, text)]
        if not lines or not here:
            continue
        current = here[0]
        del placed[(current.line, current.column)]
        if not rows[current.line - 1][:current.column - 1].strip():
            continue  # on its own line: it silences nothing in either syntax
        if len(lines) > 1:
            print(f"etrobo-dsl: note: {path}:{sup.line}: the suppression's findings are on "
                  f"{len(lines)} lines of the {target} output; it is kept on one of them",
                  file=sys.stderr)
        target_line = min(lines)
        if target_line != current.line:
            moves[current.line] = target_line
    for old, new in moves.items():
        code, comment = _split(rows[old - 1], text, old)
        rows[old - 1] = code
        rows[new - 1] = f"{rows[new - 1].rstrip()}  {comment}"
    # a suppression alone on its line silences nothing, so no line is left empty here
    return "\n".join(row for i, row in enumerate(rows, 1) if row.strip() or i not in moves)


def _raw_findings(text: str, syntax: str, path: str) -> dict[tuple[str, str], list[int]]:
    """Lines of each (code, message) finding of ``text`` with suppressions switched off
    (``etrobo;`` is not a suppression; the text keeps its length, so lines stay)."""
    from pathlib import Path

    from etrobo_dsl.lint import LintConfig, lint_text, load_config

    try:
        config = load_config(Path(path).parent)
    except Exception:  # noqa: BLE001 - a broken config: lint with the defaults
        config = LintConfig()
    report = lint_text(text.replace("etrobo:", "etrobo;"), f"{Path(path).stem}.{syntax}", config=config)
    found: dict[tuple[str, str], list[int]] = {}
    for d in report.diagnostics:
        if d.span is not None:
            found.setdefault((d.code, d.message), []).append(d.span.line)
    return found


def _hits(found: dict[tuple[str, str], list[int]], line: int, codes: tuple[str, ...]
          ) -> list[tuple[tuple[str, str], int]]:
    """(finding key, its index among equal findings) of each finding a suppression silences."""
    from etrobo_dsl.lint import get_rule

    out = []
    for key, lines in found.items():
        rule = get_rule(key[0])
        names = {key[0].upper(), getattr(rule, "name", key[0]).upper()}
        if any(c.upper() in names for c in codes):
            out += [(key, n) for n, at in enumerate(lines) if at == line]
    return out


def _same_comment(placed: "Suppression", sup: "Suppression", source: str, text: str) -> bool:
    """The output suppression is the source's (the same ``# etrobo: ...`` text)."""
    def frag(s: "Suppression", t: str) -> str:
        rows = t.splitlines()  # the lines find_suppressions counts
        row = rows[s.line - 1] if s.line <= len(rows) else ""
        return row[s.column - 1:s.end_column - 1]

    return frag(placed, text) == frag(sup, source)


def _split(row: str, text: str, line: int) -> tuple[str, str]:
    """``(code, comment)`` of an output row: the comment runs from its ``#`` to the end."""
    from etrobo_dsl.lint.suppress import find_suppressions

    column = min(s.column for s in find_suppressions(text) if s.line == line)
    return row[:column - 1].rstrip(), row[column - 1:]
