"""Test doubles for the engine: a kinematic point robot behind the device port, and
journaling actions/detectors, so engine semantics are tested without the simulator.

IR builders (``N``, ``C``, ``state`` ...) keep hand-built strategies short.
"""

from __future__ import annotations

import math
from typing import Any, Callable, Mapping

from etrobo_dsl import ir
from etrobo_dsl.devices.port import Reading
from etrobo_dsl.mechanisms.base import Action, Detector, Tick
from etrobo_dsl.runtime.binder import Implementations

WHEEL_MM = 81.6
MM_S_PER_PCT = 7.3  # docs/facts.md: ~0.73 m/s at PWM 100


class PointRobot:
    """A robot on a straight line: wheel speed proportional to power, no inertia.

    ``light(x_mm, t_s)`` and ``sonar(t_s)`` script the sensors; ``end_at_s`` makes the
    device end the run by itself (as a fall would).
    """

    period_s = 0.004

    def __init__(self, light: Callable[[float, float], float] | None = None,
                 sonar: Callable[[float], float] | None = None, end_at_s: float | None = None) -> None:
        self.t = 0.0
        self.left_mm = self.right_mm = 0.0
        self.cmd = (0.0, 0.0, 0.0)
        self.light = light or (lambda x, t: 542.0)
        self.sonar = sonar or (lambda t: 255.0)
        self.end_at_s = end_at_s
        self.writes: list[tuple[float, float, float, float]] = []
        self.samples: list[str] = []
        self.stopped = 0
        self.closed = False

    @property
    def x_mm(self) -> float:
        return 0.5 * (self.left_mm + self.right_mm)

    def read(self) -> Reading:
        k = 360.0 / (math.pi * WHEEL_MM)
        return Reading(self.t, self.light(self.x_mm, self.t), self.left_mm * k, self.right_mm * k,
                       self.cmd[2], self.sonar(self.t), 0.0, 9.0, False)

    def write(self, left_pct: float, right_pct: float, steer_deg: float) -> None:
        self.cmd = (left_pct, right_pct, steer_deg)
        self.writes.append((self.t, left_pct, right_pct, steer_deg))

    def sync(self) -> bool:
        self.left_mm += self.cmd[0] * MM_S_PER_PCT * self.period_s
        self.right_mm += self.cmd[1] * MM_S_PER_PCT * self.period_s
        self.t = round(self.t + self.period_s, 9)
        return self.end_at_s is None or self.t < self.end_at_s

    def stop_all(self) -> None:
        self.cmd = (0.0, 0.0, 0.0)
        self.stopped += 1

    def calibration_sample(self, surface: str) -> float:
        self.samples.append(surface)
        return 600.0 if surface == "black" else 500.0

    def close(self) -> None:
        self.closed = True


Journal = list[tuple[str, ...]]


def fake_implementations(journal: Journal) -> Implementations:
    """Actions/detectors that record what the engine does with them in ``journal``."""

    class Recorded(Action):
        name = "?"

        def __init__(self, args: Mapping[str, Any], robot: Mapping[str, float]) -> None:
            self.args = dict(args)
            self.steps = 0

        def start(self, tick: Tick) -> None:
            self.done = False
            self.steps = 0
            self.t0 = tick.t_s
            self.x0 = tick.odo.distance_mm
            journal.append(("start", self.name, repr(self.label())))

        def label(self) -> Any:
            return None

        def step(self, tick: Tick) -> None:
            self.steps += 1
            self.act(tick)

        def act(self, tick: Tick) -> None:
            pass

        def stop(self, tick: Tick) -> None:
            journal.append(("stop", self.name, repr(self.label())))

    class Trace(Recorded):  # never completes, like line_trace
        name = "line_trace"

        def label(self) -> Any:
            return self.args["edge"]

        def act(self, tick: Tick) -> None:
            tick.left_pct = tick.right_pct = float(self.args["speed"] or 50.0)

    class Drive(Recorded):
        name = "drive"

        def label(self) -> Any:
            return self.args["distance"]

        def act(self, tick: Tick) -> None:
            if self.args["distance"] is not None and abs(tick.odo.distance_mm - self.x0) >= self.args["distance"]:
                self.done = True
                tick.left_pct = tick.right_pct = 0.0
                return
            tick.left_pct, tick.right_pct = float(self.args["left"]), float(self.args["right"])

    class Stop(Recorded):
        name = "stop"

        def start(self, tick: Tick) -> None:
            super().start(tick)
            self.done = True

    class Wait(Recorded):
        name = "wait"

        def act(self, tick: Tick) -> None:
            tick.left_pct = tick.right_pct = 0.0
            self.done = tick.t_s - self.t0 >= float(self.args["time"])

    class Barcode(Recorded):  # produces a layout after 10 ticks
        name = "read_barcode"

        def act(self, tick: Tick) -> None:
            if self.steps >= 10:
                self.done = True
                self.result = (1, 2, 3, 0)

    class Route(Recorded):
        name = "plan_route"

        def label(self) -> Any:
            return self.args["layout"]

        def start(self, tick: Tick) -> None:
            super().start(tick)
            self.result = ("route", self.args["layout"])
            self.done = True

    class Flag(Detector):
        """A detector that reads ``tick.light`` below a level (a stand-in for t_junction)."""

        def __init__(self, args: Mapping[str, Any], robot: Mapping[str, float]) -> None:
            self.args = args

        def reset(self, tick: Tick) -> None:
            journal.append(("reset", "t_junction"))

        def update(self, tick: Tick) -> bool:
            return tick.light < 0.5

    class Sonar(Detector):
        def __init__(self, args: Mapping[str, Any], robot: Mapping[str, float]) -> None:
            pass

        def update(self, tick: Tick) -> float:
            return tick.sonar_cm * 10.0  # canonical mm

    from etrobo_dsl.mechanisms.detection.distance import CourseDistance, Distance, Elapsed

    return Implementations(
        actions={c.name: c for c in (Trace, Drive, Stop, Wait, Barcode, Route)},
        detectors={"t_junction": Flag, "distance": Distance, "elapsed": Elapsed,
                   "course_distance": CourseDistance, "sonar": Sonar},
        controllers={},
    )


# ---------------------------------------------------------------------- IR builders
def N(value: float, unit: str | None = None) -> ir.Number:
    return ir.Number(float(value), unit)


def Nm(name: str) -> ir.Name:
    return ir.Name(name)


def C(func: str, **args: ir.Expr) -> ir.Call:
    return ir.Call(func, tuple(ir.Arg(k.rstrip("_"), v) for k, v in args.items()))


def A(func: str, bind: str | None = None, **args: ir.Expr) -> ir.ActionRef:
    return ir.ActionRef(C(func, **args), bind)


def B(op: str, left: ir.Expr, right: ir.Expr) -> ir.Binary:
    return ir.Binary(op, left, right)


def SP(line: int) -> ir.Span:
    return ir.Span("test.etr", line, 1, line, 10)


def on(event: ir.Expr, target: str, *, guard: ir.Expr | None = None,
       effects: tuple[ir.ActionRef, ...] = (), line: int = 0) -> ir.Transition:
    return ir.Transition(event, target, guard, effects, span=SP(line) if line else None)


def strategy(*, plan: tuple[Any, ...], machines: tuple[ir.Machine, ...] = (),
             params: tuple[ir.Param, ...] = (), calibration: ir.Calibration | None = None) -> ir.Strategy:
    return ir.Strategy("test", "nxtrike", None, None, params, calibration, (), plan, machines)
