"""Benchmark: the mechanisms' share of a control period, without the simulator.

    python benchmarks/bench_mechanisms.py [--ticks 200000]

Times, on recorded-like synthetic readings (light sweeping across an edge, encoders
advancing, sonar clear), the per-period work the engine asks of the mechanism layer
in a line-trace section: ``FrontEnd.update`` (normalisation, odometry, battery),
``LineTrace.step`` with an Advanced PID, three detectors (``wheel_stall``,
``t_junction``, ``line_lost``) and ``FrontEnd.output``. Prints µs per period for each
part and in total, and the share of the 4 ms period it uses. CPU time
(``time.process_time``): the machine is shared.
"""

from __future__ import annotations

import argparse
import math
import time

from etrobo_dsl.devices.port import Reading
from etrobo_dsl.mechanisms.base import Tick
from etrobo_dsl.mechanisms.control.advanced_pid import AdvancedPID
from etrobo_dsl.mechanisms.detection.line import LineLost
from etrobo_dsl.mechanisms.detection.t_junction import TJunction
from etrobo_dsl.mechanisms.detection.wheel_stall import WheelStall
from etrobo_dsl.mechanisms.running.line_trace import LineTrace
from etrobo_dsl.mechanisms.sensing import FrontEnd, robot_constants
from etrobo_dsl.robot import load_robot


def readings(n: int) -> list[Reading]:
    out = []
    for i in range(n):
        t = i * 0.004
        raw = 566.5 + 24.5 * math.sin(t * 7.0)  # across the edge and back
        out.append(Reading(t, raw, i * 2.0, i * 2.0 + math.sin(t), 0.0, 255.0, 0.0, 8.4, False))
    return out


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--ticks", type=int, default=200_000)
    n = ap.parse_args().ticks
    robot = robot_constants(load_robot("nxtrike").data)
    reads = readings(n)
    parts: dict[str, float] = {}

    def timed(name: str, fn) -> None:  # type: ignore[no-untyped-def]
        t0 = time.process_time()
        fn()
        parts[name] = (time.process_time() - t0) / n * 1e6

    fe = FrontEnd(robot, 591.0, 542.0, 0.5)
    tick = Tick(robot=robot)
    timed("FrontEnd.update", lambda: [fe.update(r, tick) for r in reads])
    trace = LineTrace({"edge": "left", "profile": AdvancedPID(
        {"kp": 1.0, "kd": 0.1, "max": 80, "high": 80, "low": 32})}, robot)
    trace.start(tick)
    timed("LineTrace.step (advanced_pid)", lambda: [trace.step(tick) for _ in range(n)])
    dets = [WheelStall({"for": 0.2, "min_power": 10.0}), TJunction({"length": 15.0}),
            LineLost({"length": 40.0})]
    for d in dets:
        d.reset(tick)
    timed("3 detectors", lambda: [[d.update(tick) for d in dets] for _ in range(n)])
    timed("FrontEnd.output", lambda: [fe.output(tick) for _ in range(n)])
    # the same work interleaved, as the engine runs it
    fe2 = FrontEnd(robot, 591.0, 542.0, 0.5)
    t2 = Tick(robot=robot)
    trace.start(t2)

    def loop() -> None:
        for r in reads:
            fe2.update(r, t2)
            for d in dets:
                d.update(t2)
            trace.step(t2)
            fe2.output(t2)

    timed("interleaved total", loop)
    for name, us in parts.items():
        print(f"{name:32s} {us:7.2f} µs/period")
    total = parts["interleaved total"]
    print(f"{'share of the 4 ms period':32s} {total / 4000 * 100:7.3f} %")
    print(f"{'mechanisms alone':32s} {4000 / total:7.0f} x real time")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
