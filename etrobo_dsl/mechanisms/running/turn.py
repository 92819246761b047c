"""Turn by a heading angle at the tightest radius the robot allows.

The NXTrike cannot spin on the spot (worm-gear front steering, docs/robots.md): the
front wheel goes to ``steer`` (default the limit) and the rear wheels get the ratio of
that radius (outer wheel = ``speed``) until the odometry heading has changed by
``angle`` (+ = right). A differential robot pivots on the spot: the wheels run at
``speed`` in opposite directions (``steer`` does not apply; the linter refuses it).
"""

from __future__ import annotations

import math
from typing import Mapping

from etrobo_dsl.mechanisms.args import num, opt_num
from etrobo_dsl.mechanisms.control.circle import inner_outer_ratio
from etrobo_dsl.mechanisms.control.steering import radius_from_steer
from etrobo_dsl.mechanisms.running.common import Geometry, HeadingTurn


class Turn(HeadingTurn):
    """``turn(angle, speed, steer)``."""

    __slots__ = ()

    def __init__(self, args: Mapping[str, object], robot: Mapping[str, float]) -> None:
        geo = Geometry(robot)
        angle = num(args, "angle", 0.0)
        outer = abs(num(args, "speed", 40.0))
        if geo.differential:  # pivot: the inner wheel backwards as fast as the outer goes on
            left = outer if angle >= 0.0 else -outer
            super().__init__(angle, left, -left, 0.0)
            return
        steer = opt_num(args, "steer")
        mag = min(abs(steer) if steer is not None else geo.steer_limit, geo.steer_limit)
        radius = abs(radius_from_steer(mag, geo.wheelbase)) if mag > 0.0 else math.inf
        ratio = 1.0 if math.isinf(radius) else inner_outer_ratio(radius, geo.tread)
        inner = outer * ratio
        if angle >= 0.0:  # turning right: the left wheel runs on the outside
            super().__init__(angle, outer, inner, mag)
        else:
            super().__init__(angle, inner, outer, -mag)
