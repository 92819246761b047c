"""Steady-circle turn: a heading change on a circle of a given radius.

inner / outer = a / (a + d) with a = radius - tread / 2 (seed 定常円旋回); the front
wheel is steered to the same radius, clamped to the steering limit.
"""

from __future__ import annotations

from typing import Mapping

from etrobo_dsl.mechanisms.args import num
from etrobo_dsl.mechanisms.control.circle import circle_wheels
from etrobo_dsl.mechanisms.running.common import Geometry, HeadingTurn


class CircleTurn(HeadingTurn):
    """``circle_turn(angle, radius, speed)``."""

    __slots__ = ()

    def __init__(self, args: Mapping[str, object], robot: Mapping[str, float]) -> None:
        geo = Geometry(robot)
        angle = num(args, "angle", 0.0)
        radius = num(args, "radius", 300.0)
        left, right, steer = circle_wheels(
            radius, abs(num(args, "speed", 50.0)), geo.tread, geo.wheelbase, angle >= 0.0)
        super().__init__(angle, left, right, max(-geo.steer_limit, min(geo.steer_limit, steer)))
