"""Drive a planned route (REQ01-07): straights in straight cells, steady-circle arcs
where an obstacle must be avoided.

The legs (:class:`route.Leg`, in mm, planned for ``Route.cell_mm``; scaled to this
action's ``cell``) are laid out from the pose the robot has when the action starts,
sampled every ``SAMPLE_MM``, and tracked by pure pursuit on the odometry pose: the
front angle that puts the rear axle on a circle through the path point
``LOOKAHEAD_MM`` ahead (curvature 2 y / L^2; on a straight leg that is 0, on an arc
the arc's own curvature), with the rear wheels' ratio matching it (REQ03-07; a
differential robot gets that ratio alone, with no steering limit). Pure
pursuit absorbs the worm-gear steering's lag, which would otherwise leave every
arc short. A ``back_arc`` leg (a back-out, :mod:`route_backout`) is driven in reverse:
the route is split where the direction changes and each piece tracked in turn, the
reverse one by the same pursuit on the point ``LOOKAHEAD_MM`` behind (the circle
through it tangent to the heading has the same curvature either way). Done when the
end of the route is reached.
"""

from __future__ import annotations

import math
from math import pow as fpow  # x ** 2 is pow(x, 2.0): the same libm call, native when compiled
from typing import Final, Mapping, Sequence

from etrobo_dsl.mechanisms.args import MechanismError, num, value_arg
from etrobo_dsl.mechanisms.base import Action, Tick
from etrobo_dsl.mechanisms.control.steering import wheels_for_steer
from etrobo_dsl.mechanisms.running.common import Geometry, finish
from etrobo_dsl.mechanisms.running.route import CELL_MM, Leg, Route

SAMPLE_MM: Final = 10.0
LOOKAHEAD_MM: Final = 120.0


def path_points(legs: Sequence[Leg], x: float, y: float, heading_deg: float,
                scale: float = 1.0) -> list[tuple[float, float]]:
    """The route's rear-axle path sampled every ``SAMPLE_MM`` (y right, heading + right)."""
    parts = pieces(legs, x, y, heading_deg, scale)
    out = list(parts[0][1])
    for _, part in parts[1:]:
        out += part[1:]
    return out


def pieces(legs: Sequence[Leg], x: float, y: float, heading_deg: float, scale: float = 1.0
           ) -> list[tuple[float, list[tuple[float, float]]]]:
    """The path split where the direction changes: (1.0 forward or -1.0 reverse, its
    points, each piece starting where the one before ended)."""
    parts: list[tuple[float, list[tuple[float, float]]]] = [(1.0, [(x, y)])]
    h = math.radians(heading_deg)
    for leg in legs:
        way = -1.0 if leg.kind == "back_arc" else 1.0
        if way != parts[-1][0]:
            if len(parts[-1][1]) > 1:
                parts.append((way, [(x, y)]))
            else:
                parts[-1] = (way, parts[-1][1])
        pts = parts[-1][1]
        if leg.kind == "straight":
            length = leg.length_mm * scale
            n = max(1, int(length / SAMPLE_MM))
            step = length / n
            for _ in range(n):
                x += step * math.cos(h)
                y += step * math.sin(h)
                pts.append((x, y))
        elif leg.kind in ("arc", "back_arc"):
            r = leg.radius_mm * scale
            turn = math.radians(leg.angle_deg)
            n = max(1, int(abs(turn) * r / SAMPLE_MM))
            dh = turn / n
            chord = way * 2.0 * r * math.sin(abs(dh) / 2.0)
            for _ in range(n):
                x += chord * math.cos(h + dh / 2.0)
                y += chord * math.sin(h + dh / 2.0)
                h += dh
                pts.append((x, y))
        else:
            raise MechanismError(f"follow_route: unknown leg kind {leg.kind!r}")
    return parts


class FollowRoute(Action):
    """``follow_route(route, cell, speed)``."""

    __slots__ = ("args", "cell", "speed", "geo", "points", "_i", "_rest", "_way")

    def __init__(self, args: Mapping[str, object], robot: Mapping[str, float]) -> None:
        self.args = args  # the route is produced by an earlier state: read it at start
        self.cell = num(args, "cell", CELL_MM)
        self.speed = abs(num(args, "speed", 50.0))
        self.geo = Geometry(robot)
        self.points: list[tuple[float, float]] = []
        self._i = 0
        self._rest: list[tuple[float, list[tuple[float, float]]]] = []
        self._way = 1.0

    def start(self, tick: Tick) -> None:
        self.done = False
        route = value_arg(self.args, "route")
        if isinstance(route, Route):
            legs: Sequence[Leg] = route.legs
            scale = self.cell / route.cell_mm
        elif isinstance(route, (tuple, list)) and all(isinstance(leg, Leg) for leg in route):
            legs, scale = route, 1.0
        else:
            raise MechanismError(f"follow_route: no route to drive (got {route!r})",
                                 hint="plan it first: plan_route(layout=layout) -> route")
        odo = tick.odo
        parts = pieces(legs, odo.x_mm, odo.y_mm, odo.heading_deg, scale)
        self._way, self.points = parts[0]
        self._rest = parts[1:]
        self._i = 0

    def step(self, tick: Tick) -> None:
        if self.done:
            return
        odo = tick.odo
        x, y = odo.x_mm, odo.y_mm
        pts = self.points
        last = len(pts) - 1
        i = self._i
        # advance to the nearest point ahead (the path never doubles back on itself)
        while i < last and (fpow(pts[i + 1][0] - x, 2.0) + fpow(pts[i + 1][1] - y, 2.0)
                            <= fpow(pts[i][0] - x, 2.0) + fpow(pts[i][1] - y, 2.0)):
            i += 1
        self._i = i
        ex, ey = pts[last]
        if i >= last or (i >= last - 2 and fpow(ex - x, 2.0) + fpow(ey - y, 2.0) < fpow(SAMPLE_MM, 2.0)):
            if not self._rest:
                finish(self, tick)
                return
            self._way, self.points = self._rest.pop(0)  # the direction changes here
            self._i = 0
            self.step(tick)
            return
        j = min(last, i + int(LOOKAHEAD_MM / SAMPLE_MM))
        tx, ty = pts[j]
        h = math.radians(odo.heading_deg)
        dx, dy = tx - x, ty - y
        lat = -dx * math.sin(h) + dy * math.cos(h)  # + = target on the right
        d2 = dx * dx + dy * dy
        g = self.geo
        steer = math.degrees(math.atan(g.wheelbase * 2.0 * lat / d2)) if d2 > 0.0 else 0.0
        if not g.differential:  # a differential robot has no limit: the ratio alone turns it
            steer = max(-g.steer_limit, min(g.steer_limit, steer))
        tick.steer_deg_cmd = 0.0 if g.differential else steer
        tick.left_pct, tick.right_pct = wheels_for_steer(self._way * self.speed, steer, g.tread, g.wheelbase)
