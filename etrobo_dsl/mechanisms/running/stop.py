"""Stop the rear motors, front wheel at ``steer`` (default centred); completes at once."""

from __future__ import annotations

from typing import Mapping

from etrobo_dsl.mechanisms.args import num
from etrobo_dsl.mechanisms.base import Action, Tick
from etrobo_dsl.mechanisms.running.common import finish


class Stop(Action):
    """``stop(steer=0 deg)``."""

    __slots__ = ("steer",)

    def __init__(self, args: Mapping[str, object] | None = None,
                 robot: Mapping[str, float] | None = None) -> None:
        self.steer = num(args or {}, "steer", 0.0)

    def start(self, tick: Tick) -> None:
        finish(self, tick)
        tick.steer_deg_cmd = self.steer

    def step(self, tick: Tick) -> None:
        finish(self, tick)
        tick.steer_deg_cmd = self.steer
