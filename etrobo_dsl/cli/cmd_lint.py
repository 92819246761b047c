"""``etrobo-dsl lint PATH...``: every problem of the strategies at once.

Exit 0 when no finding is at error level, 1 when one is, 2 for usage errors or
unreadable files.
"""

from __future__ import annotations

import argparse
import os
import sys


def _codes(values: list[str] | None) -> list[str]:
    return [c.strip() for v in values or () for c in v.split(",") if c.strip()]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("paths", nargs="+", metavar="PATH",
                        help="strategy files (.etr, .yaml) or directories to search")
    parser.add_argument("--format", choices=("text", "json", "github", "sarif"), default="text",
                        help="output format (default: text)")
    parser.add_argument("--select", action="append", metavar="CODES",
                        help="only these codes, prefixes (E2) or rule names; comma-separated")
    parser.add_argument("--ignore", action="append", metavar="CODES",
                        help="skip these codes, prefixes or rule names; comma-separated")
    parser.add_argument("--set", action="append", dest="overrides", default=[],
                        metavar="NAME=VALUE", help="override a param (validated like its default)")
    parser.add_argument("--requirements", metavar="FILE",
                        help="requirements file to check `req` ids against")
    parser.add_argument("--color", choices=("auto", "always", "never"), default="auto",
                        help="colour the text output (auto: only on a terminal)")


def run(args: argparse.Namespace) -> int:
    from etrobo_dsl.errors import UsageError
    from etrobo_dsl.fileio import check_input, input_problem
    from etrobo_dsl.lint import discover, format_diagnostics, lint_paths, load_config
    from etrobo_dsl.lint.config import pattern_is_known
    from etrobo_dsl.lint.engine import all_rules
    from etrobo_dsl.lint.util import suggest

    for path in args.paths:
        problem = input_problem(path)
        if problem == "no such file":
            raise UsageError(f"{path}: no such file or directory")
        if problem is not None and problem != "it is a directory":
            raise UsageError(f"{path}: {problem}", hint="give strategy files or directories")
    files = discover(args.paths)
    if not files:
        raise UsageError("no strategy files (.etr, .yaml, .yml) found in "
                         + ", ".join(args.paths))
    for path in files:  # a FIFO named x.etr in a linted folder is refused, not read
        check_input(path, hint="lint reads regular files only")
        try:
            with open(path, "rb"):
                pass
        except OSError as exc:
            raise UsageError(f"{path}: cannot read: {exc.strerror}") from None
    known = [(r.code, r.name) for r in all_rules()]
    select, ignore = _codes(args.select), _codes(args.ignore)
    for pat in select + ignore:
        if not pattern_is_known(pat, known):
            best = suggest(pat, [n for c, n in known] + [c for c, n in known])
            raise UsageError(f"'{pat}' matches no rule code or name",
                             hint=f"did you mean '{best}'?" if best else
                             "see `etrobo-dsl rule --list`")
    if args.requirements:
        problem = input_problem(args.requirements, missing="no such requirements file")
        if problem is not None:
            raise UsageError(f"{args.requirements}: {problem}")
    config = load_config(os.path.dirname(os.path.abspath(files[0])))
    config = config.merged(select=select, ignore=ignore, requirements=args.requirements)
    reports = lint_paths(files, overrides=args.overrides, config=config)
    color = args.color == "always" or (args.color == "auto" and args.format == "text"
                                       and sys.stdout.isatty())
    sys.stdout.write(format_diagnostics(reports, args.format, color=color))
    return 1 if any(r.has_errors for r in reports) else 0
