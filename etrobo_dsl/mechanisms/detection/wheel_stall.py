"""Rear-wheel stop detection (seed element technology; REQ01-01, REQ01-09).

The robot is blocked (a step edge, an obstacle) when both rear encoders have not
changed for ``for`` seconds while at least one rear wheel is driven with
``min_power`` % or more. Fewer false alarms than detecting the step with the gyro
(seed). "Unchanged" means less than one encoder count (1 deg) since the window began.
"""

from __future__ import annotations

from typing import Final, Mapping

from etrobo_dsl.mechanisms.args import num
from etrobo_dsl.mechanisms.base import Detector, Tick

#: smallest encoder change that counts as motion (1 count = 1 deg, docs/facts.md)
COUNT_DEG: Final = 1.0


class WheelStall(Detector):
    """``wheel_stall(for, min_power)``."""

    __slots__ = ("window_s", "min_power", "_ref_l", "_ref_r", "_since", "_armed")

    def __init__(self, args: Mapping[str, object], robot: Mapping[str, float] | None = None) -> None:
        self.window_s = num(args, "for", 0.2)
        self.min_power = num(args, "min_power", 10.0)
        self._ref_l = self._ref_r = self._since = 0.0
        self._armed = False

    def reset(self, tick: Tick) -> None:
        self._armed = False

    def update(self, tick: Tick) -> bool:
        # tick.left_pct/right_pct still hold the command of the previous period
        driven = abs(tick.left_pct) >= self.min_power or abs(tick.right_pct) >= self.min_power
        el, er = tick.enc_left_deg, tick.enc_right_deg
        if (not driven or not self._armed or abs(el - self._ref_l) >= COUNT_DEG
                or abs(er - self._ref_r) >= COUNT_DEG):
            self._ref_l, self._ref_r, self._since = el, er, tick.t_s
            self._armed = driven
            return False
        return tick.t_s - self._since >= self.window_s
