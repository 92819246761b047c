"""``etrobo-dsl fmt FILE... [--check | --write]``: the canonical text form of .etr files.

Without a flag the canonical text is printed. ``--check`` lists the files that would
change and exits 1 if there are any; ``--write`` rewrites them in place (through a
temporary file and ``os.replace``, so a file is never left half-written). Comments
are kept. A file with errors (or not UTF-8 text) is not formatted: its findings are
printed, exit 1. A directory stands for every .etr file under it (sorted, hidden
folders skipped), as for ``lint``; a directory without any is a usage error (exit 2).
"""

from __future__ import annotations

import argparse
import os
import sys

from etrobo_dsl.errors import StrategyError, UsageError


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("files", nargs="+", metavar="FILE", help=".etr strategy files, or directories (every .etr file under them)")
    mode = parser.add_mutually_exclusive_group()
    mode.add_argument("--check", action="store_true",
                      help="change nothing; list the files that are not formatted (exit 1 if any)")
    mode.add_argument("--write", action="store_true", help="rewrite the files in place")


def print_findings(path: str, source: str, diagnostics: tuple) -> None:  # type: ignore[type-arg]
    """Findings as ``path:line:col: CODE message`` with the source line and a caret."""
    from etrobo_dsl.lint import LintReport
    from etrobo_dsl.lint.output import format_text

    sys.stderr.write(format_text([LintReport(path, source, tuple(diagnostics))]))


def write_atomic(path: str, text: str, what: str = "output") -> None:
    """Replace ``path`` by ``text`` in one step: a crash leaves the old or the new file
    (the file keeps its mode). An unwritable path raises
    :class:`etrobo_dsl.fileio.OutputError` (a usage error, exit 2)."""
    from etrobo_dsl.fileio import write_text_atomic

    write_text_atomic(path, text, what)


def expand_paths(paths: list[str]) -> list[str]:
    """The files to format: named files as given, a directory as the .etr files under it."""
    files: list[str] = []
    for path in paths:
        if not os.path.isdir(path):
            files.append(path)
            continue
        found: list[str] = []
        for root, dirs, names in os.walk(path):
            dirs[:] = sorted(d for d in dirs if not d.startswith("."))
            found += [os.path.join(root, n) for n in names if n.endswith(".etr")]
        if not found:
            raise UsageError(f"{path}: is a directory with no .etr files in it",
                             hint="give .etr files, or a directory that holds some")
        files += sorted(found)
    return files


def run(args: argparse.Namespace) -> int:
    from etrobo_dsl.diagnostics import has_errors
    from etrobo_dsl.lang import format_source, load_file, syntax_of

    status = 0
    changed: list[str] = []
    files = expand_paths(args.files)
    for path in files:
        if syntax_of(path) != "etr":
            raise UsageError(f"{path}: fmt formats .etr files",
                             hint="use 'etrobo-dsl convert FILE --to etr' for a YAML strategy")
        result = load_file(path)  # UsageError (exit 2) when unreadable
        if not result.source and has_errors(list(result.diagnostics)):
            # nothing was read as text (not UTF-8, too large): report why, not the
            # parse of the empty text load_file leaves behind
            print_findings(path, result.source, result.diagnostics)
            status = 1
            continue
        try:
            formatted = format_source(result.source, result.path)
        except StrategyError as exc:
            print_findings(path, result.source, exc.diagnostics)
            status = 1
            continue
        if args.check:
            if formatted != result.source:
                changed.append(path)
        elif args.write:
            if formatted != result.source:
                write_atomic(path, formatted, "formatted file")
                print(f"reformatted {path}")
        else:
            sys.stdout.write(formatted)
    if args.check:
        for path in changed:
            print(f"would reformat {path}")
        if changed:
            status = 1
        elif status == 0:
            print(f"{len(files)} file{'s' if len(files) != 1 else ''} already formatted")
    return status
