"""Stand still for a time (seed Shinkansen: wait 1 s after the train passed)."""

from __future__ import annotations

from typing import Mapping

from etrobo_dsl.mechanisms.args import num
from etrobo_dsl.mechanisms.base import Action, Tick


class Wait(Action):
    """``wait(time, steer=0 deg)``: motors at 0 and the front wheel at ``steer`` until
    ``time`` s have passed since start. Centring by default matters: a line trace that
    starts after a wait on a curve would otherwise start with the curve's angle."""

    __slots__ = ("time", "steer", "_t0")

    def __init__(self, args: Mapping[str, object], robot: Mapping[str, float] | None = None) -> None:
        self.time = num(args, "time", 0.0)
        self.steer = num(args, "steer", 0.0)
        self._t0 = 0.0

    def start(self, tick: Tick) -> None:
        self.done = False
        self._t0 = tick.t_s
        tick.steer_deg_cmd = self.steer

    def step(self, tick: Tick) -> None:
        tick.left_pct = tick.right_pct = 0.0
        tick.steer_deg_cmd = self.steer
        if tick.t_s - self._t0 >= self.time:
            self.done = True
