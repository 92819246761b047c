"""``etrobo-dsl fmt FILE... [--check | --write]``: the canonical text form of .etr files.

Without a flag the canonical text is printed. ``--check`` lists the files that would
change and exits 1 if there are any; ``--write`` rewrites them in place (through a
temporary file and ``os.replace``, so a file is never left half-written). Comments
are kept. A file with errors is not formatted: its findings are printed, exit 1.
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile

from etrobo_dsl.errors import StrategyError, UsageError

HELP = "print or rewrite the canonical text form"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("files", nargs="+", metavar="FILE", help=".etr strategy files")
    mode = parser.add_mutually_exclusive_group()
    mode.add_argument("--check", action="store_true",
                      help="change nothing; list the files that are not formatted (exit 1 if any)")
    mode.add_argument("--write", action="store_true", help="rewrite the files in place")


def print_findings(path: str, source: str, diagnostics: tuple) -> None:  # type: ignore[type-arg]
    """Findings as ``path:line:col: CODE message`` with the source line and a caret."""
    from etrobo_dsl.lint import LintReport
    from etrobo_dsl.lint.output import format_text

    sys.stderr.write(format_text([LintReport(path, source, tuple(diagnostics))]))


def write_atomic(path: str, text: str) -> None:
    """Replace ``path`` by ``text`` in one step: a crash leaves the old or the new file."""
    directory = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix=".etrobo-fmt-", suffix=".tmp", dir=directory)
    try:
        with os.fdopen(fd, "w", encoding="utf-8", newline="\n") as fh:
            fh.write(text)
        try:
            os.chmod(tmp, os.stat(path).st_mode & 0o7777)
        except OSError:
            pass
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise


def run(args: argparse.Namespace) -> int:
    from etrobo_dsl.lang import format_source, load_file, syntax_of

    status = 0
    changed: list[str] = []
    for path in args.files:
        if syntax_of(path) != "etr":
            raise UsageError(f"{path}: fmt formats .etr files",
                             hint="use 'etrobo-dsl convert FILE --to etr' for a YAML strategy")
        result = load_file(path)  # UsageError (exit 2) when unreadable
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
                write_atomic(path, formatted)
                print(f"reformatted {path}")
        else:
            sys.stdout.write(formatted)
    if args.check:
        for path in changed:
            print(f"would reformat {path}")
        if changed:
            status = 1
        elif status == 0:
            print(f"{len(args.files)} file{'s' if len(args.files) != 1 else ''} already formatted")
    return status
