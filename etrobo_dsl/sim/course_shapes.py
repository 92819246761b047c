"""Checks across the entries of a course file: unique names, boards that are real shapes
and do not overlap (a wheel on two boards at once would have no height)."""

from __future__ import annotations

import math
from typing import Sequence

from etrobo_dsl.sim.course import Board, Poly
from etrobo_dsl.sim.course_io import MAX_BOARDS, Node
from etrobo_dsl.sim.geometry import bbox, point_in_polygon, segments_cross

#: mm² below which a board's outline has no area to stand on
MIN_BOARD_AREA_MM2 = 1.0


def check_unique(root: Node, key: str, names: Sequence[str]) -> None:
    """Every entry of ``key`` has its own name (they are looked up by name)."""
    seen: dict[str, int] = {}
    for i, name in enumerate(names):
        if name in seen:
            root.fail(f"{key}[{i}] has the name {name!r} of {key}[{seen[name]}]", key,
                      hint="give each one its own name")
        seen[name] = i


def _area(poly: Poly) -> float:
    n = len(poly)
    return sum(poly[i][0] * poly[(i + 1) % n][1] - poly[(i + 1) % n][0] * poly[i][1] for i in range(n)) / 2


def _edges(poly: Poly) -> list[tuple[float, float, float, float]]:
    n = len(poly)
    return [(*poly[i], *poly[(i + 1) % n]) for i in range(n)]


def _self_crossing(poly: Poly) -> tuple[int, int] | None:
    edges = _edges(poly)
    n = len(edges)
    for i in range(n):
        for j in range(i + 2, n):
            if i == 0 and j == n - 1:
                continue  # neighbours through the closing point
            if segments_cross(*edges[i], *edges[j]):
                return i, j
    return None


def _inside(point: tuple[float, float], poly: Poly) -> bool:
    """Strictly inside: points on (or within a micrometre of) the outline do not count."""
    x, y = point
    for ax, ay, bx, by in _edges(poly):
        ex, ey = bx - ax, by - ay
        ll = ex * ex + ey * ey
        t = 0.0 if ll == 0 else max(0.0, min(1.0, ((x - ax) * ex + (y - ay) * ey) / ll))
        if math.hypot(ax + t * ex - x, ay + t * ey - y) < 1e-3:
            return False
    return point_in_polygon(x, y, poly)


def _centre(poly: Poly) -> tuple[float, float]:
    """A point inside a triangle of the outline (inside the polygon for a convex one)."""
    return ((poly[0][0] + poly[1][0] + poly[2][0]) / 3, (poly[0][1] + poly[1][1] + poly[2][1]) / 3)


def _overlap(a: Poly, b: Poly) -> bool:
    """The two outlines share area (touching edges or corners do not count)."""
    (ax0, ay0, ax1, ay1), (bx0, by0, bx1, by1) = bbox(a), bbox(b)
    if ax1 <= bx0 or bx1 <= ax0 or ay1 <= by0 or by1 <= ay0:
        return False  # apart (or touching) boxes: no shared area
    for e in _edges(a):
        for f in _edges(b):
            if segments_cross(*e, *f):
                return True
    return (any(_inside(p, b) for p in a) or any(_inside(p, a) for p in b)
            or _inside(_centre(a), b) or _inside(_centre(b), a))


def check_boards(root: Node, boards: Sequence[Board]) -> None:
    """Boards have unique names, an outline with area that does not cross itself, and
    do not overlap each other."""
    check_unique(root, "boards", [b.name for b in boards])
    if len(boards) > MAX_BOARDS:
        root.fail(f"{len(boards)} boards; the limit is {MAX_BOARDS}", "boards")
    for i, board in enumerate(boards):
        where = f"boards[{i}] ({board.name!r})"
        if abs(_area(board.polygon)) < MIN_BOARD_AREA_MM2:
            root.fail(f"{where} has no area: its points lie on one line or on one spot", "boards")
        crossing = _self_crossing(board.polygon)
        if crossing is not None:
            root.fail(f"{where}: edges {crossing[0]} and {crossing[1]} cross each other", "boards",
                      hint="list the points in order round the outline")
    for i, a in enumerate(boards):
        for j in range(i + 1, len(boards)):
            if _overlap(a.polygon, boards[j].polygon):
                root.fail(f"boards[{i}] ({a.name!r}) and boards[{j}] ({boards[j].name!r}) overlap", "boards",
                          hint="a wheel stands on one board at a time: move or shrink one of them")
