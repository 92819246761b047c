"""Route planning through the 4 x 4 obstacle grid (REQ01-06, unspecified area II).

Grid model (as the simulator's course files lay it out): columns follow each other
along the travel direction (column 0 nearest the entry), rows lie across it (row 0
leftmost, seen travelling in); one obstacle per column at the centre of cell
(column j, row layout[j]). Planning is in cell units: x along the travel direction
(0 = the entry side), y across from the left edge (row r's lane centre is r + 0.5);
the robot arrives on the line at the middle of the entry side (y = size / 2) and its
route starts ``approach`` before the entry side (default ``APPROACH_CELLS``; from 1.5
cells on there is room to move sideways before column 0). Positions are the rear
axle's; the body reaches ``overhang`` ahead of it and ``REAR_CELLS`` behind.

The seed's rules [interpreted, docs/facts.md "The seed's experiments"]:

* two obstacles in neighbouring columns at grid distance >= sqrt(5) can be passed
  between (:func:`passable`); closer ones cannot;
* a lateral position is chosen per column, in quarter cells (finer than the rows, so
  the robot side-steps only as far as the obstacle needs); the robot "moves sideways"
  before the obstacle that blocks its way: each change is an S-bend (two steady-circle
  arcs joined by a straight) placed as early as the body allows, and every pose of
  the body along the route must clear every obstacle;
* the exit line leaves the far side ``EXIT_OFFSET_CELLS`` to ``exit_side`` of its
  middle (as the L course lays it out): the route ends on it, at most ``EXIT_CELLS``
  past the last column; among the feasible routes the one with the fewest and then
  the smallest sideways moves wins;
* the route may start on a board before the area (the L course's barcode board,
  ``Board``): until a wheel has left the board's far end it must stay on the board,
  so the first sideways move is placed where no wheel drives off the board's side;
* when no route exists inside the grid and the strategy declares free mat beside it
  (``room_left``/``room_right``: how far beyond the grid's side the body may reach),
  the lanes extend onto that mat and the exit bend may turn up to
  ``EXIT_BEND_ANGLE_DEG`` (across the far side, then onto the exit line); every pose
  keeps the body's corners on the declared mat (a side without room keeps its lanes
  inside the grid); ``Route.beside`` says so;
* when no forward route exists and the strategy allows it (``back_out_mm``), a route
  that backs out of the dead end past column 0 and crosses to its other side
  (:mod:`route_backout`), inside the grid and then beside it;
* the first two columns are trusted (read first, least odometry drift); when no route
  exists the layout is taken as misread and column 1 is corrected first (the seed), by
  the fewest bit flips, then columns 3 and 2; ``Route.corrected`` says so.

The route is a tuple of legs in mm (:class:`Leg`): straights and steady-circle arcs
(angle + = right), driven by ``follow_route``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from math import pow as fpow  # x ** 2 is pow(x, 2.0): the same libm call, native when compiled
from typing import Final, Iterator, Mapping, Sequence

from etrobo_dsl.mechanisms.args import MechanismError, num, robot_value, value_arg
from etrobo_dsl.mechanisms.base import Action, Tick
from etrobo_dsl.mechanisms.running.common import Geometry, finish

#: docs/facts.md: area II is a 4 x 4 grid of 260 mm cells
GRID_SIZE: Final = 4
CELL_MM: Final = 260.0
#: assumption: obstacle footprint (the simulator's grid obstacles are squares this wide)
OBSTACLE_MM: Final = 100.0
#: clearance kept between the robot's body and an obstacle
MARGIN_MM: Final = 20.0
#: half the robot's width (rear wheels outside the tread), assumption
HALF_WIDTH_MM: Final = 95.0
#: the route starts this far before the entry side (start follow_route there)
APPROACH_CELLS: Final = 2.0
#: the body behind the rear axle (wheels and frame), in cells
REAR_CELLS: Final = 0.25
#: S-bend shape: arc radius (cells) and largest arc angle (deg)
BEND_RADIUS_CELLS: Final = 0.45
BEND_ANGLE_DEG: Final = 60.0
#: beside the grid: the exit bend's largest arc angle (deg); 90 deg drives across the
#: far side and turns onto the exit line, from a lane beside the grid to the exit line
EXIT_BEND_ANGLE_DEG: Final = 90.0
#: lateral positions the planner chooses from, across the grid (cells; 65 mm): finer
#: than the rows, so the robot can pass an obstacle with only the side-step it needs
LANE_STEP_CELLS: Final = 0.25
#: spacing of the poses checked along a bend (cells; 26 mm: the 20 mm margin covers
#: what the body sweeps between two of them)
POSE_STEP_CELLS: Final = 0.1
#: the largest sideways move between two columns (cells)
MAX_SIDESTEP_CELLS: Final = 1.5
#: resolution of the planner's bend placement (cells; 26 mm)
STEP_CELLS: Final = 0.1
#: the route runs this far past the last column before it ends
EXIT_CELLS: Final = 1.5
#: the exit line leaves the far side one cell to the side of its middle (L course)
EXIT_OFFSET_CELLS: Final = 1.0
#: a wheel on the start board keeps this far inside the board's side (mm): the
#: route's tracking error, not a measured number
BOARD_MARGIN_MM: Final = 8.0


@dataclass(frozen=True, slots=True)
class Board:
    """The board the route starts on, centred on the entry line: ``width_mm`` across,
    its far end ``gap_mm`` before the area's entry side; the robot's wheels: the third
    one (a trike's front wheel, a caster) ``wheelbase_mm`` ahead of the driven wheels'
    axle (negative: behind it), the driven ones ``tread_mm`` apart."""

    width_mm: float
    gap_mm: float
    wheelbase_mm: float = 170.0
    tread_mm: float = 150.0


@dataclass(frozen=True, slots=True)
class Leg:
    """One piece of a route: ``straight`` (length_mm) or ``arc`` (angle_deg, radius_mm)."""

    kind: str
    length_mm: float = 0.0
    angle_deg: float = 0.0
    radius_mm: float = 0.0


@dataclass(frozen=True, slots=True)
class Route:
    """A planned route: the legs, the lateral position (cells from the left edge) while
    passing each column, the layout planned for."""

    legs: tuple[Leg, ...]
    lanes: tuple[float, ...]
    layout: tuple[int, ...]
    corrected: bool = False
    cell_mm: float = CELL_MM

    @property
    def beside(self) -> bool:
        """Does the route pass a column beside the grid (on the mat next to it)?"""
        return any(not 0.5 <= y <= len(self.layout) - 0.5 for y in self.lanes)


def passable(a: tuple[float, float], b: tuple[float, float]) -> bool:
    """Seed: two obstacles at grid distance >= sqrt(5) can be passed between."""
    return fpow(a[0] - b[0], 2.0) + fpow(a[1] - b[1], 2.0) >= 5.0 - 1e-9


@lru_cache(maxsize=1024)  # pure; the route search asks for the same few shapes
def bend_shape(h: float, radius: float = BEND_RADIUS_CELLS,
               max_angle_deg: float = BEND_ANGLE_DEG) -> tuple[float, float, float]:
    """(angle_deg, straight, forward) of an S-bend moving ``|h|`` sideways.

    Two opposite arcs of ``radius`` turning ``angle`` each, joined by a straight:
    lateral = 2 r (1 - cos a) + L sin a, forward = 2 r sin a + L cos a.
    """
    h = abs(h)
    if h == 0.0:
        return 0.0, 0.0, 0.0
    a = math.radians(max_angle_deg)
    if 2.0 * radius * (1.0 - math.cos(a)) >= h:
        a = math.acos(1.0 - h / (2.0 * radius))
        straight = 0.0
    else:
        straight = (h - 2.0 * radius * (1.0 - math.cos(a))) / math.sin(a)
    return math.degrees(a), straight, 2.0 * radius * math.sin(a) + straight * math.cos(a)


#: a bend: (start, lateral before, lateral after, largest arc angle in deg)
_Bend = tuple[float, float, float, float]
#: a search answer: ((lane changes, sideways travel), lanes, bends)
_Found = tuple[tuple[float, float], tuple[float, ...], tuple[_Bend, ...]]


class _Shape:
    """One S-bend shape for :class:`_Plan`: its poses as (dx, dy, cos, sin) from its
    start (the one that last blocked it first), their box, how far forward it ends."""

    __slots__ = ("frames", "lo_x", "hi_x", "lo_y", "hi_y", "forward")

    def __init__(self, poses: list[tuple[float, float, float]], forward: float) -> None:
        self.frames = [(dx, dy, math.cos(hd), math.sin(hd)) for dx, dy, hd in poses]
        xs, ys = [p[0] for p in poses], [p[1] for p in poses]
        self.lo_x, self.hi_x, self.lo_y, self.hi_y = min(xs), max(xs), min(ys), max(ys)
        self.forward = forward


class _Plan:
    """Places the S-bends of lane sequences and checks the body clears every obstacle.

    Cell units throughout. ``room`` (left, right): how far beyond the grid's sides the
    body may reach (None: lanes inside the grid, no side check); ``exit_angle``: the
    exit bend's largest arc angle. The body is the rectangle from ``rear`` (``REAR_CELLS``) behind the rear
    axle to ``overhang`` ahead of it, ``HALF_WIDTH_MM`` each side; an obstacle is the
    circle round its square plus ``MARGIN_MM``. Each bend is placed as early as the
    previous one and the obstacles allow: sideways before the obstacle that blocks
    the lane, as soon as the body is past the one before.
    """

    def __init__(self, layout: Sequence[int], overhang: float,
                 approach: float = APPROACH_CELLS, board: Board | None = None,
                 rear: float = REAR_CELLS, room: tuple[float, float] | None = None,
                 exit_angle: float = BEND_ANGLE_DEG) -> None:
        self.layout = tuple(layout)
        self.room = room
        self.exit_angle = exit_angle
        self.rear = rear
        self.board = board
        self.approach = approach
        self.n = len(self.layout)
        self.front = overhang
        self.hw = HALF_WIDTH_MM / CELL_MM
        clear = (OBSTACLE_MM / 2.0 * math.sqrt(2.0) + MARGIN_MM) / CELL_MM
        self.clear2 = clear * clear
        body = math.hypot(max(overhang, rear), self.hw)
        self.reach = fpow(body + clear, 2.0)
        # the bounding circle's radius, a little more: the box test only ever says "maybe"
        self._reach_r = math.sqrt(self.reach) + 1e-6
        self.side = self.hw + clear  # closest lateral distance that passes an obstacle
        self._bends: dict[tuple[float, float], list[tuple[float, float, float]]] = {}
        self.centres = [(j + 0.5, row + 0.5) for j, row in enumerate(self.layout)]
        lo, hi = 0.5, self.n - 0.5
        if room is not None:  # lanes onto the mat beside the grid, the body on it
            while lo - LANE_STEP_CELLS - self.hw >= -room[0] - 1e-9:
                lo -= LANE_STEP_CELLS
            while hi + LANE_STEP_CELLS + self.hw <= self.n + room[1] + 1e-9:
                hi += LANE_STEP_CELLS
        self.lateral = tuple(lo + LANE_STEP_CELLS * i
                             for i in range(int(round((hi - lo) / LANE_STEP_CELLS)) + 1))
        self._memo: dict[tuple[int, float, float], _Found | None] = {}
        # the search asks the same pure questions many times: answers kept per plan
        self._straight: dict[tuple[float, float, float], bool] = {}
        self._bend: dict[tuple[float, float, float, float], bool] = {}
        self._shapes: dict[tuple[float, float, float], _Shape] = {}
        if board is not None:  # the wheels (cells from the rear axle) and the board's end
            self._wheels = tuple((ahead / CELL_MM, left / CELL_MM) for ahead, left in (
                (board.wheelbase_mm, 0.0), (0.0, board.tread_mm / 2.0), (0.0, -board.tread_mm / 2.0)))
            self._end = -board.gap_mm / CELL_MM
            self._half = (board.width_mm / 2.0 - BOARD_MARGIN_MM) / CELL_MM
            # a rear axle this far along has every wheel past the board's end
            self._past = self._end + max(math.hypot(a, l) for a, l in self._wheels) + 1e-6

    def off_board(self, x: float, y: float, h: float) -> bool:
        """Does a wheel at rear-axle pose (x, y, h) leave the start board by its side?"""
        if self.board is None or x >= self._past:
            return False
        return self._off_board(x, y, math.cos(h), math.sin(h))

    def _off_board(self, x: float, y: float, c: float, s: float) -> bool:
        """:meth:`off_board` for a heading given by its cosine and sine, board known."""
        end, mid, half = self._end, self.n / 2.0, self._half
        for a, l in self._wheels:
            wx, wy = x + a * c - l * s, y + a * s + l * c
            if wx < end and abs(wy - mid) > half + 1e-9:
                return True
        return False

    def outside(self, x: float, y: float, h: float) -> bool:
        """Does a corner of the body at (x, y, h) reach past the mat declared beside the
        grid? Only a side with room is checked: on a side without, the lanes stay
        inside the grid and a bend's corners may swing past its edge, as without room."""
        if self.room is None:
            return False
        lo = -self.room[0] - 1e-9 if self.room[0] > 0.0 else -math.inf
        hi = self.n + self.room[1] + 1e-9 if self.room[1] > 0.0 else math.inf
        return self.corner_beyond(y, h, lo, hi)

    def corner_beyond(self, y: float, h: float, lo: float, hi: float) -> bool:
        """Does a corner of the body with its rear axle at lateral ``y``, heading ``h``,
        lie outside lateral ``lo`` .. ``hi``?"""
        c, s = math.cos(h), math.sin(h)
        for a in (-self.rear, self.front):
            for l in (-self.hw, self.hw):
                if not lo <= y + a * s + l * c <= hi:
                    return True
        return False

    def hits(self, x: float, y: float, h: float) -> bool:
        """Does the body at rear-axle pose (x, y, heading h rad, + right) touch an obstacle?"""
        return self._hits(x, y, math.cos(h), math.sin(h), self.centres)

    def _hits(self, x: float, y: float, c: float, s: float,
              centres: Sequence[tuple[float, float]]) -> bool:
        """:meth:`hits` for a heading given by its cosine and sine, against ``centres``."""
        reach, rear, front, hw = self.reach, self.rear, self.front, self.hw
        for ox, oy in centres:
            dx, dy = ox - x, oy - y
            if dx * dx + dy * dy > reach:
                continue  # outside the body's bounding circle
            ax, ay = dx * c + dy * s, -dx * s + dy * c  # obstacle in the body frame
            px = -rear if ax < -rear else (front if ax > front else ax)
            py = -hw if ay < -hw else (hw if ay > hw else ay)
            if fpow(ax - px, 2.0) + fpow(ay - py, 2.0) < self.clear2:
                return True
        return False

    def bend_blocked(self, x0: float, y0: float, y1: float, angle: float = BEND_ANGLE_DEG) -> bool:
        """Does a pose along the S-bend from (x0, y0) to lateral y1 touch an obstacle or
        put a wheel off the board's side (:meth:`hits`, :meth:`off_board` at each pose)?

        The same answer as asking every pose, with less work: the bend's poses lie in a
        box (kept per shape with each pose's cosine and sine), so only the obstacles
        whose bounding circle can reach that box are asked about, the board only for
        poses before its end, and first the pose that blocked this shape last."""
        return self._bend_blocked(x0, y0, self._shape(y0, y1, angle))

    def _bend_blocked(self, x0: float, y0: float, shape: _Shape) -> bool:
        """:meth:`bend_blocked` for the bend's shape, already looked up."""
        r = self._reach_r
        lo_x, hi_x = x0 + shape.lo_x - r, x0 + shape.hi_x + r
        lo_y, hi_y = y0 + shape.lo_y - r, y0 + shape.hi_y + r
        near = [p for p in self.centres if lo_x <= p[0] <= hi_x and lo_y <= p[1] <= hi_y]
        board = self.board is not None and x0 + shape.lo_x < self._past + 1e-6
        if not near and not board:
            return False
        past = self._past if board else -math.inf
        frames = shape.frames
        for i, (dx, dy, c, s) in enumerate(frames):
            x, y = x0 + dx, y0 + dy
            if (near and self._hits(x, y, c, s, near)) or (x < past and self._off_board(x, y, c, s)):
                if i:  # neighbouring candidates are mostly blocked by the same pose: ask it first
                    frames.insert(0, frames.pop(i))
                return True
        return False

    def _shape(self, y0: float, y1: float, angle: float = BEND_ANGLE_DEG) -> "_Shape":
        """The S-bend from lateral y0 to y1 (arcs of at most ``angle``), kept per
        (y0, y1, angle)."""
        key = (y0, y1, angle)
        found = self._shapes.get(key)
        if found is None:
            found = self._shapes[key] = _Shape(self.bend_poses(y1 - y0, angle),
                                               bend_shape(y1 - y0, max_angle_deg=angle)[2])
        return found

    def bend_poses(self, h: float, max_angle: float = BEND_ANGLE_DEG) -> list[tuple[float, float, float]]:
        """Rear-axle poses along an S-bend moving ``h`` sideways, relative to its start."""
        key = (round(h, 9), max_angle)
        poses = self._bends.get(key)
        if poses is None:
            angle, straight, _ = bend_shape(h, max_angle_deg=max_angle)
            sign = 1.0 if h > 0 else -1.0
            r, a = BEND_RADIUS_CELLS, math.radians(angle)
            x = y = hd = 0.0
            poses = []
            for length, k in ((r * a, sign / r), (straight, 0.0), (r * a, -sign / r)):
                m = max(1, int(length / POSE_STEP_CELLS))
                ds = length / m
                for _ in range(m):
                    x += ds * math.cos(hd + k * ds / 2.0)
                    y += ds * math.sin(hd + k * ds / 2.0)
                    hd += k * ds
                    poses.append((x, y, hd))
            self._bends[key] = poses
        return poses

    def straight_clear(self, x0: float, x1: float, y: float) -> bool:
        """The body driving straight along lateral ``y`` from x0 to x1 touches nothing.

        Exact for the swept rectangle: an obstacle circle at lateral excess e beyond
        the body's side reaches m = sqrt(clear^2 - e^2) past its ends.
        """
        key = (x0, x1, y)
        known = self._straight.get(key)
        if known is None:
            known = self._straight[key] = self._straight_clear(x0, x1, y)
        return known

    def _straight_clear(self, x0: float, x1: float, y: float) -> bool:
        if self.off_board(x0, y, 0.0):
            return False  # a lane off the middle while a wheel is still on the board
        return self.blocker(x0, x1, y) is None

    def blocker(self, x0: float, x1: float, y: float) -> int | None:
        """The first column whose obstacle the body driving straight along lateral ``y``
        from x0 to x1 would touch, or None."""
        hw, c2 = self.hw, self.clear2
        for j, (ox, oy) in enumerate(self.centres):
            e = abs(oy - y) - hw
            e = e if e > 0.0 else 0.0
            if e * e >= c2:
                continue
            m = math.sqrt(c2 - e * e)
            if x0 - self.rear - m < ox < x1 + self.front + m:
                return j
        return None

    def bend_clear(self, x0: float, y0: float, y1: float, until: float,
                   angle: float = BEND_ANGLE_DEG) -> bool:
        """The S-bend (arcs of at most ``angle``) from (x0, y0) to lateral y1 and the
        straight after it along y1 up to x = ``until`` are clear (the straight before
        it is :meth:`place`'s to check, once per start)."""
        return self._bend_clear(x0, y0, y1, until, angle, self._shape(y0, y1, angle))

    def _bend_clear(self, x0: float, y0: float, y1: float, until: float, angle: float,
                    shape: _Shape) -> bool:
        """:meth:`bend_clear` for the bend's shape, already looked up."""
        key = (x0, y0, y1, angle)
        clear = self._bend.get(key)
        if clear is None:
            clear = self._bend[key] = not self._bend_blocked(x0, y0, shape) and not (
                self.room is not None and any(self.outside(x0 + dx, y0 + dy, h)
                                              for dx, dy, h in self.bend_poses(y1 - y0, angle)))
        if not clear:
            return False
        end = x0 + shape.forward
        return end >= until or self.straight_clear(end, until, y1)

    def place(self, earliest: float, y0: float, y1: float, limit: float,
              angle: float = BEND_ANGLE_DEG) -> float | None:
        """The earliest clear start for a bend y0 -> y1 at or after ``earliest``.

        The straight along y0 from ``earliest`` to each start is checked as
        :meth:`straight_clear` does, with the obstacles it could reach found once: those
        beside the lane (lateral excess e below the clearance) not behind ``earliest``,
        each with its reach m past the body's ends; a start x is blocked when one of
        them lies before x + front + m (the same expressions as :meth:`blocker`)."""
        if earliest > limit:
            return None
        if self.off_board(earliest, y0, 0.0):
            return None  # a lane off the middle while a wheel is still on the board
        hw, c2, front = self.hw, self.clear2, self.front
        behind = earliest - self.rear
        ahead: list[tuple[float, float]] = []
        for ox, oy in self.centres:
            e = abs(oy - y0) - hw
            e = e if e > 0.0 else 0.0
            if e * e >= c2:
                continue
            m = math.sqrt(c2 - e * e)
            if behind - m < ox:
                ahead.append((ox, m))
        shape = self._shape(y0, y1, angle)
        x = earliest
        while x <= limit:
            for ox, m in ahead:
                if ox < x + front + m:
                    return None  # blocked before the bend: starting later cannot help
            if self._bend_clear(x, y0, y1, limit, angle, shape):
                return x
            x += STEP_CELLS
        return None

    def moves(self, k: int, y: float, earliest: float, exit_y: float,
              why: list[tuple[object, ...]] | None = None
              ) -> Iterator[tuple[float, float, tuple[_Bend, ...]]]:
        """The clear ways past column ``k`` (``k == n``: onto the exit line) from lateral
        ``y``, its body free from ``earliest`` on: (lateral, next earliest, bends).
        ``why`` collects the ways refused: ("beside", side), ("between", k - 1, k),
        ("blocked", lane, column or None: the board), ("side-step", from, to),
        ("exit late",), ("exit blocked",)."""
        n = self.n
        note = why.append if why is not None else (lambda _reason: None)
        if k < n:  # positions that can pass column k's obstacle at all, within reach
            oy = self.centres[k][1]
            targets = tuple(v for v in self.lateral if abs(v - oy) >= self.side
                            and abs(v - y) <= MAX_SIDESTEP_CELLS)
            if oy - self.side < self.lateral[0] - 1e-9:
                note(("beside", "left"))
            if oy + self.side > self.lateral[-1] + 1e-9:
                note(("beside", "right"))
        else:
            targets = (exit_y,)
        bend: tuple[_Bend, ...]
        for y1 in targets:
            if 1 <= k < n and y1 != y:
                a, b = self.centres[k - 1], self.centres[k]
                if (y - a[1]) * (y1 - b[1]) < 0 and not passable(a, b):
                    note(("between", k - 1, k))  # closer than sqrt(5)
                    continue
            if y1 == y:
                if k < n and not self.straight_clear(earliest, k + 0.5, y):
                    note(("blocked", y, self.blocker(earliest, k + 0.5, y)))
                    continue
                nxt, bend = earliest, ()
            else:
                angle = BEND_ANGLE_DEG if k < n else self.exit_angle
                start = self.place(earliest, y, y1, k + 0.5 if k < n else n + 1.0, angle)
                if start is None:
                    note(("side-step", y, y1))
                    continue
                nxt = start + bend_shape(y1 - y, max_angle_deg=angle)[2]
                if k == n and nxt > n + EXIT_CELLS + 1e-9:
                    note(("exit late",))  # on the exit line within EXIT_CELLS of the far side
                    continue
                bend = ((start, y, y1, angle),)
            if k == n and self.hits(n + EXIT_CELLS, y1, 0.0):
                note(("exit blocked",))
                continue
            yield y1, nxt, bend

    def best(self, k: int, y: float, earliest: float, exit_y: float
             ) -> _Found | None:
        """Cheapest (cost, lateral positions, bends) from transition ``k`` on, or None."""
        key = (k, y, round(earliest, 6))
        if key in self._memo:
            return self._memo[key]
        result = None
        for y1, nxt, bend in self.moves(k, y, earliest, exit_y):
            if k < self.n:
                tail = self.best(k + 1, y1, nxt, exit_y)
                if tail is None:
                    continue
                cost = (tail[0][0] + len(bend), tail[0][1] + abs(y1 - y))
                cand = (cost, (y1,) + tail[1], bend + tail[2])
            else:
                cand = ((float(len(bend)), abs(y1 - y)), (), bend)
            if result is None or cand[0] < result[0]:
                result = cand
        self._memo[key] = result
        return result

    def legs(self, bends: Sequence[_Bend], cell_mm: float, from_x: float | None = None,
             to_x: float | None = None) -> tuple[Leg, ...]:
        """The legs of ``bends`` from ``from_x`` (default: the route's start) to
        ``to_x`` (default: past the last column, on the exit line)."""
        legs: list[Leg] = []
        x = -self.approach if from_x is None else from_x
        for start, y0, y1, max_angle in bends:
            if start > x + 1e-9:
                legs.append(Leg("straight", (start - x) * cell_mm))
            angle, straight, forward = bend_shape(y1 - y0, max_angle_deg=max_angle)
            sign = 1.0 if y1 > y0 else -1.0  # y grows to the right; + angle = right
            r = BEND_RADIUS_CELLS * cell_mm
            legs.append(Leg("arc", angle_deg=sign * angle, radius_mm=r))
            if straight > 0.0:
                legs.append(Leg("straight", straight * cell_mm))
            legs.append(Leg("arc", angle_deg=-sign * angle, radius_mm=r))
            x = start + forward
        end = self.n + EXIT_CELLS if to_x is None else to_x
        if end > x:
            legs.append(Leg("straight", (end - x) * cell_mm))
        return tuple(legs)


def _best(layout: Sequence[int], exit_y: float, overhang: float, approach: float,
          board: Board | None = None, rear: float = REAR_CELLS,
          room: tuple[float, float] | None = None) -> Route | None:
    """Inside the grid first; with ``room`` (cells beside its sides), then beside it."""
    plan = _Plan(layout, overhang, approach, board, rear)
    found = plan.best(0, plan.n / 2.0, -approach, exit_y)
    if found is None and room is not None and max(room) > 0.0:
        plan = _Plan(layout, overhang, approach, board, rear, room, EXIT_BEND_ANGLE_DEG)
        found = plan.best(0, plan.n / 2.0, -approach, exit_y)
    if found is None:
        return None
    return Route(plan.legs(found[2], CELL_MM), found[1], tuple(layout))


def _backed(layout: tuple[int, ...], exit_y: float, overhang: float, approach: float,
            board: Board | None, rear: float, room: tuple[float, float], limit: float) -> Route | None:
    """A route with a back-out (:func:`route_backout.back_out`), inside the grid first,
    then, with room declared, beside it."""
    from etrobo_dsl.mechanisms.running import route_backout

    sides: list[tuple[float, float] | None] = [None]
    if max(room) > 0.0:
        sides.append(room)
    for side in sides:
        plan = _Plan(layout, overhang, approach, board, rear, side,
                     BEND_ANGLE_DEG if side is None else EXIT_BEND_ANGLE_DEG)
        got = route_backout.back_out(plan, exit_y, limit)
        if got is not None:
            found, move, lead = got
            return Route(route_backout.legs(plan, found, move, lead, CELL_MM), found[1], layout)
    return None


def _corrections(layout: tuple[int, ...]) -> list[tuple[int, ...]]:
    """Alternative layouts: column 1 first (seed), then 3, then 2; fewest bit flips first."""
    out: list[tuple[int, ...]] = []
    for col in (1, 3, 2):
        if col >= len(layout):
            continue
        rows = sorted((r for r in range(GRID_SIZE) if r != layout[col]),
                      key=lambda r: (bin(r ^ layout[col]).count("1"), r))
        out += [layout[:col] + (r,) + layout[col + 1:] for r in rows]
    return out


#: routes this process has planned, by every argument of :func:`plan_route` (a
#: Route is immutable): a trials worker meets the same layouts again and again, 256
#: on a 4 x 4 grid, and a search takes tens of milliseconds
_PLANNED: dict[tuple[tuple[int, ...], str, float, float, Board | None, float, float, float, float], Route] = {}
#: most routes kept (a few hundred bytes each)
_PLANNED_MAX = 1024


def plan_route(layout: Sequence[int], exit_side: str = "right", overhang_mm: float = 250.0,
               approach_mm: float = APPROACH_CELLS * CELL_MM, board: Board | None = None,
               rear_mm: float = REAR_CELLS * CELL_MM, room_left_mm: float = 0.0,
               room_right_mm: float = 0.0, back_out_mm: float = 0.0) -> Route:
    """The route through the grid for ``layout`` (a row per column), starting
    ``approach_mm`` before the entry side, on ``board`` when given; the body reaches
    ``overhang_mm`` ahead of the axle and ``rear_mm`` behind it; when no route exists
    inside the grid it may reach ``room_left_mm``/``room_right_mm`` beyond its sides;
    when no forward route exists at all, it may reverse up to ``back_out_mm`` once
    (:mod:`route_backout`). Planned once per process for the same arguments."""
    lay = tuple(int(v) for v in layout)
    key = (lay, exit_side, float(overhang_mm), float(approach_mm), board, float(rear_mm),
           float(room_left_mm), float(room_right_mm), float(back_out_mm))
    known = _PLANNED.get(key)
    if known is None:
        known = _search(lay, exit_side, overhang_mm, approach_mm, board, rear_mm, room_left_mm,
                        room_right_mm, back_out_mm)
        if len(_PLANNED) >= _PLANNED_MAX:
            _PLANNED.pop(next(iter(_PLANNED)))
        _PLANNED[key] = known
    return known


def _search(lay: tuple[int, ...], exit_side: str, overhang_mm: float, approach_mm: float,
            board: Board | None, rear_mm: float, room_left_mm: float, room_right_mm: float,
            back_out_mm: float = 0.0) -> Route:
    """:func:`plan_route`'s search (not cached)."""
    n = len(lay)
    exit_y = n / 2.0 + (EXIT_OFFSET_CELLS if exit_side == "right" else -EXIT_OFFSET_CELLS)
    overhang = overhang_mm / CELL_MM
    approach = approach_mm / CELL_MM
    rear = rear_mm / CELL_MM
    room = (room_left_mm / CELL_MM, room_right_mm / CELL_MM)
    route = _best(lay, exit_y, overhang, approach, board, rear, room)
    if route is not None:
        return route
    if back_out_mm > 0.0:
        route = _backed(lay, exit_y, overhang, approach, board, rear, room, back_out_mm / CELL_MM)
        if route is not None:
            return route
    for alt in _corrections(lay):
        route = _best(alt, exit_y, overhang, approach, board, rear, room)
        if route is not None:
            return Route(route.legs, route.lanes, alt, corrected=True)
    # nothing passes: go straight along the middle and let the contact escape act
    return Route((Leg("straight", (approach + n + EXIT_CELLS) * CELL_MM),), (), lay, True)


class PlanRoute(Action):
    """``plan_route(layout, exit_side, approach, board_width, board_gap, room_left,
    room_right, back_out) -> route``; completes at once."""

    __slots__ = ("args", "exit_side", "overhang_mm", "approach_mm", "board", "rear_mm", "room_mm",
                 "back_out_mm")

    def __init__(self, args: Mapping[str, object], robot: Mapping[str, float]) -> None:
        self.args = args  # the layout is produced by an earlier state: read it at start
        self.exit_side = str(args.get("exit_side") or "right")
        self.approach_mm = num(args, "approach", APPROACH_CELLS * CELL_MM)
        # the body's front: the light sensor, plus a bumper margin
        geo = Geometry(robot)
        self.overhang_mm = geo.light_ahead + 20.0
        # behind the axle: the trike's wheels and frame, or a trailing caster plus a margin
        self.rear_mm = max(REAR_CELLS * CELL_MM, -geo.third_wheel + 20.0)
        width = num(args, "board_width", 0.0)
        self.board = (Board(width, num(args, "board_gap", 0.0), geo.third_wheel, geo.tread)
                      if width > 0.0 else None)
        self.room_mm = (num(args, "room_left", 0.0), num(args, "room_right", 0.0))
        self.back_out_mm = num(args, "back_out", 0.0)

    def start(self, tick: Tick) -> None:
        layout = value_arg(self.args, "layout")
        if not isinstance(layout, (tuple, list)):
            raise MechanismError(f"plan_route: no layout to plan from (got {layout!r})",
                                 hint="read the barcode first: read_barcode() -> layout")
        self.result = plan_route(layout, self.exit_side, self.overhang_mm, self.approach_mm,
                                 self.board, self.rear_mm, *self.room_mm, self.back_out_mm)
        finish(self, tick)

    def step(self, tick: Tick) -> None:
        finish(self, tick)
