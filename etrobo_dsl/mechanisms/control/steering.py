"""Steering geometry of a rear-differential tricycle (REQ03-07).

The NXTrike steers with its front wheel and drives both rear wheels; the front angle
must agree with the rear wheels' speed ratio or the wheels fight. For a rear axle of
tread ``d`` whose centre runs at ``v`` with yaw rate ``w`` (+ = turning right):

    v_left = v + w d / 2,  v_right = v - w d / 2
    curvature k = w / v = 2 (v_left - v_right) / (d (v_left + v_right))
    front angle: tan(delta) = wheelbase * k            (bicycle model on the rear axle)

and the seed's heading change from the wheels' rotation difference:
    delta_heading_deg = (dL - dR) * (180 / pi) / tread    (dL, dR in mm).
Signs: steering + = right, heading + = turned right, powers + = forward.
"""

from __future__ import annotations

import math
from typing import Final

_RAD: Final = 180.0 / math.pi


def heading_change_deg(d_left_mm: float, d_right_mm: float, tread_mm: float) -> float:
    """Seed: dDEG = (dL - dR) * (180 / pi) / TREAD."""
    return (d_left_mm - d_right_mm) * _RAD / tread_mm


def steer_from_wheels(left: float, right: float, tread_mm: float, wheelbase_mm: float,
                      limit_deg: float) -> float:
    """Front angle (deg, + right) that matches the rear wheels' speeds (or powers).

    A spin on the spot (left = -right) has no finite radius: the angle saturates at
    the limit in the direction of the turn.
    """
    total = left + right
    diff = left - right
    if diff == 0.0:
        return 0.0
    if total == 0.0:
        return limit_deg if diff > 0.0 else -limit_deg
    delta = math.atan(wheelbase_mm * 2.0 * diff / (tread_mm * total)) * _RAD
    if delta > limit_deg:
        return limit_deg
    if delta < -limit_deg:
        return -limit_deg
    return delta


def radius_from_steer(steer_deg: float, wheelbase_mm: float) -> float:
    """Signed radius (mm) of the rear axle centre's path; + = turning right, inf = straight."""
    t = math.tan(steer_deg / _RAD)
    return math.inf if t == 0.0 else wheelbase_mm / t


def steer_for_radius(radius_mm: float, wheelbase_mm: float) -> float:
    """Front angle (deg) for a signed rear-axle radius (+ right)."""
    return math.atan(wheelbase_mm / radius_mm) * _RAD if radius_mm else 0.0


def wheels_for_steer(base: float, steer_deg: float, tread_mm: float, wheelbase_mm: float,
                     limit_pct: float = 100.0) -> tuple[float, float]:
    """(left, right) with mean ``base`` whose ratio agrees with the front angle.

    When the outer wheel would exceed ``limit_pct`` both are scaled down together, so
    the ratio (and so the radius) is kept.
    """
    k = math.tan(steer_deg / _RAD) / wheelbase_mm  # curvature, 1/mm, + right
    half = k * tread_mm / 2.0
    left, right = base * (1.0 + half), base * (1.0 - half)
    top = abs(left) if abs(left) > abs(right) else abs(right)
    if top > limit_pct:
        f = limit_pct / top
        return left * f, right * f
    return left, right
