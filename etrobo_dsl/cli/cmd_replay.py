"""``etrobo-dsl replay TRACE... -o run.html``: watch runs in a browser, offline.

One self-contained HTML file: the course to scale, the robot moving along its path,
a timeline of plan items, states and events, and the sensor and actuator channels,
all in step with a time slider. Several traces are overlaid (failures highlighted);
two traces also show where they part (``etrobo-dsl diff``).
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from etrobo_dsl.errors import UsageError

EPILOG = ("Exit codes: 0 the page was written; 2 a trace cannot be read, the output cannot be "
          "written or the traces do not fit --max-size. Keys in the page: space play, arrows "
          "step a tick (shift: a second), [ ] events, j k runs, f next failed run, ? help.")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("traces", nargs="+", metavar="TRACE",
                        help="trace files (.npz) from 'sim --trace' or 'trials --traces DIR'")
    parser.add_argument("-o", "--output", required=True, metavar="FILE.html", help="the page to write")
    parser.add_argument("--title", default="", metavar="TEXT", help="title of the page")
    parser.add_argument("--max-size", type=float, default=None, metavar="MB",
                        help="largest page in megabytes (default 1.9 for one trace, up to 9.5 for "
                             "many); samples are decimated to fit, events never are")
    parser.add_argument("--threshold", type=float, default=30.0, metavar="MM",
                        help="with two traces: how far apart the runs are when they part (default 30)")
    parser.epilog = EPILOG


def run_names(paths: list[str]) -> list[str]:
    """File stems, or the whole paths when two stems are the same."""
    stems = [Path(p).stem for p in paths]
    return stems if len(set(stems)) == len(stems) else [str(p) for p in paths]


def load_runs(paths: list[str]) -> list[tuple[str, Any]]:
    from etrobo_dsl.tracefile import load_trace

    return list(zip(run_names(paths), (load_trace(p) for p in paths)))


def run(args: argparse.Namespace) -> int:
    from etrobo_dsl.fileio import check_output_path
    from etrobo_dsl.replay import build_replay, diff_traces, write_replay
    from etrobo_dsl.replay.diff import terminal_safe
    from etrobo_dsl.replay.page import MAX_TRACES
    from etrobo_dsl.sim.plot import course_of

    out = check_output_path(args.output, "replay")  # before reading: a bad -o costs nothing
    if out.suffix.lower() not in (".html", ".htm"):
        raise UsageError(f"{out}: the replay is an HTML page", hint="end the file name in .html")
    if args.max_size is not None and args.max_size <= 0:
        raise UsageError(f"--max-size must be a positive number of megabytes, got {args.max_size:g}")
    if len(args.traces) > MAX_TRACES:  # before reading them: each one is held in memory
        raise UsageError(f"{len(args.traces)} traces: one page shows at most {MAX_TRACES}",
                         hint="replay the failed trials and a few good ones (the trials summary lists them)")
    runs = load_runs(args.traces)
    diff = None
    if len(runs) == 2:
        (na, a), (nb, b) = runs
        diff = diff_traces(a, b, names=(na, nb), course=course_of(a), threshold_mm=args.threshold)
    limit = None if args.max_size is None else int(args.max_size * 1_000_000)
    data = build_replay(runs, title=args.title, diff=diff, limit_bytes=limit)
    path = write_replay(data, out)
    failed = sum(1 for r in data["runs"] if r["status"]["failed"])
    stride = max(r["stride"] for r in data["runs"])
    every = f", samples every {stride} ticks" if stride > 1 else ""
    print(f"wrote {terminal_safe(str(path))} ({path.stat().st_size / 1e6:.2f} MB, {len(runs)} run{'s' if len(runs) > 1 else ''}, "
          f"{failed} failed{every})")
    return 0
