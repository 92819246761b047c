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
from etrobo_dsl.mechanisms.base import Tick
from etrobo_dsl.mechanisms.detection.over_travel import SeenOverTravel

#: fraction of the threshold below which the sensor is inside the line, not on its
#: edge (an edge trace hovers at the threshold itself; its dips stay above this)
DEEP_BLACK = 0.7


class TJunction(SeenOverTravel):
    """``t_junction(length)``."""

    __slots__ = ()

    def __init__(self, args: Mapping[str, object], robot: Mapping[str, float] | None = None) -> None:
        super().__init__(num(args, "length", 30.0))

    def seen(self, tick: Tick) -> bool:
        return tick.light < DEEP_BLACK * tick.threshold
