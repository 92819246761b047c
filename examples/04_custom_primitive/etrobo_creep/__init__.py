"""``creep``: drive straight and slowly for a fixed distance, then complete.

A team uses it to square the robot up before a barcode or a step without tracing the
line. The package has two halves, as every etrobo-dsl primitive does:

* the catalog record (:class:`Primitive`): name, parameters with units and ranges,
  documentation, whether it completes. The linter checks strategies against it;
* the implementation: an :class:`Action` built from the bound arguments (plain floats
  in canonical units: mm, %), stepped once per control period.
"""

from __future__ import annotations

from typing import Iterator, Mapping

from etrobo_dsl.catalog import Kind, ParamSpec, Primitive
from etrobo_dsl.mechanisms.base import Action, Tick
from etrobo_dsl.units import Dim

CREEP = Primitive(
    "creep", Kind.ACTION,
    (ParamSpec("distance", Dim.LENGTH, 50.0, min=0.0, doc="how far to creep"),
     ParamSpec("speed", Dim.PERCENT, 20.0, min=0.0, max=100.0, doc="power of both rear wheels")),
    "Drive straight at a low power for a distance (steering centred), then complete.",
    completes=True, sensors=("encoders",), technology="creep (user primitive)")


class Creep(Action):
    """Both rear wheels at ``speed``, steering 0 deg, until ``distance`` is covered."""

    def __init__(self, args: Mapping[str, object], robot: Mapping[str, float] | None = None) -> None:
        self.distance_mm = float(args.get("distance") or 50.0)  # type: ignore[arg-type]
        self.speed_pct = float(args.get("speed") or 20.0)  # type: ignore[arg-type]
        self._start_mm = 0.0

    def start(self, tick: Tick) -> None:
        super().start(tick)
        self._start_mm = tick.odo.distance_mm

    def step(self, tick: Tick) -> None:
        if tick.odo.distance_mm - self._start_mm >= self.distance_mm:
            tick.left_pct = tick.right_pct = 0.0
            self.done = True
            return
        tick.left_pct = tick.right_pct = self.speed_pct
        tick.steer_deg_cmd = 0.0


def primitives() -> Iterator[tuple[Primitive, type[Action]]]:
    """The entry point: every primitive this package adds, with its implementation."""
    yield CREEP, Creep
