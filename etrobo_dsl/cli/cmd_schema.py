"""``etrobo-dsl schema``: print the JSON Schema of the YAML syntax."""

from __future__ import annotations

import argparse
import json
import sys


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("-o", "--output", metavar="FILE", help="write to FILE instead of stdout")


def run(args: argparse.Namespace) -> int:
    from etrobo_dsl.export.schema import json_schema
    from etrobo_dsl.fileio import write_text_atomic

    text = json.dumps(json_schema(), indent=2, ensure_ascii=False) + "\n"
    if args.output:  # atomic: an unwritable path is exit 2, never a half-written schema
        write_text_atomic(args.output, text, "schema")
        return 0
    sys.stdout.write(text)
    return 0
