"""A tiny closed loop for simulator tests of single mechanisms (not the runtime).

Each control period, as the engine does it: ``frontend.update(sim.read(), tick)`` →
the phase's detectors → ``action.step(tick)`` → ``sim.write(*frontend.output(tick))``
→ ``sim.sync()``. A run is a list of phases; a phase ends when its ``until`` holds (a
detector or a predicate on the tick), when its action is done (``until=None``), or at
its timeout.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

from etrobo_dsl.mechanisms.base import Action, Detector, Tick
from etrobo_dsl.mechanisms.sensing import FrontEnd, robot_constants
from etrobo_dsl.sim.simulator import Simulator


@dataclass
class Phase:
    action: Action
    until: Detector | Callable[[Tick], bool] | None = None
    timeout_s: float = 10.0
    watch: dict[str, Detector] = field(default_factory=dict)  # also updated; first time each held


@dataclass
class PhaseResult:
    ended_by: str  # "until", "done", "timeout", "sim"
    t_start: float
    t_end: float
    fired: dict[str, float] = field(default_factory=dict)


class Loop:
    def __init__(self, course: str, seed: int = 0, threshold: float = 0.5, **sim_kw: object) -> None:
        self.sim = Simulator(course=course, seed=seed, **sim_kw)  # type: ignore[arg-type]
        self.robot = robot_constants(self.sim.robot.data)
        black = self.sim.calibration_sample("black")
        white = self.sim.calibration_sample("white")
        self.frontend = FrontEnd(self.robot, black, white, threshold)
        self.tick = Tick(robot=self.robot)
        self.frontend.update(self.sim.read(), self.tick)
        self.min_light = 1.0

    def run(self, phases: list[Phase]) -> list[PhaseResult]:
        results = []
        for ph in phases:
            results.append(self._phase(ph))
            if results[-1].ended_by == "sim":
                break
        return results

    def _phase(self, ph: Phase) -> PhaseResult:
        sim, fe, tick = self.sim, self.frontend, self.tick
        act, until = ph.action, ph.until
        if isinstance(until, Detector):
            until.reset(tick)
        for d in ph.watch.values():
            d.reset(tick)
        act.start(tick)
        t0 = tick.t_s
        res = PhaseResult("timeout", t0, t0)
        while tick.t_s - t0 < ph.timeout_s:
            for name, d in ph.watch.items():
                if name not in res.fired and d.update(tick):
                    res.fired[name] = tick.t_s - t0
            hold = until.update(tick) if isinstance(until, Detector) else (
                until(tick) if until is not None else False)
            if hold:
                res.ended_by = "until"
                break
            if act.done and until is None:
                res.ended_by = "done"
                break
            act.step(tick)
            sim.write(*fe.output(tick))
            if not sim.sync():
                res.ended_by = "sim"
                break
            fe.update(sim.read(), tick)
        act.stop(tick)
        res.t_end = tick.t_s
        return res
