"""Readings measured since the state (or section) began, and since the start.

``distance`` is signed body travel (L + R) / 2 from the never-re-anchored wheel
totals, so a ``reanchor`` does not make it jump; ``course_distance`` is the
re-anchorable odometry distance. Units: mm, s, deg (heading + = turned right).
"""

from __future__ import annotations

from typing import Mapping

from etrobo_dsl.mechanisms.base import Detector, Tick


def travel_mm(tick: Tick) -> float:
    """Signed body travel since the start of the run (never re-anchored)."""
    odo = tick.odo
    return 0.5 * (odo.left_mm + odo.right_mm)


class SinceReset(Detector):
    """A reading that counts from its value at reset: ``value(tick)`` minus that.

    Subclasses give the running total in ``value``; before the first reset the base
    is 0, so the reading is the total itself.
    """

    __slots__ = ("_base",)

    def __init__(self, args: Mapping[str, object] | None = None,
                 robot: Mapping[str, float] | None = None) -> None:
        self._base = 0.0

    def value(self, tick: Tick) -> float:
        """The running total this reading counts from."""
        raise NotImplementedError

    def reset(self, tick: Tick) -> None:
        self._base = self.value(tick)

    def update(self, tick: Tick) -> float:
        return self.value(tick) - self._base


class Instant(Detector):
    """A reading of the tick as it is now, with no arguments and no memory."""

    __slots__ = ()

    def __init__(self, args: Mapping[str, object] | None = None,
                 robot: Mapping[str, float] | None = None) -> None:
        pass


class Distance(SinceReset):
    """``distance``: signed travel since reset (mm)."""

    __slots__ = ()

    def value(self, tick: Tick) -> float:
        return travel_mm(tick)


class CourseDistance(Instant):
    """``course_distance``: travel since the start, re-anchorable (mm)."""

    __slots__ = ()

    def update(self, tick: Tick) -> float:
        return tick.odo.distance_mm


class Elapsed(SinceReset):
    """``elapsed``: time since reset (s)."""

    __slots__ = ()

    def value(self, tick: Tick) -> float:
        return tick.t_s


class RunTime(Instant):
    """``run_time``: the device clock since the run started (s)."""

    __slots__ = ()

    def update(self, tick: Tick) -> float:
        return tick.t_s


class Heading(SinceReset):
    """``heading``: heading change since reset (deg, + = turned right)."""

    __slots__ = ()

    def value(self, tick: Tick) -> float:
        return tick.odo.heading_deg


class LeftEncoder(SinceReset):
    """``left_encoder``: rear-left encoder since reset (deg)."""

    __slots__ = ()

    def value(self, tick: Tick) -> float:
        return tick.enc_left_deg


class RightEncoder(SinceReset):
    """``right_encoder``: rear-right encoder since reset (deg)."""

    __slots__ = ()

    def value(self, tick: Tick) -> float:
        return tick.enc_right_deg


class Touched(Instant):
    """``touched``: the touch button is pressed."""

    __slots__ = ()

    def update(self, tick: Tick) -> bool:
        return tick.touch


class Steering(Instant):
    """``steering``: the measured front steering angle (deg, + right); a steered trike's
    only (the catalog declares it trike-only, the linter refuses it elsewhere)."""

    __slots__ = ()

    def update(self, tick: Tick) -> float:
        return tick.steer_deg
