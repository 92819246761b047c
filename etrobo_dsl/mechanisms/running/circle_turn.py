"""Steady-circle turn: a heading change on a circle of a given radius.

inner / outer = a / (a + d) with a = radius - tread / 2 (seed 定常円旋回); the front
wheel is steered to the same radius, clamped to the steering limit.
"""

from __future__ import annotations

from typing import Mapping

from etrobo_dsl.mechanisms.args import num
from etrobo_dsl.mechanisms.base import Action, Tick
from etrobo_dsl.mechanisms.control.circle import circle_wheels
from etrobo_dsl.mechanisms.running.common import Geometry, finish


class CircleTurn(Action):
    """``circle_turn(angle, radius, speed)``."""

    __slots__ = ("angle", "left", "right", "steer", "_h0")

    def __init__(self, args: Mapping[str, object], robot: Mapping[str, float]) -> None:
        geo = Geometry(robot)
        self.angle = num(args, "angle", 0.0)
        radius = num(args, "radius", 300.0)
        self.left, self.right, steer = circle_wheels(
            radius, abs(num(args, "speed", 50.0)), geo.tread, geo.wheelbase, self.angle >= 0.0)
        self.steer = max(-geo.steer_limit, min(geo.steer_limit, steer))
        self._h0 = 0.0

    def start(self, tick: Tick) -> None:
        self.done = False
        self._h0 = tick.odo.heading_deg

    def step(self, tick: Tick) -> None:
        if self.done:
            return
        if abs(tick.odo.heading_deg - self._h0) >= abs(self.angle):
            finish(self, tick)
            return
        tick.steer_deg_cmd = self.steer
        tick.left_pct = self.left
        tick.right_pct = self.right
