"""``etrobo-dsl schema``: print the JSON Schema of the YAML syntax."""

from __future__ import annotations

import argparse
import json
import sys

HELP = "print the JSON Schema of the YAML syntax"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("-o", "--output", metavar="FILE", help="write to FILE instead of stdout")


def run(args: argparse.Namespace) -> int:
    from etrobo_dsl.errors import UsageError
    from etrobo_dsl.export.schema import json_schema

    text = json.dumps(json_schema(), indent=2, ensure_ascii=False) + "\n"
    if args.output:
        try:
            with open(args.output, "w", encoding="utf-8") as fh:
                fh.write(text)
        except OSError as exc:
            raise UsageError(f"{args.output}: cannot write: {exc.strerror}") from None
        return 0
    sys.stdout.write(text)
    return 0
