"""Linear PID line-trace control (REQ03-06).

error e = threshold - light, in % of the white-black span (+ = more black than the
edge). u = kp e + ki integral(e) dt + kd de/dt, in % power. The output is added to one
rear wheel and taken from the other: tracing the left edge (``edge_sign`` = +1), black
means the robot drifted right onto the line, so it turns left (right wheel faster).
"""

from __future__ import annotations

from typing import Final, Mapping

from etrobo_dsl.mechanisms.args import num
from etrobo_dsl.mechanisms.base import Tick

#: the integral term alone may not ask for more than this (% power): anti-windup
INTEGRAL_LIMIT_PCT: Final = 100.0
#: the derivative is low-pass filtered with this time constant: the light's noise (a few
#: % of the span each period, docs/facts.md "flicker") would otherwise dominate kd * de/dt
DERIVATIVE_TAU_S: Final = 0.02


class PID:
    """``pid(kp, ki, kd, speed)``; also the base of :class:`AdvancedPID`."""

    __slots__ = ("kp", "ki", "kd", "speed", "_integral", "_prev", "_has_prev", "_i_cap", "_deriv")

    def __init__(self, args: Mapping[str, object], robot: Mapping[str, float] | None = None) -> None:
        self.kp = num(args, "kp", 1.0)
        self.ki = num(args, "ki", 0.0)
        self.kd = num(args, "kd", 0.0)
        self.speed = num(args, "speed", 50.0)
        self._i_cap = INTEGRAL_LIMIT_PCT / self.ki if self.ki > 0.0 else 0.0
        self._integral = 0.0
        self._prev = 0.0
        self._has_prev = False
        self._deriv = 0.0

    def reset(self) -> None:
        self._integral = 0.0
        self._prev = 0.0
        self._has_prev = False
        self._deriv = 0.0

    def step(self, error: float, dt_s: float) -> float:
        """One PID update; the derivative (filtered) is 0 on the first call after ``reset``."""
        u = self.kp * error
        if self.ki > 0.0:
            i = self._integral + error * dt_s
            cap = self._i_cap
            self._integral = cap if i > cap else (-cap if i < -cap else i)
            u += self.ki * self._integral
        if self._has_prev and dt_s > 0.0:
            a = dt_s / (DERIVATIVE_TAU_S + dt_s)
            self._deriv += a * ((error - self._prev) / dt_s - self._deriv)
            u += self.kd * self._deriv
        self._prev = error
        self._has_prev = True
        return u

    def wheels(self, tick: Tick, edge_sign: float, threshold: float,
               speed: float | None) -> tuple[float, float]:
        """left = base + turn, right = base - turn, turn = -edge_sign * u (+ = right).

        |turn| is capped at the base power: the inner wheel stops but never reverses
        in a line trace (a reversing inner wheel spins the robot off the line).
        """
        u = self.step(100.0 * (threshold - tick.light), tick.dt_s)
        base = self.speed if speed is None else speed
        turn = -edge_sign * u
        cap = abs(base)
        if turn > cap:
            turn = cap
        elif turn < -cap:
            turn = -cap
        return base + turn, base - turn
