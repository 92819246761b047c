"""Sonar reading and train detection (Shinkansen, REQ01-18).

``sonar`` reads in mm (the canonical length; the device gives whole cm, 255 cm =
nothing). ``train_passed`` holds once something was seen closer than ``within`` mm and
then nothing closer for ``clear`` seconds: the train has gone by. It stays true until
reset.
"""

from __future__ import annotations

from typing import Mapping

from etrobo_dsl.mechanisms.args import num
from etrobo_dsl.mechanisms.base import Detector, Tick


class Sonar(Detector):
    """``sonar``: distance in mm (2550 mm = nothing seen)."""

    __slots__ = ()

    def __init__(self, args: Mapping[str, object] | None = None,
                 robot: Mapping[str, float] | None = None) -> None:
        pass

    def update(self, tick: Tick) -> float:
        return 10.0 * tick.sonar_cm


class TrainPassed(Detector):
    """``train_passed(within, clear)``."""

    __slots__ = ("within_mm", "clear_s", "_seen", "_clear_since", "_passed")

    def __init__(self, args: Mapping[str, object], robot: Mapping[str, float] | None = None) -> None:
        self.within_mm = num(args, "within", 300.0)
        self.clear_s = num(args, "clear", 0.1)
        self._seen = self._passed = False
        self._clear_since = 0.0

    def reset(self, tick: Tick) -> None:
        self._seen = self._passed = False

    def update(self, tick: Tick) -> bool:
        if self._passed:
            return True
        if 10.0 * tick.sonar_cm < self.within_mm:
            self._seen = True
            self._clear_since = tick.t_s
        elif self._seen and tick.t_s - self._clear_since >= self.clear_s:
            self._passed = True
        return self._passed
