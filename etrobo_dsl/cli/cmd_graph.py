"""``etrobo-dsl graph FILE``: draw a strategy's state machines (mermaid or dot)."""

from __future__ import annotations

import argparse
import sys


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("file", metavar="FILE", help="strategy file (.etr or .yaml)")
    parser.add_argument("--machine", metavar="NAME", help="draw only this machine")
    parser.add_argument("--format", choices=("mermaid", "dot"), default="mermaid",
                        help="diagram language (default: mermaid)")


def run(args: argparse.Namespace) -> int:
    from etrobo_dsl.export.graph import to_dot, to_mermaid
    from etrobo_dsl.lang import load_file
    from etrobo_dsl.lint import LintReport, format_diagnostics

    result = load_file(args.file)
    if result.strategy is None:
        errors = tuple(d for d in result.diagnostics if d.is_error)
        sys.stderr.write(format_diagnostics([LintReport(args.file, result.source, errors)]))
        return 1
    draw = to_dot if args.format == "dot" else to_mermaid
    sys.stdout.write(draw(result.strategy, args.machine))
    return 0
