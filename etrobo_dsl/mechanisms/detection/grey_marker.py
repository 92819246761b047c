"""Grey marker detection: intermediate reflectance over a travel distance.

Holds once the normalised light has stayed inside the band [``low``, ``high``] (in %,
0 = black, 100 = white) over ``length`` mm of travel. Choose the band away from the
trace threshold: an edge trace hovers at the threshold, which is itself "grey".
"""

from __future__ import annotations

from typing import Mapping

from etrobo_dsl.mechanisms.args import num
from etrobo_dsl.mechanisms.base import Tick
from etrobo_dsl.mechanisms.detection.over_travel import SeenOverTravel


class GreyMarker(SeenOverTravel):
    """``grey_marker(length, low, high)``."""

    __slots__ = ("low", "high")

    def __init__(self, args: Mapping[str, object], robot: Mapping[str, float] | None = None) -> None:
        super().__init__(num(args, "length", 15.0))
        self.low = num(args, "low", 25.0) / 100.0
        self.high = num(args, "high", 75.0) / 100.0

    def seen(self, tick: Tick) -> bool:
        return self.low <= tick.light <= self.high
