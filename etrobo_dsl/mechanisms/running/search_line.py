"""Line return: swing left and right until the line is seen (REQ01-04, REQ01-08).

The NXTrike cannot turn on the spot, so a swing is an arc at full steering: forward
towards the ``first`` side until the heading has changed by ``swing`` deg, back along
the same arc to the start heading, then the same to the other side, and again. A
differential robot swings the same angles pivoting on the spot (the sensor sweeps an
arc round the axle centre).
Done (and ``line_found``) the moment the light falls below the threshold. Seed: a
60 deg swing found the line within one back-and-forth, 30/30.
"""

from __future__ import annotations

from typing import Mapping

from etrobo_dsl.mechanisms.args import num, side_sign
from etrobo_dsl.mechanisms.base import Action, Tick
from etrobo_dsl.mechanisms.control.steering import wheels_for_steer
from etrobo_dsl.mechanisms.running.common import Geometry, finish


class SearchLine(Action):
    """``search_line(swing, speed, first)``; ``leg`` counts the half-swings done."""

    __slots__ = ("swing", "speed", "first", "geo", "leg", "_h0", "_dir", "_side")

    def __init__(self, args: Mapping[str, object], robot: Mapping[str, float]) -> None:
        self.swing = abs(num(args, "swing", 60.0))
        self.speed = abs(num(args, "speed", 30.0))
        self.first = side_sign(args, "first")  # +1 left, -1 right
        self.geo = Geometry(robot)
        self.leg = 0
        self._h0 = 0.0
        self._dir = 1.0  # +1 out along the arc (forward), -1 back (reverse)
        self._side = self.first

    def start(self, tick: Tick) -> None:
        self.done = False
        self.leg = 0
        self._h0 = tick.odo.heading_deg
        self._dir = 1.0
        self._side = self.first

    def step(self, tick: Tick) -> None:
        if self.done:
            return
        if tick.light < tick.threshold:
            finish(self, tick)
            return
        # heading change towards the current side (left = negative heading)
        turned = -self._side * (tick.odo.heading_deg - self._h0)
        if self._dir > 0.0 and turned >= self.swing:
            self._dir, self.leg = -1.0, self.leg + 1
        elif self._dir < 0.0 and turned <= 0.0:
            self._dir, self._side, self.leg = 1.0, -self._side, self.leg + 1
        g = self.geo
        if g.differential:  # pivot towards the side (out) or back (in): wheels opposite
            turn = self._side * self._dir * self.speed
            tick.steer_deg_cmd = 0.0
            tick.left_pct, tick.right_pct = -turn, turn
            return
        steer = -self._side * g.steer_limit
        tick.steer_deg_cmd = steer
        # the outer wheel runs at ``speed`` (the ratio keeps the arc of the full angle)
        tick.left_pct, tick.right_pct = wheels_for_steer(self._dir * self.speed, steer,
                                                         g.tread, g.wheelbase, self.speed)
