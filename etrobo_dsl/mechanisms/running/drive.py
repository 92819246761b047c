"""Open-loop drive: fixed front angle and rear powers, for a distance or a time.

Seed Figure L: back up at 0 deg, L -30 / R -30 for 15 mm; turn at 55 deg, L 80 / R 0
for 50 mm of travel. ``distance`` is a magnitude (the body's travel either way);
without ``distance`` and ``time`` the drive never completes.
"""

from __future__ import annotations

from typing import Mapping

from etrobo_dsl.mechanisms.args import num, opt_num
from etrobo_dsl.mechanisms.base import Action, Tick
from etrobo_dsl.mechanisms.running.common import finish, travel_mm


class Drive(Action):
    """``drive(steer, left, right, distance, time)``."""

    __slots__ = ("steer", "left", "right", "distance", "time", "_s0", "_t0")

    def __init__(self, args: Mapping[str, object], robot: Mapping[str, float]) -> None:
        self.steer = num(args, "steer", 0.0)
        self.left = num(args, "left", 0.0)
        self.right = num(args, "right", 0.0)
        self.distance = opt_num(args, "distance")
        self.time = opt_num(args, "time")
        self._s0 = self._t0 = 0.0

    def start(self, tick: Tick) -> None:
        self.done = False
        self._s0 = travel_mm(tick)
        self._t0 = tick.t_s

    def step(self, tick: Tick) -> None:
        if self.done:
            return
        if ((self.distance is not None and abs(travel_mm(tick) - self._s0) >= self.distance)
                or (self.time is not None and tick.t_s - self._t0 >= self.time)):
            finish(self, tick)
            return
        tick.steer_deg_cmd = self.steer
        tick.left_pct = self.left
        tick.right_pct = self.right
