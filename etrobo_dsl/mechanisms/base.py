"""What every mechanism works on: the per-tick snapshot (:mod:`.tick`) and the action/detector shapes.

Units: mm, deg, s, % power, normalised light (0 = black, 1 = white). Steering angle
+ = right; power + = forward; heading + = clockwise (turning right).
"""

from __future__ import annotations

from typing import Any, Protocol

# the snapshot lives in its own module (compiled in the optional compiled build)
from etrobo_dsl.mechanisms.tick import Odometry, Tick

__all__ = ["Action", "Controller", "Detector", "Odometry", "Tick"]


class Action:
    """A running mechanism. The engine calls ``start`` once, ``step`` every tick while
    the state is active, and ``stop`` exactly once when it ends (also when cut short).

    Set ``done = True`` when the action has completed (raises the ``done`` event);
    set ``result`` to the value it produces (``read_barcode() -> layout``).
    """

    done: bool = False
    result: Any = None

    def start(self, tick: Tick) -> None:
        self.done = False

    def step(self, tick: Tick) -> None:
        raise NotImplementedError

    def stop(self, tick: Tick) -> None:
        tick.left_pct = tick.right_pct = 0.0


class Detector:
    """A condition primitive. ``reset`` at state/section entry, ``update`` every tick,
    returning a bool (a detector) or a float in canonical units (a reading)."""

    def reset(self, tick: Tick) -> None:
        pass

    def update(self, tick: Tick) -> float | bool:
        raise NotImplementedError


class Controller(Protocol):
    """A line-trace controller (``pid`` / ``advanced_pid``), built from a profile.

    Protocol, used by ``line_trace``:

    * ``reset()`` clears the integral and derivative memory (at action start);
    * ``step(error, dt_s) -> u``: the PID output for ``error`` = threshold - light in
      percent of the white-black span (+ = the sensor sees more black than the edge);
    * ``wheels(tick, edge_sign, threshold, speed) -> (left_pct, right_pct)``: read the
      light from ``tick``, step the PID and map its output to the two rear wheels.
      ``edge_sign`` is +1 when tracing the line's left edge, -1 for the right edge;
      ``threshold`` is normalised (0..1); ``speed`` overrides the profile's base power
      (``None`` keeps it).
    """

    def reset(self) -> None: ...

    def step(self, error: float, dt_s: float) -> float: ...

    def wheels(self, tick: Tick, edge_sign: float, threshold: float,
               speed: float | None) -> tuple[float, float]: ...
