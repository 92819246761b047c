"""Line lost / line found and the normalised light reading (line return, REQ01-04/08).

``line_found`` holds the moment the normalised light is below the threshold (REQ03-04).
``line_lost`` holds once the sensor has seen nothing but white over ``length`` mm of
travel (any direction: backing up counts too). "White" is above the middle of the
threshold and full white: an edge trace on a curve sits on one side of the threshold
for long stretches (a P controller needs a steady error to hold a curve), so "not
below the threshold" would call a good trace lost.
"""

from __future__ import annotations

from typing import Mapping

from etrobo_dsl.mechanisms.args import num
from etrobo_dsl.mechanisms.base import Detector, Tick
from etrobo_dsl.mechanisms.detection.over_travel import SeenOverTravel


class LineFound(Detector):
    """``line_found``: light below the threshold."""

    __slots__ = ()

    def __init__(self, args: Mapping[str, object] | None = None,
                 robot: Mapping[str, float] | None = None) -> None:
        pass

    def update(self, tick: Tick) -> bool:
        return tick.light < tick.threshold


#: fraction of the way from the threshold to full white above which the sensor sees
#: only the white mat
DEEP_WHITE = 0.8


class LineLost(SeenOverTravel):
    """``line_lost(length)``: only white seen over ``length`` mm."""

    __slots__ = ()

    def __init__(self, args: Mapping[str, object], robot: Mapping[str, float] | None = None) -> None:
        super().__init__(num(args, "length", 40.0))

    def seen(self, tick: Tick) -> bool:
        thr = tick.threshold
        return tick.light > thr + DEEP_WHITE * (1.0 - thr)


class Light(Detector):
    """``light``: normalised light in % (0 = black, 100 = white)."""

    __slots__ = ()

    def __init__(self, args: Mapping[str, object] | None = None,
                 robot: Mapping[str, float] | None = None) -> None:
        pass

    def update(self, tick: Tick) -> float:
        return 100.0 * tick.light
