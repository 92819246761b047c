"""Self-position estimation from the rear encoders (seed element technology).

wheel distance = wheel diameter x pi x encoder / 360; body distance = (L + R) / 2;
heading change = (dL - dR) x (180 / pi) / tread (+ = turned right); x along the start
heading, y to the start pose's right; speed low-pass filtered (1-deg encoders at 4 ms
quantise the raw speed in steps of about 180 mm/s).

``Odometry.left_mm``/``right_mm`` are never re-anchored (detectors measure "since
reset" against them); ``distance_mm`` is the course distance, which ``reanchor``
overwrites at a landmark so the error does not accumulate.
"""

from __future__ import annotations

import math
from typing import Final

from etrobo_dsl.mechanisms.base import Odometry

_RAD: Final = 180.0 / math.pi


def wheel_distance_mm(encoder_deg: float, wheel_diameter_mm: float) -> float:
    """Seed: wheel distance = diameter x pi x encoder / 360."""
    return wheel_diameter_mm * math.pi * encoder_deg / 360.0


class OdometryEstimator:
    """Integrates encoder increments into an :class:`Odometry` record."""

    __slots__ = ("_mm_per_deg", "_tread", "_alpha_tau", "_prev_l", "_prev_r", "_started")

    def __init__(self, wheel_diameter_mm: float, tread_mm: float, speed_tau_s: float = 0.05) -> None:
        self._mm_per_deg = wheel_diameter_mm * math.pi / 360.0
        self._tread = tread_mm
        self._alpha_tau = speed_tau_s
        self._prev_l = 0.0
        self._prev_r = 0.0
        self._started = False

    def update(self, odo: Odometry, enc_left_deg: float, enc_right_deg: float, dt_s: float) -> None:
        """Advance ``odo`` by the encoder change since the last call (first call: none)."""
        if not self._started:
            self._prev_l, self._prev_r, self._started = enc_left_deg, enc_right_deg, True
            return
        dl = (enc_left_deg - self._prev_l) * self._mm_per_deg
        dr = (enc_right_deg - self._prev_r) * self._mm_per_deg
        self._prev_l = enc_left_deg
        self._prev_r = enc_right_deg
        ds = 0.5 * (dl + dr)
        if dl == 0.0 and dr == 0.0:  # standing still (or between encoder counts)
            if dt_s > 0.0:
                odo.speed_mm_s -= dt_s / (self._alpha_tau + dt_s) * odo.speed_mm_s
            return
        h0 = odo.heading_deg
        h1 = h0 + (dl - dr) * _RAD / self._tread
        hm = 0.5 * (h0 + h1) / _RAD  # mid-point heading: exact for arcs to 2nd order
        odo.left_mm += dl
        odo.right_mm += dr
        odo.distance_mm += ds
        odo.heading_deg = h1
        odo.x_mm += ds * math.cos(hm)
        odo.y_mm += ds * math.sin(hm)
        if dt_s > 0.0:
            a = dt_s / (self._alpha_tau + dt_s)
            odo.speed_mm_s += a * (ds / dt_s - odo.speed_mm_s)


def reanchor(odo: Odometry, course_distance_mm: float) -> None:
    """Overwrite the course distance at a landmark whose course distance is known."""
    odo.distance_mm = course_distance_mm
