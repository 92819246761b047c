"""``etrobo-dsl sim-server``: stand in for the official simulator on loopback.

An etrobo-python program (``etrobo-dsl run --device etrobo-python --backend
simulator``, or a team's own handler) then runs against our simulated course.
"""

from __future__ import annotations

import argparse
import signal
import sys
from typing import Any

from etrobo_dsl.errors import UsageError


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--course", metavar="COURSE", default="oval",
                        help="course to simulate (default oval)")
    parser.add_argument("--robot", metavar="ROBOT", default="hackev",
                        help="robot profile with a devices.simulator port map (default hackev)")
    parser.add_argument("--side", choices=("left", "right"), default="left",
                        help="course side: left listens on 54001, right on 54003 (default left)")
    parser.add_argument("--host", default="127.0.0.1", metavar="HOST",
                        help="address to listen on (default 127.0.0.1)")
    parser.add_argument("--seed", type=int, default=0, metavar="N", help="randomization seed (default 0)")
    parser.add_argument("--realtime", action="store_true",
                        help="pace the world to the wall clock, as the official simulator does "
                             "(default: lockstep, one period per controller answer)")
    parser.add_argument("--http-port", type=int, default=54000, metavar="PORT",
                        help="HTTP control endpoint (default 54000; 0: none)")
    parser.add_argument("--once", action="store_true",
                        help="exit when the controller has been silent for --idle seconds")
    parser.add_argument("--idle", type=float, default=2.0, metavar="S",
                        help="with --once: seconds of silence that end the server (default 2)")
    parser.add_argument("--start", metavar="WHERE",
                        help="start pose: s=14250mm (on the line at that course distance) or "
                             "X,Y,HEADING (as sim --start); also settable over HTTP before a run")
    parser.add_argument("--trace", metavar="FILE", help="write the world's trace (.npz) at exit")


def run(args: argparse.Namespace) -> int:
    from etrobo_dsl.robot import load_robot
    from etrobo_dsl.simserver.server import SimServer, http_server

    if args.seed < 0:
        raise UsageError(f"--seed must be 0 or more, got {args.seed}")
    if args.trace:
        from etrobo_dsl.fileio import check_output_path

        check_output_path(args.trace, "trace")
    server = SimServer(args.course, load_robot(args.robot), side=args.side, host=args.host,
                       seed=args.seed, realtime=args.realtime,
                       idle_exit_s=args.idle if args.once else None, trace=bool(args.trace),
                       start=args.start)
    httpd = None
    if args.http_port:
        try:
            httpd = http_server([server], args.host, args.http_port)
        except OSError as exc:
            raise UsageError(f"cannot serve HTTP on {args.host}:{args.http_port} ({exc.strerror})",
                             hint="use --http-port 0 for none, or another port") from None

    def stop(_signum: int, _frame: Any) -> None:
        server.stop()

    old = {s: signal.signal(s, stop) for s in (signal.SIGINT, signal.SIGTERM)}
    print(f"sim-server: {args.course} with {args.robot} on {args.host}:"
          f"{'54001' if args.side == 'left' else '54003'} ({'real time' if args.realtime else 'lockstep'})",
          flush=True)
    try:
        stats = server.serve()
    finally:
        for s, h in old.items():
            signal.signal(s, h)
        if httpd is not None:
            httpd.shutdown()
    score = server.sim.score()
    sim_s = server.sim.t
    ratio = sim_s / stats.wall_s if stats.wall_s > 0 else 0.0
    print(f"sim-server: {stats.ticks} periods, {sim_s:.2f} s simulated in {stats.wall_s:.2f} s wall "
          f"({ratio:.1f}x real time); {stats.packets_in} datagrams in, {stats.packets_out} out, "
          f"{stats.bad_packets} refused, {stats.late} late; "
          f"{'goal reached' if score.get('completed') else 'goal not reached'}")
    if args.trace and server.sim.trace is not None:
        print(f"trace: {server.sim.trace.save(args.trace)}")
    return 0
