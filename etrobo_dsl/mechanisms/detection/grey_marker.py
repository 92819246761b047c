"""Grey marker detection: intermediate reflectance over a travel distance.

Holds once the normalised light has stayed inside the band [``low``, ``high``] (in %,
0 = black, 100 = white) over ``length`` mm of travel. Choose the band away from the
trace threshold: an edge trace hovers at the threshold, which is itself "grey".
"""

from __future__ import annotations

from typing import Mapping

from etrobo_dsl.mechanisms.args import num
from etrobo_dsl.mechanisms.base import Detector, Tick
from etrobo_dsl.mechanisms.detection.distance import travel_mm


class GreyMarker(Detector):
    """``grey_marker(length, low, high)``."""

    __slots__ = ("length_mm", "low", "high", "_run", "_last")

    def __init__(self, args: Mapping[str, object], robot: Mapping[str, float] | None = None) -> None:
        self.length_mm = num(args, "length", 15.0)
        self.low = num(args, "low", 25.0) / 100.0
        self.high = num(args, "high", 75.0) / 100.0
        self._run = 0.0
        self._last = 0.0

    def reset(self, tick: Tick) -> None:
        self._run = 0.0
        self._last = travel_mm(tick)

    def update(self, tick: Tick) -> bool:
        s = travel_mm(tick)
        if self.low <= tick.light <= self.high:
            self._run += abs(s - self._last)
        else:
            self._run = 0.0
        self._last = s
        return self._run >= self.length_mm
