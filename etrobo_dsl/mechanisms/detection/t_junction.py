"""T-junction detection (REQ01-10, Figure L).

Tracing an edge, the sensor dips into the line only briefly; at a T-junction it runs
onto the crossbar and stays on deep black. The detector holds once the light has
stayed below ``DEEP_BLACK`` x threshold over ``length`` mm of travel. Crossing a 20 mm
bar square-on gives about 20 mm of such black (measured in the simulator on the
Figure L board), so ``length`` must not exceed the bar's width.
"""

from __future__ import annotations

from typing import Mapping

from etrobo_dsl.mechanisms.args import num
from etrobo_dsl.mechanisms.base import Detector, Tick
from etrobo_dsl.mechanisms.detection.distance import travel_mm

#: fraction of the threshold below which the sensor is inside the line, not on its
#: edge (an edge trace hovers at the threshold itself; its dips stay above this)
DEEP_BLACK = 0.7


class TJunction(Detector):
    """``t_junction(length)``."""

    __slots__ = ("length_mm", "_run", "_last")

    def __init__(self, args: Mapping[str, object], robot: Mapping[str, float] | None = None) -> None:
        self.length_mm = num(args, "length", 30.0)
        self._run = 0.0
        self._last = 0.0

    def reset(self, tick: Tick) -> None:
        self._run = 0.0
        self._last = travel_mm(tick)

    def update(self, tick: Tick) -> bool:
        s = travel_mm(tick)
        if tick.light < DEEP_BLACK * tick.threshold:
            self._run += abs(s - self._last)
        else:
            self._run = 0.0
        self._last = s
        return self._run >= self.length_mm
