"""Simulator speed on the whole R and L courses, beside the bare pymunk floor, in one run.

    python benchmarks/bench_sim.py [STRATEGY ...] [--repeat 3]

For each seed strategy (default: R and L) the commands of a whole closed-loop run are
captured, then replayed on a fresh simulator (see ``loop_common.py``): that is one port
cycle per tick (read → write → sync: motors, steering, sensors, train, boards, gates,
parking, sonar), with the trace recorder off and on. The floor is pymunk's own step of
the same scene, one per tick. Prints µs per tick (CPU time, best of ``--repeat``),
× real time, the ratio to the floor, and the targets (issue 17): simulator alone
≤ 5 µs per tick and ≤ 2× the floor, on every course.
"""

from __future__ import annotations

import argparse
import sys

from loop_common import STRATEGIES, Run, best, machine, verdict

TARGET_US, TARGET_RATIO = 5.0, 2.0


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("strategies", nargs="*", default=STRATEGIES)
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args(argv)
    print(f"bench_sim: whole courses, best of {args.repeat}; {machine()}")
    ok = True
    for strategy in args.strategies:
        run = Run(strategy)
        n = run.ticks
        floor = best(run.pymunk_floor, args.repeat)
        alone = best(run.sim_alone, args.repeat)
        traced = best(lambda: run.sim_alone(trace=True), args.repeat)
        print(f"{run.name} on {run.course}: {n} ticks, {run.sim_s:.2f} s simulated "
              f"(period {run.robot.period_s * 1000:g} ms)")
        for label, cpu in (("bare pymunk step (floor)", floor), ("simulator alone", alone),
                           ("simulator alone + trace", traced)):
            print(f"  {label:26s} {1e6 * cpu / n:7.2f} us/tick {run.sim_s / cpu:7.0f}x real time "
                  f"{cpu / floor:6.2f}x floor")
        us, ratio = 1e6 * alone / n, alone / floor
        ok = ok and us <= TARGET_US and ratio <= TARGET_RATIO
        print(f"  target simulator alone <= {TARGET_US:g} us/tick: {verdict(us <= TARGET_US)}; "
              f"<= {TARGET_RATIO:g}x floor: {verdict(ratio <= TARGET_RATIO)}")
    print(f"all targets: {verdict(ok)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
