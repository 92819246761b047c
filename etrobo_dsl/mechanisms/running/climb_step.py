"""Step climbing by lifting the front wheel (seed element technology; REQ01-01, 01-09).

Phases: SETTLE - motors off for ``SETTLE_S`` so that the surge is sudden whatever the
approach speed; SURGE - ``surge`` % for ``surge_time`` s (the sudden surge lifts the
front wheel onto the step); SQUARE - ``low`` % until the rear wheels stop against the edge (rear-
wheel stop for ``stall`` s: both wheels are then squared on it); CLIMB - ``climb`` %
lifts the rear wheels; done once each of them has rolled ``ON_TOP_MM`` since the robot
was last blocked (both are on top), or ``climb_time`` s into CLIMB at the latest. A
skewed robot meets the edge one rear wheel at a time: the first lifted, it rolls on
until the second is blocked, so the wheels' average (and a surge's wheel spin) would
end the climb with one wheel still below the edge; a block in CLIMB (encoders still for
``REBLOCK_S``) therefore restarts the count. Straight ahead throughout (front
angle 0).

A differential robot whose caster trails the driven wheels (``caster_mm`` < 0) meets
the edge twice: the surge and the first climb put the driven wheels on top, then the
caster stops against the edge; a second SQUARE and CLIMB (low power until the wheels
stall again, then the climb power, itself a surge) lifts the caster. It is done once
the wheels have rolled ``ON_TOP_MM`` after that second climb, or when that second
SQUARE rolls on past the caster's distance behind the axle plus ``ON_TOP_MM`` without a
stall (the wheels were already up before the manoeuvre began: the caster was first).
With no front wheel to keep it straight, a differential robot holds its start heading
by the wheel ratio throughout (unequal motors at full power would skew it).
"""

from __future__ import annotations

from typing import Final, Mapping

from etrobo_dsl.mechanisms.args import num
from etrobo_dsl.mechanisms.base import Action, Tick
from etrobo_dsl.mechanisms.detection.wheel_stall import WheelStall
from etrobo_dsl.mechanisms.running.common import Geometry, finish, hold_heading

SETTLE, SURGE, SQUARE, CLIMB = 0, 1, 2, 3
PHASES = ("settle", "surge", "square", "climb")
#: a brief stop before the surge (one would do; a few periods make it period-independent)
SETTLE_S: Final = 0.02
#: rear-wheel travel after the stall that puts them on top of the step: past the edge
#: by about a wheel radius (81.6 mm wheel, docs/facts.md)
ON_TOP_MM: Final = 50.0
#: encoders still this long at climb power: a wheel is against the edge again
REBLOCK_S: Final = 0.04


class ClimbStep(Action):
    """``climb_step(surge, surge_time, low, climb, stall, climb_time)``."""

    __slots__ = ("surge", "surge_time", "low", "climb", "climb_time", "phase", "climbs",
                 "_left", "_caster_mm", "_geo", "_h0", "_stall", "_reblock", "_t0", "_l0", "_r0")

    def __init__(self, args: Mapping[str, object], robot: Mapping[str, float]) -> None:
        self.surge = num(args, "surge", 100.0)
        self.surge_time = num(args, "surge_time", 0.25)
        self.low = num(args, "low", 35.0)
        self.climb = num(args, "climb", 100.0)
        self.climb_time = num(args, "climb_time", 0.6)
        self._stall = WheelStall({"for": num(args, "stall", 0.2),
                                  "min_power": min(10.0, self.low)})
        self._reblock = WheelStall({"for": REBLOCK_S, "min_power": min(10.0, self.climb)})
        geo = self._geo = Geometry(robot)
        self._h0 = 0.0
        #: edges to climb: a trailing caster meets the edge after the driven wheels
        self.climbs = 2 if geo.differential and geo.third_wheel < 0.0 else 1
        self._caster_mm = -geo.third_wheel + ON_TOP_MM
        self._left = self.climbs
        self.phase = SETTLE
        self._t0 = self._l0 = self._r0 = 0.0

    def start(self, tick: Tick) -> None:
        self.done = False
        self.phase = SETTLE
        self._left = self.climbs
        self._h0 = tick.odo.heading_deg
        self._t0 = tick.t_s

    def _enter(self, phase: int, tick: Tick) -> None:
        self.phase = phase
        self._t0 = tick.t_s
        self._l0, self._r0 = tick.odo.left_mm, tick.odo.right_mm
        self._stall.reset(tick)
        self._reblock.reset(tick)

    def step(self, tick: Tick) -> None:
        if self.done:
            return
        t = tick.t_s - self._t0
        phase = self.phase
        if phase == SETTLE and t >= SETTLE_S:
            self._enter(SURGE, tick)
        elif phase == SURGE and t >= self.surge_time:
            self._enter(SQUARE, tick)
        elif phase == SQUARE and self._stall.update(tick):
            self._enter(CLIMB, tick)
        elif phase == SQUARE and self._left < self.climbs and min(
                tick.odo.left_mm - self._l0, tick.odo.right_mm - self._r0) >= self._caster_mm:
            finish(self, tick)  # no second edge: the caster is up already
            return
        elif phase == CLIMB and self._reblock.update(tick):
            # blocked again: count the travel from here (climb_time still runs from the
            # first block, so a step the wheels never get up ends the climb anyway)
            self._l0, self._r0 = tick.odo.left_mm, tick.odo.right_mm
            self._reblock.reset(tick)
        elif phase == CLIMB and (t >= self.climb_time or min(
                tick.odo.left_mm - self._l0, tick.odo.right_mm - self._r0) >= ON_TOP_MM):
            self._left -= 1
            if self._left <= 0:
                finish(self, tick)
                return
            self._enter(SQUARE, tick)  # the trailing caster is next at the edge
        power = (0.0, self.surge, self.low, self.climb)[self.phase]
        if self._geo.differential and power > 0.0:
            hold_heading(tick, power, self._h0, self._geo)
            return
        tick.steer_deg_cmd = 0.0
        tick.left_pct = tick.right_pct = power
