"""Emergency escape on contact: straight ahead at full power (seed, area II)."""

from __future__ import annotations

from typing import Mapping

from etrobo_dsl.mechanisms.args import num
from etrobo_dsl.mechanisms.running.straight import Straight


class Escape(Straight):
    """``escape(power, distance)``: hold the heading at ``power`` % for ``distance`` mm.

    A forward ``straight``: both magnitudes are taken, so it never backs up.
    """

    __slots__ = ()

    def __init__(self, args: Mapping[str, object], robot: Mapping[str, float]) -> None:
        super().__init__({"distance": abs(num(args, "distance", 100.0)),
                          "speed": num(args, "power", 100.0)}, robot)
