"""``etrobo-dsl score L_STRATEGY R_STRATEGY``: simulate both courses and print the
team result (L + R run time, bonus and result time; docs/facts.md scoring)."""

from __future__ import annotations

import argparse
import json


def add_arguments(parser: argparse.ArgumentParser) -> None:
    from etrobo_dsl.cli.cmd_sim import add_common

    parser.add_argument("strategies", nargs="+", metavar="STRATEGY",
                        help="the L-course and R-course strategy files (each runs on its `course`); "
                        "other combinations are summed and labelled as not a team result")
    add_common(parser)
    parser.add_argument("--detail", action="store_true", help="print each run's summary first")


def run(args: argparse.Namespace) -> int:
    from etrobo_dsl.cli.cmd_sim import COLOR, Refused, print_combined, print_run, simulate_all
    from etrobo_dsl.simulate import combine

    COLOR["mode"] = args.color
    try:
        runs = simulate_all(args, args.strategies, None)
    except Refused:
        return 1
    combined = combine(runs)
    if args.json:
        print(json.dumps({"runs": runs, "combined": combined}, indent=2, default=str))
        return 0
    if args.detail:
        for r in runs:
            print_run(r)
    print_combined(runs, combined)
    return 0
