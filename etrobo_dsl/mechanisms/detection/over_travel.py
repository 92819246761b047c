"""Detectors that hold once the light has shown one thing over a stretch of travel.

``line_lost`` (white), ``t_junction`` (deep black) and ``grey_marker`` (a grey band)
all ask the same question of a different light test: has the test held, without a
break, over ``length`` mm of body travel? Travel counts in either direction (backing
up over a marker still crosses it), and one tick where the test fails starts the
count again.
"""

from __future__ import annotations

from etrobo_dsl.mechanisms.base import Detector, Tick
from etrobo_dsl.mechanisms.detection.distance import travel_mm


class SeenOverTravel(Detector):
    """Holds once ``seen(tick)`` has been true over ``length_mm`` of travel.

    Subclasses give the light test in ``seen``; the run is cleared at ``reset`` and by
    any tick the test fails.
    """

    __slots__ = ("length_mm", "_run", "_last")

    def __init__(self, length_mm: float) -> None:
        self.length_mm = length_mm
        self._run = 0.0
        self._last = 0.0

    def seen(self, tick: Tick) -> bool:
        """The light test of one tick."""
        raise NotImplementedError

    def reset(self, tick: Tick) -> None:
        self._run = 0.0
        self._last = travel_mm(tick)

    def update(self, tick: Tick) -> bool:
        s = travel_mm(tick)
        if self.seen(tick):
            self._run += abs(s - self._last)
        else:
            self._run = 0.0
        self._last = s
        return self._run >= self.length_mm
