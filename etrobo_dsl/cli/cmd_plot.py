"""``etrobo-dsl plot TRACE -o run.png``: draw a run from its trace file (headless)."""

from __future__ import annotations

import argparse

HELP = "draw a run from its trace file"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("trace", help="trace file (.npz) written by 'etrobo-dsl sim --trace'")
    parser.add_argument("-o", "--output", default=None, help="image file to write (default: TRACE.png)")
    parser.add_argument("--course", default=None,
                        help="course name or file to draw under the path (default: the trace's course)")
    parser.add_argument("--title", default="", help="title of the picture")
    parser.add_argument("--dpi", type=int, default=110, help="resolution (default 110)")


def run(args: argparse.Namespace) -> int:
    from pathlib import Path

    from etrobo_dsl.sim.course import load_course
    from etrobo_dsl.sim.plot import course_of, plot_run
    from etrobo_dsl.tracefile import load_trace

    trace = load_trace(args.trace)
    course = load_course(args.course) if args.course else course_of(trace)
    out = args.output or str(Path(args.trace).with_suffix(".png"))
    path = plot_run(trace, course, out, title=args.title, dpi=args.dpi)
    print(f"wrote {path}")
    return 0
