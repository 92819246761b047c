"""``etrobo-dsl lint PATH...``: every problem of the strategies at once.

Exit 0 when no finding is at error level, 1 when one is, 2 for usage errors or
unreadable files. ``--fix`` first applies the findings' "did you mean" fixes to the
files (atomically; comments and layout kept), then reports what is left; ``--diff``
prints those edits as a unified diff instead, writes nothing, and exits 1 when there
are any.
"""

from __future__ import annotations

import argparse
import os
import re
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
    parser.add_argument("--course", metavar="COURSE",
                        help="check against this course (a shipped name or a course file) "
                        "instead of each strategy's `course`")
    parser.add_argument("--robot", metavar="ROBOT",
                        help="check against this robot profile (a shipped name or a profile "
                        "file) instead of each strategy's `robot`")
    parser.add_argument("--fix", action="store_true",
                        help="apply the machine-applicable fixes (did-you-mean replacements) "
                        "in place, then report what is left")
    parser.add_argument("--diff", action="store_true",
                        help="show the edits --fix would make as a unified diff; write "
                        "nothing (exit 1 if there are any)")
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
    if args.fix or args.diff:
        status = _fix(files, args, config)
        if args.diff:
            return status
    reports = lint_paths(files, overrides=args.overrides, config=config,
                         robot=args.robot, course=args.course)
    color = args.color == "always" or (args.color == "auto" and args.format == "text"
                                       and sys.stdout.isatty())
    sys.stdout.write(format_diagnostics(reports, args.format, color=color))
    return 1 if any(r.has_errors for r in reports) else 0


def _fix(files: list[str], args: argparse.Namespace, config: object) -> int:
    """Apply (``--fix``) or show (``--diff``) the fixes; 1 when ``--diff`` has edits."""
    from etrobo_dsl.lint.fix import fix_file, unified_diff, write_fixes

    fixed = changed = 0
    for path in files:
        result = fix_file(path, overrides=args.overrides, config=config,  # type: ignore[arg-type]
                          robot=getattr(args, "robot", None))
        if not result.changed:
            continue
        changed += 1
        fixed += result.fixed
        if args.diff:
            diff = unified_diff(result)
            sys.stdout.write(_visible(diff) if sys.stdout.isatty() else diff)
        else:
            write_fixes(result)
    if not args.diff:
        noun = "finding" if fixed == 1 else "findings"
        out = sys.stdout if args.format == "text" else sys.stderr  # json stays one document
        out.write(f"Fixed {fixed} {noun} in {changed} file{'' if changed == 1 else 's'}.\n"
                         if changed else "Nothing to fix.\n")
    return 1 if args.diff and changed else 0


_CONTROL = re.compile(r"[\x00-\x08\x0b-\x0c\x0e-\x1f\x7f-\x9f]")


def _visible(text: str) -> str:
    """Control characters of the user's text as ``\\xNN`` on a terminal (a pipe to
    `patch` gets the diff as it is)."""
    return _CONTROL.sub(lambda m: f"\\x{ord(m.group()):02x}", text)
