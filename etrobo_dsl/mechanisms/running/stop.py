"""Stop the rear motors (front wheel straight); completes at once."""

from __future__ import annotations

from typing import Mapping

from etrobo_dsl.mechanisms.base import Action, Tick
from etrobo_dsl.mechanisms.running.common import finish


class Stop(Action):
    """``stop()``."""

    __slots__ = ()

    def __init__(self, args: Mapping[str, object] | None = None,
                 robot: Mapping[str, float] | None = None) -> None:
        pass

    def start(self, tick: Tick) -> None:
        finish(self, tick)
        tick.steer_deg_cmd = 0.0

    def step(self, tick: Tick) -> None:
        finish(self, tick)
        tick.steer_deg_cmd = 0.0
