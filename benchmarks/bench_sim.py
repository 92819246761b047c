"""Simulator speed on the R-course scene: the bare pymunk step and the full simulator step.

Run: ``python benchmarks/bench_sim.py [--seconds 60]``. Prints µs per step and × real
time at the robot's control period. The full step is one port cycle (read → write →
sync: motors, steering, sensors, train, boards, scoring). To time the simulator alone,
a first pass line-traces the R course from the start to the goal gate with a tiny
proportional tracer and keeps its commands; the timed passes replay those commands
(same seed, so the same path) with tracing off and on.
"""

from __future__ import annotations

import argparse
import time

from etrobo_dsl.sim import Simulator


def bench_pymunk(sim: Simulator, n: int) -> float:
    space_step = sim.world.step
    dt = sim.period_s
    t0 = time.perf_counter()
    for _ in range(n):
        space_step(dt)
    return (time.perf_counter() - t0) / n


def drive_to_goal(limit_s: float = 60.0) -> list[tuple[float, float, float]]:
    """Commands of a simple left-edge trace at 60 % from the start to the goal gate."""
    sim = Simulator("R", seed=0)
    black = sim.calibration_sample("black")
    white = sim.calibration_sample("white")
    cmds = []
    for _ in range(int(limit_s / sim.period_s)):
        n = (sim.read().light_raw - black) / (white - black)
        steer = max(-50.0, min(50.0, 120.0 * (n - 0.5)))
        cmds.append((60.0, 60.0, steer))
        sim.write(60.0, 60.0, steer)
        if not sim.sync() or sim.scorer.goal_t is not None:
            break
    return cmds


def bench_full(cmds: list[tuple[float, float, float]], record: bool) -> tuple[float, int, dict]:
    sim = Simulator("R", seed=0)
    sim.calibration_sample("black")
    sim.calibration_sample("white")
    if record:
        sim.record()
    read, write, sync = sim.read, sim.write, sim.sync
    t0 = time.perf_counter()
    for left, right, steer in cmds:
        read()
        write(left, right, steer)
        sync()
    return (time.perf_counter() - t0) / len(cmds), len(cmds), sim.score()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--seconds", type=float, default=15.0, help="simulated seconds per figure")
    parser.add_argument("--repeat", type=int, default=5,
                        help="best of N repetitions (the machine is shared; default 5)")
    args = parser.parse_args()
    sim = Simulator("R", seed=0)
    period = sim.period_s
    n = int(args.seconds / period)
    t_init = time.perf_counter()
    Simulator("R", seed=1)
    t_init = time.perf_counter() - t_init
    reps = max(1, args.repeat)
    rows = [("bare pymunk step (R scene)", min(bench_pymunk(sim, n) for _ in range(reps)), n)]
    cmds = drive_to_goal()
    for record in (False, True):
        runs = [bench_full(cmds, record) for _ in range(reps)]
        per = min(r[0] for r in runs)
        steps, score = runs[0][1], runs[0][2]
        rows.append((f"full simulator step{' + trace' if record else ''}", per, steps))
    gates = {g["name"]: g["t_s"] for g in score["gates"]}
    print(f"replayed run: {len(cmds) * period:.1f} s simulated, gates {gates}, failure {score['failure']}")
    print(f"control period {period * 1000:.1f} ms; simulator construction {t_init * 1000:.0f} ms "
          f"(raster cached per course); best of {reps}")
    for name, per, steps in rows:
        print(f"{name:34s} {per * 1e6:8.2f} us/step  {period / per:8.0f} x real time  ({steps} steps)")


if __name__ == "__main__":
    main()
