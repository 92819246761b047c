"""The back-out manoeuvre for area II layouts with no forward route (``plan_route``'s
``back_out``).

Tried only when no forward route exists (inside the grid, beside it): the robot
drives onto a lane from the start (straight, or one S-bend placed as the forward
search places it), stops at ``x_b`` short of the obstacle ahead and reverses on a
quarter circle of ``BEND_RADIUS_CELLS``, its nose turning to one side, drives
straight across (heading 90 deg to the travel direction), turns forward by a
quarter circle back onto the travel direction on a new lane at the same ``x_b``, and
goes on as a forward route from there. Every pose of the three pieces is checked:
the body against every obstacle as the forward search checks its bends, every corner
of the body within the grid's sides or the mat declared beside them (stricter than
a forward bend, whose corners may swing past a side without room), and, as no wheel
may back onto the start board, no wheel inside the board's outline short of its end.
Cell units; y across, + right; heading + right.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Iterator

if TYPE_CHECKING:
    from etrobo_dsl.mechanisms.running.route import Leg, _Bend, _Found, _Plan

#: spacing of the poses checked along the manoeuvre (cells; as the bends')
POSE_STEP_CELLS = 0.1
#: a wheel short of the board's end keeps this far outside its outline (mm)
BOARD_CLEAR_MM = 8.0


def quarter_poses(x: float, y: float, side: float, radius: float,
                  across: float) -> Iterator[tuple[float, float, float]]:
    """Rear-axle poses of the manoeuvre from (x, y, heading 0): the reverse quarter
    circle (the rear moves back and to ``-side``, the nose turns to ``side``), the
    straight of ``across`` towards ``side``, the forward quarter circle onto heading 0."""
    n = max(2, int(radius * math.pi / 2.0 / POSE_STEP_CELLS) + 1)
    cy = y - side * radius  # the reverse circle's centre, on the -side of the robot
    for i in range(1, n + 1):
        phi = side * (math.pi / 2.0) * i / n  # heading (+ right), side * 0 .. 90 deg
        yield x - radius * math.sin(abs(phi)), cy + side * radius * math.cos(phi), phi
    x1, y1 = x - radius, y - side * radius
    m = max(1, int(across / POSE_STEP_CELLS))
    for i in range(1, m + 1):
        yield x1, y1 + side * across * i / m, side * math.pi / 2.0
    y2 = y1 + side * across
    for i in range(1, n + 1):
        a = (math.pi / 2.0) * i / n  # turned back so far
        yield x1 + radius * (1.0 - math.cos(a)), y2 + side * radius * math.sin(a), side * (math.pi / 2.0 - a)


def _on_board_outline(plan: "_Plan", x: float, y: float, h: float) -> bool:
    """Is a wheel at rear-axle pose (x, y, h) inside the start board's outline, short of
    its end (so the wheel would have backed onto it)?"""
    from etrobo_dsl.mechanisms.running.route import CELL_MM

    if plan.board is None:
        return False
    c, s = math.cos(h), math.sin(h)
    half = (plan.board.width_mm / 2.0 + BOARD_CLEAR_MM) / CELL_MM
    end, mid = plan._end + BOARD_CLEAR_MM / CELL_MM, plan.n / 2.0
    for a, l in plan._wheels:
        wx, wy = x + a * c - l * s, y + a * s + l * c
        if wx < end and abs(wy - mid) < half:
            return True
    return False


def _refused(plan: "_Plan", poses: Iterator[tuple[float, float, float]]) -> str:
    """Why a pose of the manoeuvre is refused ("" if none is)."""
    lo, hi = (-plan.room[0], plan.n + plan.room[1]) if plan.room is not None else (0.0, float(plan.n))
    lo, hi = lo - 1e-9, hi + 1e-9
    for x, y, h in poses:
        if plan.hits(x, y, h):
            return "obstacle"
        if plan.corner_beyond(y, h, lo, hi):
            return "mat"
        if _on_board_outline(plan, x, y, h):
            return "board"
    return ""


def _ways_in(plan: "_Plan", start: float) -> Iterator[tuple[float, float, tuple["_Bend", ...]]]:
    """The lanes the robot can reach from the route's start: (lane, where the body is
    on it, the S-bend there, as the forward search places it), its earliest place."""
    from etrobo_dsl.mechanisms.running.route import BEND_ANGLE_DEG, MAX_SIDESTEP_CELLS, STEP_CELLS, bend_shape

    x_s = -plan.approach
    for y_f in plan.lateral:
        if y_f == start:
            yield y_f, x_s, ()
            continue
        if abs(y_f - start) > MAX_SIDESTEP_CELLS:
            continue
        x0 = x_s
        while x0 <= 0.5 and plan.straight_clear(x_s, x0, start):
            if plan.bend_clear(x0, start, y_f, x0):  # the straight before: the loop's test
                yield y_f, x0 + bend_shape(y_f - start)[2], ((x0, start, y_f, BEND_ANGLE_DEG),)
                break
            x0 += STEP_CELLS


def back_out(plan: "_Plan", exit_y: float, limit: float, why: dict[str, int] | None = None
             ) -> tuple["_Found", tuple[float, float, float, float], int] | None:
    """The cheapest forward route after a back-out (its reverse quarter circle at most
    ``limit`` cells long), the manoeuvre (x_b, y_f, y_n, side) and how many of the
    route's bends come before it; None if none. ``why`` counts the manoeuvres refused:
    "obstacle", "mat" (past the mat declared beside the grid), "board" (a wheel backs
    onto it), "no way on" (no forward route from where it ends)."""
    from etrobo_dsl.mechanisms.running.route import BEND_RADIUS_CELLS, STEP_CELLS

    radius = BEND_RADIUS_CELLS
    if radius * math.pi / 2.0 > limit + 1e-9:
        return None
    start = plan.n / 2.0
    best: tuple[tuple[float, ...], "_Found", tuple[float, float, float, float], int] | None = None
    for y_f, nxt, bend in _ways_in(plan, start):
        x_b = nxt
        while plan.straight_clear(nxt, x_b, y_f) and x_b <= plan.n:
            for y_n in plan.lateral:
                side = 1.0 if y_n > y_f else -1.0
                across = abs(y_n - y_f)
                refused = _refused(plan, quarter_poses(x_b, y_f, side, radius, across))
                tail = None if refused else plan.best(0, y_n, x_b, exit_y)
                if tail is None:
                    if why is not None:
                        why[refused or "no way on"] = why.get(refused or "no way on", 0) + 1
                    continue
                cost = (tail[0][0] + len(bend) + 1.0, tail[0][1] + abs(y_n - y_f), x_b)
                if best is None or cost < best[0]:
                    best = (cost, (tail[0], tail[1], bend + tail[2]), (x_b, y_f, y_n, side), len(bend))
            x_b += STEP_CELLS
    return None if best is None else (best[1], best[2], best[3])


def legs(plan: "_Plan", found: "_Found", move: tuple[float, float, float, float], lead: int,
         cell_mm: float) -> tuple["Leg", ...]:
    """The route's legs: the first ``lead`` bends of ``found`` and the straight to the
    back-out point, the manoeuvre (reverse quarter circle, straight across, forward
    quarter circle), then the forward route's bends from there to the exit line."""
    from etrobo_dsl.mechanisms.running.route import BEND_RADIUS_CELLS, Leg

    x_b, y_f, y_n, side = move
    bends = found[2]
    head = plan.legs(bends[:lead], cell_mm, to_x=x_b)
    r = BEND_RADIUS_CELLS * cell_mm
    turn = (Leg("back_arc", angle_deg=side * 90.0, radius_mm=r),
            Leg("straight", abs(y_n - y_f) * cell_mm),
            Leg("arc", angle_deg=-side * 90.0, radius_mm=r))
    return head + turn + plan.legs(bends[lead:], cell_mm, from_x=x_b)
