"""Straight: hold the start heading from odometry over a signed distance.

``distance`` < 0 drives backwards; ``speed`` is the power magnitude.
"""

from __future__ import annotations

from typing import Mapping

from etrobo_dsl.mechanisms.args import num
from etrobo_dsl.mechanisms.base import Action, Tick
from etrobo_dsl.mechanisms.running.common import Geometry, finish, hold_heading, travel_mm


class Straight(Action):
    """``straight(distance, speed)``."""

    __slots__ = ("distance", "speed", "geo", "_s0", "_h0")

    def __init__(self, args: Mapping[str, object], robot: Mapping[str, float]) -> None:
        self.distance = num(args, "distance", 0.0)
        self.speed = abs(num(args, "speed", 50.0))
        self.geo = Geometry(robot)
        self._s0 = self._h0 = 0.0

    def start(self, tick: Tick) -> None:
        self.done = False
        self._s0 = travel_mm(tick)
        self._h0 = tick.odo.heading_deg

    def step(self, tick: Tick) -> None:
        if self.done:
            return
        gone = travel_mm(tick) - self._s0
        if (gone >= self.distance) if self.distance >= 0.0 else (gone <= self.distance):
            finish(self, tick)
            return
        base = self.speed if self.distance >= 0.0 else -self.speed
        hold_heading(tick, base, self._h0, self.geo)
