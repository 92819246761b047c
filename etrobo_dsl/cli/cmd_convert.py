"""``etrobo-dsl convert FILE --to yaml|etr [-o OUT]``: the same strategy in the other syntax.

The output loads into the same IR as the input (a test checks every shipped
strategy). Comments are carried across to the same nodes (header comments at the top,
a comment above a statement/key above it, a trailing one, such as
``# etrobo: ignore[E401]``, on the line of the element it follows), so the converted
file lints the same. A file with errors is refused with its findings (exit 1).
"""

from __future__ import annotations

import argparse
import sys

from etrobo_dsl.errors import UsageError

HELP = "convert a strategy between YAML and .etr"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("file", metavar="FILE", help="a strategy (.etr, .yaml or .yml)")
    parser.add_argument("--to", required=True, choices=("yaml", "etr"), help="the syntax to write")
    parser.add_argument("-o", "--output", metavar="OUT", help="write here instead of to stdout")


def run(args: argparse.Namespace) -> int:
    from etrobo_dsl.cli.cmd_fmt import print_findings, write_atomic
    from etrobo_dsl.diagnostics import has_errors
    from etrobo_dsl.lang import convert_source, load_file

    result = load_file(args.file)
    if result.strategy is None or has_errors(result.diagnostics):
        print_findings(result.path, result.source, result.diagnostics)
        return 1
    text = convert_source(result.strategy, result.source, result.syntax, args.to,
                          args.output or f"<{args.to}>")
    if args.output:
        if args.output == args.file:
            raise UsageError("refusing to overwrite the input file", hint="choose another -o path")
        write_atomic(args.output, text)  # an unwritable path is a usage error (exit 2)
    else:
        sys.stdout.write(text)
    return 0
