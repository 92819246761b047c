"""``etrobo-dsl plot TRACE -o run.png``: draw a run from its trace file (headless)."""

from __future__ import annotations

import argparse


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("trace", metavar="TRACE", help="trace file (.npz) written by 'etrobo-dsl sim --trace'")
    parser.add_argument("-o", "--output", default=None, metavar="FILE.png",
                        help="image file to write, .png/.svg/.pdf (default: TRACE.png)")
    parser.add_argument("--course", default=None, metavar="COURSE",
                        help="course name or file to draw under the path (default: the trace's course)")
    parser.add_argument("--title", default="", metavar="TEXT", help="title of the picture")
    parser.add_argument("--dpi", type=int, default=110, metavar="N", help="resolution in dots per inch (default 110)")


def run(args: argparse.Namespace) -> int:
    from pathlib import Path

    from etrobo_dsl.fileio import refuse_same_file
    from etrobo_dsl.sim.course import load_course
    from etrobo_dsl.sim.plot import check_image_path, course_of, plot_run
    from etrobo_dsl.tracefile import load_trace

    out = args.output or str(Path(args.trace).with_suffix(".png"))
    check_image_path(out, args.dpi)  # before reading anything: a bad -o costs nothing
    refuse_same_file(out, args.trace)
    trace = load_trace(args.trace)
    course = load_course(args.course) if args.course else course_of(trace)
    path = plot_run(trace, course, out, title=args.title, dpi=args.dpi)
    if out != "-":  # with `-o -` standard output is the picture itself
        print(f"wrote {path}")
    return 0
