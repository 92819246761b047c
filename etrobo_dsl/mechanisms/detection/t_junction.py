"""T-junction detection (REQ01-10, Figure L).

Tracing an edge, the sensor dips into the line only briefly; at a T-junction it runs
onto the crossbar and stays on deep black. The detector holds once the light has
stayed below ``DEEP_BLACK`` x threshold over ``length`` mm of travel. Crossing a 20 mm
bar square-on gives about 20 mm of such black (measured in the simulator on the
Figure L board), so ``length`` must not exceed the bar's width.

The detector arms only once the sensor has been off the deep black since its reset: a
robot that starts (or a phase that begins) with the sensor inside the line would
otherwise count the line it already stands on as a crossbar, and the T would fire a
few ticks after the start. Black is therefore measured from leaving white (an edge
trace crosses ``DEEP_BLACK`` x threshold all the time, so a trace arms at once).
"""

from __future__ import annotations

from typing import Mapping

from etrobo_dsl.mechanisms.args import num
from etrobo_dsl.mechanisms.base import Tick
from etrobo_dsl.mechanisms.detection.over_travel import SeenOverTravel

#: fraction of the threshold below which the sensor is inside the line, not on its
#: edge (an edge trace hovers at the threshold itself; its dips stay above this)
DEEP_BLACK = 0.7


class TJunction(SeenOverTravel):
    """``t_junction(length)``: deep black over ``length`` mm, counted after arming."""

    __slots__ = ("_armed",)

    def __init__(self, args: Mapping[str, object], robot: Mapping[str, float] | None = None) -> None:
        super().__init__(num(args, "length", 30.0))
        self._armed = False

    def reset(self, tick: Tick) -> None:
        super().reset(tick)
        self._armed = False

    def seen(self, tick: Tick) -> bool:
        return tick.light < DEEP_BLACK * tick.threshold

    def update(self, tick: Tick) -> bool:
        if not self._armed:
            # until the sensor has left the deep black, no black run counts
            self._armed = not self.seen(tick)
            super().update(tick)  # keeps the travel reference current
            self._run = 0.0
            return False
        return super().update(tick)
