"""Steady-circle turning (the seed's 定常円旋回).

For a turn of radius ``a + d/2`` (path of the rear axle centre; ``a`` = turn centre to
the inner wheel, ``d`` = tread) the inner wheel's output for a given outer output is
inner / outer = a / (a + d); the front wheel is steered to the same radius.
"""

from __future__ import annotations

from etrobo_dsl.mechanisms.control.steering import radius_from_steer, steer_for_radius


def inner_outer_ratio(radius_mm: float, tread_mm: float) -> float:
    """a / (a + d) with a = radius - d / 2; negative when the inner wheel must reverse."""
    a = radius_mm - tread_mm / 2.0
    return a / (a + tread_mm)


def circle_wheels(radius_mm: float, outer_pct: float, tread_mm: float, wheelbase_mm: float,
                  right: bool) -> tuple[float, float, float]:
    """(left_pct, right_pct, steer_deg) for a steady circle turning right or left."""
    inner = outer_pct * inner_outer_ratio(radius_mm, tread_mm)
    steer = steer_for_radius(radius_mm, wheelbase_mm)
    if right:
        return outer_pct, inner, steer
    return inner, outer_pct, -steer


def min_radius_mm(steer_limit_deg: float, wheelbase_mm: float) -> float:
    """The tightest rear-axle radius the steering limit allows."""
    return abs(radius_from_steer(steer_limit_deg, wheelbase_mm))
