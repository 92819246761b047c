"""The seed's Advanced PID: a quadratic map from the PID output to the wheel powers.

Seed (as interpreted, docs/facts.md): v = max - (max - high|low) * (u / u_full)^2, so
both wheels run at ``max`` on the threshold and reach ``high`` (outer wheel) and
``low`` (inner wheel) at full deviation. ``u`` is the PID output on the error in % of
the span (see :mod:`pid`); ``u_full`` is the error at full deviation: the threshold
itself on the black side (light 0), 100 % - threshold on the white side. With kp = 1
the wheels reach high/low exactly on full black/white; a larger kp reaches them
sooner (the ratio is clamped to 1). Outer/inner follow the turn direction: tracing
the left edge, black turns left, so the right wheel is the outer one.

A ``speed`` given to ``line_trace`` replaces ``max`` and scales high/low with it, so
the profile's shape is kept at a different pace.
"""

from __future__ import annotations

from typing import Mapping

from etrobo_dsl.mechanisms.base import Tick
from etrobo_dsl.mechanisms.args import num
from etrobo_dsl.mechanisms.control.pid import PID


def quadratic_power(max_pct: float, end_pct: float, ratio: float) -> float:
    """max - (max - end) * ratio^2, with ratio clamped to [0, 1]."""
    r = ratio if ratio < 1.0 else 1.0
    if r < 0.0:
        r = 0.0
    return max_pct - (max_pct - end_pct) * r * r


class AdvancedPID(PID):
    """``advanced_pid(kp, ki, kd, max, high, low)``."""

    __slots__ = ("max_pct", "high_pct", "low_pct")

    def __init__(self, args: Mapping[str, object], robot: Mapping[str, float] | None = None) -> None:
        super().__init__(args, robot)
        self.max_pct = num(args, "max", 100.0)
        self.high_pct = num(args, "high", self.max_pct)
        self.low_pct = num(args, "low", self.max_pct)
        self.speed = self.max_pct

    def wheels(self, tick: Tick, edge_sign: float, threshold: float,
               speed: float | None) -> tuple[float, float]:
        u = self.step(100.0 * (threshold - tick.light), tick.dt_s)
        full = 100.0 * threshold if u > 0.0 else 100.0 * (1.0 - threshold)
        ratio = abs(u) / full if full > 0.0 else 1.0
        top = self.max_pct
        high, low = self.high_pct, self.low_pct
        if speed is not None and top > 0.0:
            scale = speed / top
            top, high, low = speed, high * scale, low * scale
        r2 = 1.0 if ratio >= 1.0 else ratio * ratio  # quadratic_power, inlined: hot loop
        outer = top - (top - high) * r2
        inner = top - (top - low) * r2
        if -edge_sign * u >= 0.0:  # turning right: the left wheel is the outer one
            return outer, inner
        return inner, outer
