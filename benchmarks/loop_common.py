"""What ``bench_sim.py`` and ``bench_closed_loop.py`` share: the whole-course runs.

A strategy runs once in closed loop on its course with a device wrapper that keeps the
command of every tick (untimed). Replaying those commands on a fresh simulator of the
same seed gives the same trajectory, so "the simulator alone" does exactly the sensing
and physics work of the closed loop, without the interpreter. The floor is pymunk's own
step of the same scene, as many steps as the run has ticks. Times are CPU seconds of
this process (``time.process_time``): the machine is shared, and wall time measures the
neighbours as much as the loop.
"""

from __future__ import annotations

import os
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
STRATEGIES = [str(ROOT / "strategies" / "r_course.etr"), str(ROOT / "strategies" / "l_course.etr")]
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


class Run:
    """One strategy on its course: loaded once, its commands captured."""

    def __init__(self, strategy: str, course: str | None = None, seed: int = 0) -> None:
        from etrobo_dsl.lang import load_file
        from etrobo_dsl.robot import load_robot

        loaded = load_file(strategy)
        if loaded.strategy is None:
            raise SystemExit(f"{strategy}: does not load")
        self.name = Path(strategy).name
        self.strategy = loaded.strategy
        self.course = course or self.strategy.course or "R"
        self.robot = load_robot(self.strategy.robot or "nxtrike")
        self.seed = seed
        sim = self.simulator()
        self.limit_s = float(sim.course.time_limit_s)
        rec = Recording(sim)
        result = self.program().run(rec, time_limit_s=self.limit_s)
        self.commands = rec.commands
        self.ticks = result.ticks
        self.sim_s = result.t_end_s

    def simulator(self) -> Any:
        from etrobo_dsl.sim import Simulator

        return Simulator(course=self.course, robot=self.robot, seed=self.seed)

    def program(self) -> Any:
        from etrobo_dsl.runtime import bind

        return bind(self.strategy, robot=self.robot, check=False)

    def closed_loop(self) -> float:
        """CPU seconds of one closed-loop run (set-up excluded), as a ``sim`` process
        runs it: the routes a process keeps planned are forgotten first, so every
        repeat plans area II again."""
        from etrobo_dsl.mechanisms.running import route

        route._PLANNED.clear()
        sim, prog = self.simulator(), self.program()
        t0 = CLOCK()
        prog.run(sim, time_limit_s=self.limit_s)
        return CLOCK() - t0

    def sim_alone(self, trace: bool = False) -> float:
        """CPU seconds of the simulator replaying the captured commands (``read → write →
        sync`` per tick), with the trace recorder on when ``trace``."""
        sim = self.simulator()
        for surface in ("black", "white"):
            sim.calibration_sample(surface)  # the same noise draws as the closed loop
        if trace:
            sim.record()
        read, write, sync = sim.read, sim.write, sim.sync
        t0 = CLOCK()
        read()
        for left, right, steer in self.commands:
            write(left, right, steer)
            if not sync():
                break
            read()
        return CLOCK() - t0

    def pymunk_floor(self) -> float:
        """CPU seconds of the bare pymunk step of this course's scene, one per tick."""
        sim = self.simulator()
        space_step, dt = sim.world.step, sim.period_s
        t0 = CLOCK()
        for _ in range(self.ticks):
            space_step(dt)
        return CLOCK() - t0


def best(fn: Any, repeat: int) -> float:
    return min(fn() for _ in range(max(1, repeat)))


def verdict(ok: bool) -> str:
    return "met" if ok else "NOT met"


def machine() -> str:
    from etrobo_dsl.compiled import describe

    load = " ".join(f"{x:.2f}" for x in os.getloadavg())
    return (f"{os.cpu_count()} cores, load average {load} (CPU time; a loaded machine inflates it "
            f"too); {describe()}")
