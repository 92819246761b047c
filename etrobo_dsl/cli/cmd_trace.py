"""``etrobo-dsl trace STRATEGY... --requirements FILE``: the traceability matrix.

Loads the strategies (either syntax) and the requirements file, and prints every
requirement spec against the strategy elements that carry its id, the mechanisms they
use and the class that implements each. Exit 0 when every spec is covered and no
element names an unknown id, 1 otherwise (with ``--strict``), 2 on unreadable input.
"""

from __future__ import annotations

import argparse
import sys
from typing import Any

from etrobo_dsl.errors import UsageError


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("strategies", nargs="+", metavar="STRATEGY",
                        help="strategy files (.etr or .yaml)")
    parser.add_argument("--requirements", "-r", required=True, metavar="FILE",
                        help="requirements file (USDM tree, e.g. strategies/requirements.yaml)")
    parser.add_argument("--format", "-f", choices=("markdown", "csv", "html"),
                        default="markdown", help="output format (default: markdown)")
    parser.add_argument("--output", "-o", metavar="FILE", help="write to FILE instead of stdout")
    parser.add_argument("--strict", action="store_true",
                        help="exit 1 if a spec is not covered or an id is unknown")


def _load_requirements(path: str) -> Any:
    from etrobo_dsl.requirements import load_requirements

    return load_requirements(path)


def _load_strategy(path: str) -> Any:
    from etrobo_dsl.diagnostics import has_errors
    from etrobo_dsl.lang import load_file

    result = load_file(path)  # UsageError naming a missing file, a FIFO, a directory...
    diags = tuple(getattr(result, "diagnostics", ()) or ())
    if result.strategy is None or has_errors(list(diags)):
        first = next((d for d in diags if d.is_error), None)
        # a finding's span already starts with the file name: do not print it twice
        what = f"{first.span or path}: {first.message}" if first is not None else f"{path}: cannot be loaded"
        raise UsageError(what, hint=f"run 'etrobo-dsl lint {path}' for every problem")
    return result.strategy


def run(args: argparse.Namespace) -> int:
    from etrobo_dsl.fileio import check_output_path, input_problem, refuse_same_file, write_text_atomic
    from etrobo_dsl.traceability import RENDERERS, build_matrix

    if args.output:  # a typo in -o is refused before the (slower) loading
        check_output_path(args.output, "matrix")
        refuse_same_file(args.output, args.requirements, *args.strategies)
    problem = input_problem(args.requirements, missing="no such requirements file")
    if problem is not None:
        raise UsageError(f"{args.requirements}: {problem}",
                         hint="see strategies/requirements.yaml for the format")
    requirements = _load_requirements(args.requirements)
    strategies = [_load_strategy(p) for p in args.strategies]
    matrix = build_matrix(strategies, requirements)
    text = RENDERERS[args.format](matrix)
    if args.output:
        write_text_atomic(args.output, text, "matrix")
    else:
        sys.stdout.write(text)
    for spec in matrix.uncovered:
        print(f"{args.requirements}: warning: {spec.id} is not covered by any strategy element",
              file=sys.stderr)
    for rid, els in sorted(matrix.unknown.items()):
        where = els[0].span or els[0].label
        print(f"{where}: error: unknown requirement id {rid}", file=sys.stderr)
    if args.strict and (matrix.uncovered or matrix.unknown):
        return 1
    return 0
