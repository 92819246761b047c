"""Emergency escape on contact: straight ahead at full power (seed, area II)."""

from __future__ import annotations

from typing import Mapping

from etrobo_dsl.mechanisms.args import num
from etrobo_dsl.mechanisms.base import Action, Tick
from etrobo_dsl.mechanisms.running.common import Geometry, finish, hold_heading, travel_mm


class Escape(Action):
    """``escape(power, distance)``: hold the heading at ``power`` % for ``distance`` mm."""

    __slots__ = ("power", "distance", "geo", "_s0", "_h0")

    def __init__(self, args: Mapping[str, object], robot: Mapping[str, float]) -> None:
        self.power = abs(num(args, "power", 100.0))
        self.distance = abs(num(args, "distance", 100.0))
        self.geo = Geometry(robot)
        self._s0 = self._h0 = 0.0

    def start(self, tick: Tick) -> None:
        self.done = False
        self._s0 = travel_mm(tick)
        self._h0 = tick.odo.heading_deg

    def step(self, tick: Tick) -> None:
        if self.done:
            return
        if travel_mm(tick) - self._s0 >= self.distance:
            finish(self, tick)
            return
        hold_heading(tick, self.power, self._h0, self.geo)
