"""Benchmark: the full closed loop (engine + mechanisms + simulator) against the
simulator alone, in the same run.

    python benchmarks/bench_closed_loop.py [STRATEGY] [--course R] [--repeat 3] [--profile]

1. Binds the strategy (default ``strategies/r_course.etr`` on its course) and runs it
   on the simulator once with a recording device wrapper to capture the command of
   every tick (untimed).
2. Times the closed loop (``Program.run`` on a fresh simulator, no wrapper).
3. Times the simulator alone on a fresh simulator of the same seed, replaying the
   captured commands (``read → write → sync`` per tick: the same trajectory, the same
   sensing and physics work, no interpreter).

Prints µs per tick and × real time for both, and the ratio closed loop / simulator
alone (issue 4 target: ≥ 300× real time, ratio ≤ 2). Times are CPU seconds of this
process (``time.process_time``): the machine is shared, and wall time then measures
the neighbours as much as the loop; wall figures are printed beside them. Set-up (lint, bind, the course
raster) is timed apart: it is paid once per run, not per tick. ``--profile`` runs the
closed loop under pyinstrument and prints where the time goes.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
CLOCK = time.process_time


class Recording:
    """A device wrapper that keeps every command written (for the replay)."""

    def __init__(self, device: Any) -> None:
        self.device = device
        self.period_s = device.period_s
        self.commands: list[tuple[float, float, float]] = []

    def read(self) -> Any:
        return self.device.read()

    def write(self, left: float, right: float, steer: float) -> None:
        self.commands.append((left, right, steer))
        self.device.write(left, right, steer)

    def sync(self) -> bool:
        return self.device.sync()

    def stop_all(self) -> None:
        self.device.stop_all()

    def calibration_sample(self, surface: str) -> float:
        return self.device.calibration_sample(surface)

    def close(self) -> None:
        self.device.close()


def setup(strategy: str, course: str | None, seed: int) -> tuple[Any, Any, Any, str]:
    from etrobo_dsl.lang import load_file
    from etrobo_dsl.robot import load_robot

    loaded = load_file(strategy)
    if loaded.strategy is None:
        raise SystemExit(f"{strategy}: does not load")
    s = loaded.strategy
    course_name = course or s.course or "R"
    return s, load_robot(s.robot or "nxtrike"), seed, course_name


def program(s: Any, robot: Any) -> Any:
    from etrobo_dsl.runtime import bind

    return bind(s, robot=robot, check=False)


def simulator(course: str, robot: Any, seed: int) -> Any:
    from etrobo_dsl.sim import Simulator

    return Simulator(course=course, robot=robot, seed=seed)


def closed_loop(s: Any, robot: Any, course: str, seed: int) -> tuple[float, float, int]:
    """(wall s, simulated s, ticks) of one closed-loop run (set-up excluded)."""
    sim = simulator(course, robot, seed)
    prog = program(s, robot)
    limit = float(sim.course.time_limit_s)
    t0 = CLOCK()
    result = prog.run(sim, time_limit_s=limit)
    wall = CLOCK() - t0
    return wall, result.t_end_s, result.ticks


def sim_alone(commands: list[tuple[float, float, float]], course: str, robot: Any,
              seed: int) -> tuple[float, float, int]:
    """(wall s, simulated s, ticks) of the simulator replaying ``commands``."""
    sim = simulator(course, robot, seed)
    for surface in ("black", "white"):
        sim.calibration_sample(surface)  # the same noise draws as the closed loop
    read, write, sync = sim.read, sim.write, sim.sync
    n = 0
    t0 = CLOCK()
    read()
    for left, right, steer in commands:
        write(left, right, steer)
        n += 1
        if not sync():
            break
        read()
    wall = CLOCK() - t0
    return wall, sim.t, n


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


def bench_sim_figure() -> float | None:
    """The simulator engineer's full-step figure (µs), from ``benchmarks/bench_sim.py``."""
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    try:
        import bench_sim  # type: ignore[import-not-found]
    except ImportError:
        return None
    finally:
        sys.path.pop(0)
    per, _steps, _score = bench_sim.bench_full(bench_sim.drive_to_goal(), False)
    return float(per) * 1e6


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("strategy", nargs="?", default=str(ROOT / "strategies" / "r_course.etr"))
    ap.add_argument("--course", default=None)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--profile", action="store_true")
    ap.add_argument("--wall", action="store_true", help="time wall clock instead of CPU time")
    args = ap.parse_args(argv)
    global CLOCK
    if args.wall:
        CLOCK = time.perf_counter

    t0 = time.perf_counter()
    s, robot, seed, course = setup(args.strategy, args.course, args.seed)
    t_load = time.perf_counter() - t0
    t0 = time.perf_counter()
    sim = simulator(course, robot, seed)
    t_sim_init = time.perf_counter() - t0
    t0 = time.perf_counter()
    prog = program(s, robot)
    t_bind = time.perf_counter() - t0
    rec = Recording(sim)
    prog.run(rec, time_limit_s=float(sim.course.time_limit_s))
    commands = rec.commands

    best_loop = best_sim = float("inf")
    sim_s = ticks = 0.0
    for _ in range(args.repeat):
        wall, sim_s, ticks = closed_loop(s, robot, course, seed)
        best_loop = min(best_loop, wall)
        wall_sim, _t, _n = sim_alone(commands, course, robot, seed)
        best_sim = min(best_sim, wall_sim)

    us_loop = 1e6 * best_loop / ticks
    us_sim = 1e6 * best_sim / ticks
    print(f"strategy {Path(args.strategy).name} on course {course}, seed {seed}: "
          f"{ticks} ticks, {sim_s:.2f} s simulated (best of {args.repeat}, "
          f"{'wall' if args.wall else 'CPU'} time)")
    print(f"  set-up (once per run): load {t_load * 1e3:.0f} ms, simulator init "
          f"{t_sim_init * 1e3:.0f} ms, bind {t_bind * 1e3:.1f} ms")
    print(f"  closed loop   : {us_loop:7.2f} us/tick  {sim_s / best_loop:7.0f}x real time")
    print(f"  simulator only: {us_sim:7.2f} us/tick  {sim_s / best_sim:7.0f}x real time")
    print(f"  interpreter   : {us_loop - us_sim:7.2f} us/tick (engine + mechanisms + front end)")
    print(f"  engine alone  : {engine_alone(s, robot, int(ticks)):7.2f} us/tick (no-op device, "
          "front end and actions: the runtime's own share)")
    print(f"  ratio closed loop / simulator alone: {best_loop / best_sim:.2f}  (target <= 2)")
    print(f"  target >= 300x real time: {'met' if sim_s / best_loop >= 300 else 'NOT met'}")
    sim_bench = bench_sim_figure()
    if sim_bench is not None:
        print(f"  (bench_sim.py's own replay, wall time, same run: {sim_bench:.2f} us/step, "
              f"{prog.period_s / (sim_bench * 1e-6):.0f}x real time)")
    if args.profile:
        from pyinstrument import Profiler

        profiler = Profiler(interval=0.001)
        sim2, prog2 = simulator(course, robot, seed), program(s, robot)
        profiler.start()
        prog2.run(sim2, time_limit_s=float(sim2.course.time_limit_s))
        profiler.stop()
        print(profiler.output_text(unicode=True, color=False, show_all=False))
    return 0


if __name__ == "__main__":
    sys.exit(main())
