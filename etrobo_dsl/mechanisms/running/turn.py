"""Turn by a heading angle at the tightest radius the steering allows.

The NXTrike cannot spin on the spot (worm-gear front steering, FACTS.md): the front
wheel goes to ``steer`` (default the limit) and the rear wheels get the ratio of that
radius (outer wheel = ``speed``) until the odometry heading has changed by ``angle``
(+ = right).
"""

from __future__ import annotations

import math
from typing import Mapping

from etrobo_dsl.mechanisms.args import num, opt_num
from etrobo_dsl.mechanisms.base import Action, Tick
from etrobo_dsl.mechanisms.control.circle import inner_outer_ratio
from etrobo_dsl.mechanisms.control.steering import radius_from_steer
from etrobo_dsl.mechanisms.running.common import Geometry, finish


class Turn(Action):
    """``turn(angle, speed, steer)``."""

    __slots__ = ("angle", "outer", "inner", "steer", "_h0")

    def __init__(self, args: Mapping[str, object], robot: Mapping[str, float]) -> None:
        geo = Geometry(robot)
        self.angle = num(args, "angle", 0.0)
        self.outer = abs(num(args, "speed", 40.0))
        steer = opt_num(args, "steer")
        mag = min(abs(steer) if steer is not None else geo.steer_limit, geo.steer_limit)
        radius = abs(radius_from_steer(mag, geo.wheelbase)) if mag > 0.0 else math.inf
        ratio = 1.0 if math.isinf(radius) else inner_outer_ratio(radius, geo.tread)
        self.inner = self.outer * ratio
        self.steer = mag if self.angle >= 0.0 else -mag
        self._h0 = 0.0

    def start(self, tick: Tick) -> None:
        self.done = False
        self._h0 = tick.odo.heading_deg

    def step(self, tick: Tick) -> None:
        if self.done:
            return
        turned = tick.odo.heading_deg - self._h0
        if abs(turned) >= abs(self.angle):
            finish(self, tick)
            return
        tick.steer_deg_cmd = self.steer
        if self.angle >= 0.0:
            tick.left_pct, tick.right_pct = self.outer, self.inner
        else:
            tick.left_pct, tick.right_pct = self.inner, self.outer
