"""Re-anchor self-position at a landmark (seed: corrected at each difficult section).

Overwrites the course distance with the known value; completes at once. The
per-state ``distance`` readings are unaffected (they use the wheel totals).
"""

from __future__ import annotations

from typing import Mapping

from etrobo_dsl.mechanisms.args import num
from etrobo_dsl.mechanisms.base import Action, Tick
from etrobo_dsl.mechanisms.control.odometry import reanchor


class Reanchor(Action):
    """``reanchor(course_distance)``."""

    __slots__ = ("course_distance",)

    def __init__(self, args: Mapping[str, object], robot: Mapping[str, float] | None = None) -> None:
        self.course_distance = num(args, "course_distance", 0.0)

    def start(self, tick: Tick) -> None:
        reanchor(tick.odo, self.course_distance)
        self.done = True

    def step(self, tick: Tick) -> None:
        """Nothing left to do: the anchor was set at start. Motors keep their command."""
        self.done = True
