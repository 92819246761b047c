"""Benchmark: the full closed loop (engine + mechanisms + simulator) on the whole R and L
courses, beside the simulator alone and the bare pymunk floor, in one run.

    python benchmarks/bench_closed_loop.py [STRATEGY ...] [--repeat 3] [--profile]

For each seed strategy (default: R and L, each on its course, seed 0; see
``loop_common.py``): the closed loop (``Program.run`` on a fresh simulator), the
simulator alone replaying the same commands (the same trajectory and sensing, no
interpreter), the bare pymunk step of the same scene (the floor), and the engine alone
on a device, front end and actions that do nothing. Prints µs per tick (CPU time of this
process, best of ``--repeat``), × real time, the ratios, and the targets (issue 17):
closed loop ≤ 8 µs per tick (≥ 500× real time at 4 ms) and ≤ 1.5× the simulator alone.
``--profile`` runs each closed loop once more under pyinstrument (``[bench]`` extra) and
prints where the time goes. Set-up (load, bind, the course raster) is paid once per
run, not per tick: ``bench_sim_startup.py`` measures it.
"""

from __future__ import annotations

import argparse
import sys
from typing import Any

from loop_common import CLOCK, STRATEGIES, Run, best, machine, verdict

TARGET_US, TARGET_X, TARGET_RATIO = 8.0, 500.0, 1.5


def engine_alone(s: Any, robot: Any, ticks: int) -> float:
    """µs per tick of the engine by itself: the strategy's plan on a device, front end
    and actions that do nothing (the detectors are the real ones). The robot never
    moves, so this measures the first plan item's per-tick path (its detectors and
    end condition, the loop), which is the shape of every item."""
    from etrobo_dsl.devices.port import Reading
    from etrobo_dsl.mechanisms.base import Action
    from etrobo_dsl.runtime import bind, default_implementations

    class Still:
        period_s = robot.period_s

        def __init__(self) -> None:
            self.r = Reading(0.0, 560.0, 0.0, 0.0, 0.0, 255.0, 0.0, 9.0, False)

        def read(self) -> Reading:
            return self.r

        def write(self, left: float, right: float, steer: float) -> None:
            pass

        def sync(self) -> bool:
            self.r.t_s += self.period_s
            return True

        def stop_all(self) -> None:
            pass

        def calibration_sample(self, surface: str) -> float:
            return 560.0

    class Front:
        def __init__(self, *args: Any) -> None:
            pass

        def update(self, reading: Reading, tick: Any) -> None:
            tick.t_s = reading.t_s

        def output(self, tick: Any) -> tuple[float, float, float]:
            return tick.left_pct, tick.right_pct, tick.steer_deg_cmd

    class Idle(Action):
        def __init__(self, args: Any, robot: Any) -> None:
            pass

        def step(self, tick: Any) -> None:
            pass

    impls = default_implementations()
    impls.actions = {name: Idle for name in impls.actions}
    prog = bind(s, robot=robot, check=False, implementations=impls)
    t0 = CLOCK()
    result = prog.run(Still(), time_limit_s=ticks * robot.period_s, frontend=Front)
    return 1e6 * (CLOCK() - t0) / max(1, result.ticks)


def profile(run: Run) -> None:
    try:
        from pyinstrument import Profiler
    except ImportError:
        print("  --profile needs pyinstrument: pip install -e '.[bench]'")
        return
    profiler = Profiler(interval=0.001)
    sim, prog = run.simulator(), run.program()
    profiler.start()
    prog.run(sim, time_limit_s=run.limit_s)
    profiler.stop()
    print("  (pyinstrument samples wall time: on a loaded machine its shares are noisy; "
          "loop_parts.py splits a tick in CPU time)")
    print(profiler.output_text(unicode=True, color=False, show_all=False))


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("strategies", nargs="*", default=STRATEGIES)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--profile", action="store_true")
    args = ap.parse_args(argv)
    print(f"bench_closed_loop: whole courses, best of {args.repeat}; {machine()}")
    ok = True
    for strategy in args.strategies:
        run = Run(strategy)
        n, sim_s = run.ticks, run.sim_s
        floor = best(run.pymunk_floor, args.repeat)
        loop = best(run.closed_loop, args.repeat)
        alone = best(run.sim_alone, args.repeat)
        engine_us = engine_alone(run.strategy, run.robot, n)
        print(f"{run.name} on {run.course}: {n} ticks, {sim_s:.2f} s simulated")
        for label, cpu in (("closed loop", loop), ("simulator alone", alone),
                           ("bare pymunk step (floor)", floor)):
            print(f"  {label:26s} {1e6 * cpu / n:7.2f} us/tick {sim_s / cpu:7.0f}x real time "
                  f"{cpu / floor:6.2f}x floor")
        print(f"  {'interpreter (difference)':26s} {1e6 * (loop - alone) / n:7.2f} us/tick "
              "(engine + mechanisms + front end)")
        print(f"  {'engine alone':26s} {engine_us:7.2f} us/tick (no-op device, front end and "
              "actions: the runtime's own share)")
        us, x, ratio = 1e6 * loop / n, sim_s / loop, loop / alone
        ok = ok and us <= TARGET_US and ratio <= TARGET_RATIO
        print(f"  ratio closed loop / simulator alone: {ratio:.2f}")
        print(f"  target closed loop <= {TARGET_US:g} us/tick (>= {TARGET_X:g}x real time): "
              f"{verdict(us <= TARGET_US)}; <= {TARGET_RATIO:g}x the simulator alone: "
              f"{verdict(ratio <= TARGET_RATIO)}")
        if args.profile:
            profile(run)
    print(f"all targets: {verdict(ok)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
