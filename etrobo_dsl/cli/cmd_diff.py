"""``etrobo-dsl diff A B``: where two runs part.

A and B are trace files, or strategy files run on the simulator with the same seed
(``--seed``, ``--randomize``, ``--course``). Prints where the runs first stand apart
(in time and in space: time, course distance, plan item and state), the first event
that differs, and the plan items' and states' durations side by side.
"""

from __future__ import annotations

import argparse
import json
import tempfile
from pathlib import Path
from typing import Any

STRATEGY_SUFFIXES = (".etr", ".yaml", ".yml")
EPILOG = ("Exit codes: 0 the runs do not part (same path within --threshold, the same events); "
          "1 they differ; 2 usage error (a file cannot be read, a bad option); with strategies, "
          "1 also when one has lint errors.")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("a", metavar="A", help="first trace (.npz) or strategy (.etr/.yaml)")
    parser.add_argument("b", metavar="B", help="second trace or strategy")
    parser.add_argument("--format", "-f", choices=("text", "json"), default="text", help="output format")
    parser.add_argument("--threshold", type=float, default=30.0, metavar="MM",
                        help="how far apart (mm) the runs are when they part (default 30)")
    parser.add_argument("--seed", type=int, default=0, metavar="N",
                        help="strategies: the seed both run with (default 0)")
    parser.add_argument("--randomize", default="none", metavar="KEYS",
                        help="strategies: disturbances to randomize, as for 'trials' (default none)")
    parser.add_argument("--course", metavar="COURSE", help="strategies: the course (default: each one's)")
    parser.add_argument("--replay", metavar="FILE.html", help="also write the replay page of the two runs")
    parser.epilog = EPILOG


def _trace_of(path: str, args: argparse.Namespace, scratch: str, tag: str) -> Any:
    from etrobo_dsl.tracefile import load_trace

    if Path(path).suffix.lower() not in STRATEGY_SUFFIXES:
        return load_trace(path)
    from etrobo_dsl.cli.cmd_trials import parse_randomize
    from etrobo_dsl.simulate import simulate

    from etrobo_dsl.cli.cmd_sim import print_refusal
    from etrobo_dsl.errors import StrategyError

    out = str(Path(scratch) / f"{tag}.npz")
    try:
        simulate(path, course=args.course, seed=args.seed, randomize=parse_randomize(args.randomize),
                 trace_path=out)
    except StrategyError as err:
        print_refusal(path, err)  # the findings, as lint prints them
        raise
    return load_trace(out)


def run(args: argparse.Namespace) -> int:
    from etrobo_dsl.cli.cmd_replay import run_names
    from etrobo_dsl.errors import UsageError
    from etrobo_dsl.replay import build_replay, diff_traces, format_diff, write_replay
    from etrobo_dsl.replay.diff import differs, terminal_safe
    from etrobo_dsl.sim.plot import course_of

    if args.threshold <= 0:
        raise UsageError(f"--threshold must be a positive distance in mm, got {args.threshold:g}")
    if args.replay:
        from etrobo_dsl.fileio import check_output_path

        check_output_path(args.replay, "replay")
    names = run_names([args.a, args.b])
    with tempfile.TemporaryDirectory(prefix="etrobo-dsl-diff-") as scratch:
        a = _trace_of(args.a, args, scratch, "a")
        b = _trace_of(args.b, args, scratch, "b")
    result = diff_traces(a, b, names=(names[0], names[1]), course=course_of(a), threshold_mm=args.threshold)
    if args.format == "json":
        print(json.dumps(result, indent=2))
    else:
        print(terminal_safe(format_diff(result)))
    if args.replay:
        write_replay(build_replay([(names[0], a), (names[1], b)], diff=result), args.replay)
        if args.format == "text":
            print(f"wrote {args.replay}")
    return 1 if differs(result) else 0
