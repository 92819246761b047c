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


class Distance(Detector):
    """``distance``: signed travel since reset (mm)."""

    __slots__ = ("_base",)

    def __init__(self, args: Mapping[str, object] | None = None,
                 robot: Mapping[str, float] | None = None) -> None:
        self._base = 0.0

    def reset(self, tick: Tick) -> None:
        self._base = travel_mm(tick)

    def update(self, tick: Tick) -> float:
        return travel_mm(tick) - self._base


class CourseDistance(Detector):
    """``course_distance``: travel since the start, re-anchorable (mm)."""

    __slots__ = ()

    def __init__(self, args: Mapping[str, object] | None = None,
                 robot: Mapping[str, float] | None = None) -> None:
        pass

    def update(self, tick: Tick) -> float:
        return tick.odo.distance_mm


class Elapsed(Detector):
    """``elapsed``: time since reset (s)."""

    __slots__ = ("_t0",)

    def __init__(self, args: Mapping[str, object] | None = None,
                 robot: Mapping[str, float] | None = None) -> None:
        self._t0 = 0.0

    def reset(self, tick: Tick) -> None:
        self._t0 = tick.t_s

    def update(self, tick: Tick) -> float:
        return tick.t_s - self._t0


class RunTime(Detector):
    """``run_time``: the device clock since the run started (s)."""

    __slots__ = ()

    def __init__(self, args: Mapping[str, object] | None = None,
                 robot: Mapping[str, float] | None = None) -> None:
        pass

    def update(self, tick: Tick) -> float:
        return tick.t_s


class Heading(Detector):
    """``heading``: heading change since reset (deg, + = turned right)."""

    __slots__ = ("_h0",)

    def __init__(self, args: Mapping[str, object] | None = None,
                 robot: Mapping[str, float] | None = None) -> None:
        self._h0 = 0.0

    def reset(self, tick: Tick) -> None:
        self._h0 = tick.odo.heading_deg

    def update(self, tick: Tick) -> float:
        return tick.odo.heading_deg - self._h0


class LeftEncoder(Detector):
    """``left_encoder``: rear-left encoder since reset (deg)."""

    __slots__ = ("_e0",)

    def __init__(self, args: Mapping[str, object] | None = None,
                 robot: Mapping[str, float] | None = None) -> None:
        self._e0 = 0.0

    def reset(self, tick: Tick) -> None:
        self._e0 = tick.enc_left_deg

    def update(self, tick: Tick) -> float:
        return tick.enc_left_deg - self._e0


class RightEncoder(Detector):
    """``right_encoder``: rear-right encoder since reset (deg)."""

    __slots__ = ("_e0",)

    def __init__(self, args: Mapping[str, object] | None = None,
                 robot: Mapping[str, float] | None = None) -> None:
        self._e0 = 0.0

    def reset(self, tick: Tick) -> None:
        self._e0 = tick.enc_right_deg

    def update(self, tick: Tick) -> float:
        return tick.enc_right_deg - self._e0


class Touched(Detector):
    """``touched``: the touch button is pressed."""

    __slots__ = ()

    def __init__(self, args: Mapping[str, object] | None = None,
                 robot: Mapping[str, float] | None = None) -> None:
        pass

    def update(self, tick: Tick) -> bool:
        return tick.touch
