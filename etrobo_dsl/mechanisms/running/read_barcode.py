"""Barcode reading run (REQ01-05): slow and straight over the code, then decode.

From here the start bit begins after ``lead`` mm (seed: about 5 cm after the rear
wheels climb onto the barcode board). The run holds the heading at ``speed`` % over
lead + (bits + 2) x ``bit_length`` and samples the light every encoder degree of body
travel (seed: 43 samples per 30 mm bit); the bits are decided by the median of each
bit's samples, after re-aligning the bit grid on the crossings seen
(:mod:`detection.barcode`). ``result`` = the obstacle layout, a tuple of
one row (0..3) per column; ``bits`` the decoded data bits.
"""

from __future__ import annotations

import math
from typing import Mapping

from etrobo_dsl.mechanisms.args import num
from etrobo_dsl.mechanisms.base import Action, Tick
from etrobo_dsl.mechanisms.detection.barcode import decode, layout_from_bits
from etrobo_dsl.mechanisms.running.common import Geometry, finish, hold_heading, travel_mm


class ReadBarcode(Action):
    """``read_barcode(bits, bit_length, lead, speed) -> layout``."""

    __slots__ = ("n_bits", "bit_length", "lead", "speed", "geo", "bits", "positions",
                 "lights", "_pitch", "_s0", "_h0", "_next", "_end")

    def __init__(self, args: Mapping[str, object], robot: Mapping[str, float]) -> None:
        self.n_bits = int(num(args, "bits", 8))
        self.bit_length = num(args, "bit_length", 30.0)
        self.lead = num(args, "lead", 50.0)
        self.speed = abs(num(args, "speed", 25.0))
        self.geo = Geometry(robot)
        self._pitch = self.geo.wheel_diameter * math.pi / 360.0  # one encoder degree
        self.bits: tuple[int, ...] = ()
        self.positions: list[float] = []
        self.lights: list[float] = []
        self._s0 = self._h0 = self._next = 0.0
        self._end = self.lead + (self.n_bits + 2) * self.bit_length

    def start(self, tick: Tick) -> None:
        self.done = False
        self.result = None
        self.bits = ()
        self.positions.clear()
        self.lights.clear()
        self._s0 = travel_mm(tick)
        self._h0 = tick.odo.heading_deg
        self._next = 0.0

    def step(self, tick: Tick) -> None:
        if self.done:
            return
        s = travel_mm(tick) - self._s0
        if s >= self._next:
            self.positions.append(s - self.lead)
            self.lights.append(tick.light)
            self._next = s + self._pitch
        if s >= self._end:
            self.bits = decode(self.positions, self.lights, self.n_bits, self.bit_length,
                               tick.threshold)
            self.result = layout_from_bits(self.bits)
            finish(self, tick)
            return
        hold_heading(tick, self.speed, self._h0, self.geo)
