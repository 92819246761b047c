"""Height zones (raised boards) and the coarse zone grid that keeps the hot loop lean.

A board is a polygon grown by half a tyre width: a wheel counts as on the board while
its contact patch overlaps it (so the double bridge's 20 mm gap is straddled, not
fallen into). Which edge a wheel crosses decides what happens (see ``Simulator``):
up a climb edge only when the climbing conditions hold, otherwise blocked; down a
descent edge freely; off any other edge: a fall.
"""

from __future__ import annotations

from typing import Sequence

from etrobo_dsl.sim.course import Course
from etrobo_dsl.sim.geometry import (bbox, crossed_edge, nearest_edge, offset_polygon,
                                     point_in_polygon)

ZONE_MM = 250.0  # physics.step inlines Zones.at with 1 / ZONE_MM = 0.004
Z_BOARD, Z_OBSTACLE, Z_TRACK, Z_GATE, Z_SPACE = 1, 2, 4, 8, 16


class Terrain:
    def __init__(self, course: Course, wheel_width_mm: float) -> None:
        self.boards = course.boards
        self.names = tuple(b.name for b in course.boards)
        self.grown = tuple(offset_polygon(b.polygon, wheel_width_mm / 2) for b in course.boards)
        self.bboxes = tuple(bbox(g) for g in self.grown)

    def board_at(self, x: float, y: float) -> int:
        """Index of the board under the point, or -1 for the mat."""
        for i, (x0, y0, x1, y1) in enumerate(self.bboxes):
            if x0 <= x <= x1 and y0 <= y <= y1 and point_in_polygon(x, y, self.grown[i]):
                return i
        return -1

    def near_board(self, x: float, y: float, reach: float) -> bool:
        """Could a point within ``reach`` of (x, y) be on a board? (its bounding box)"""
        for x0, y0, x1, y1 in self.bboxes:
            if x0 - reach <= x <= x1 + reach and y0 - reach <= y <= y1 + reach:
                return True
        return False

    def wheel_boards(self, levels: Sequence[int]) -> tuple[str, str, str]:
        """Names of the boards under the front, rear-left and rear-right wheel, given their
        :meth:`board_at` indices ("" = the mat)."""
        front, left, right = (self.names[i] if i >= 0 else "" for i in levels)
        return front, left, right

    def edge(self, i: int, ax: float, ay: float, bx: float, by: float) -> int:
        """The edge of board ``i`` the move A→B crosses (nearest edge to B as a fallback)."""
        e = crossed_edge(ax, ay, bx, by, self.grown[i])
        return e if e >= 0 else nearest_edge(bx, by, self.grown[i])


class Zones:
    """A coarse grid: for each 250 mm cell, a bit mask of what the robot could meet there."""

    def __init__(self, course: Course, reach_mm: float) -> None:
        w, h = course.mat_mm
        self.nx = int(w // ZONE_MM) + 3
        self.ny = int(h // ZONE_MM) + 3
        self.cells = bytearray(self.nx * self.ny)
        for b in course.boards:
            self._mark(bbox(b.polygon, reach_mm), Z_BOARD)
        for o in course.all_obstacles():
            self._mark(bbox(o.polygon, reach_mm), Z_OBSTACLE)
        if course.train is not None:
            self._mark(bbox(course.train.track, reach_mm + course.train.width_mm), Z_TRACK)
        for g in course.gates:
            self._mark(bbox((g.a, g.b), 60.0), Z_GATE)
        for s in course.sections:
            for gate in (s.entry, s.exit):
                if gate is not None:
                    self._mark(bbox((gate.a, gate.b), 60.0), Z_GATE)
        for poly in course.parking.values():
            self._mark(bbox(poly, 60.0), Z_SPACE)

    def _mark(self, box: tuple[float, float, float, float], bit: int) -> None:
        x0, y0, x1, y1 = box
        for iy in range(max(0, int(y0 // ZONE_MM) + 1), min(self.ny, int(y1 // ZONE_MM) + 2)):
            for ix in range(max(0, int(x0 // ZONE_MM) + 1), min(self.nx, int(x1 // ZONE_MM) + 2)):
                self.cells[iy * self.nx + ix] |= bit

    def at(self, x: float, y: float) -> int:
        ix = int(x // ZONE_MM) + 1
        iy = int(y // ZONE_MM) + 1
        if 0 <= ix < self.nx and 0 <= iy < self.ny:
            return self.cells[iy * self.nx + ix]
        return 0
