"""Plane geometry for courses: line paths built from straights and arcs, local frames.

Course frame: x to the right, y up (mm), origin at the mat's bottom-left corner;
headings are counter-clockwise from +x in degrees (the mathematical convention).
Arcs name their direction explicitly (``left_deg`` / ``right_deg``) so no sign
convention is needed in course files.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class Pose:
    """A point and a heading in the course frame."""

    x_mm: float
    y_mm: float
    heading_deg: float

    def local(self, ahead_mm: float, left_mm: float, heading_deg: float = 0.0) -> "Pose":
        """The pose ``ahead_mm`` forward and ``left_mm`` to the left of this one."""
        h = math.radians(self.heading_deg)
        c, s = math.cos(h), math.sin(h)
        return Pose(self.x_mm + c * ahead_mm - s * left_mm,
                    self.y_mm + s * ahead_mm + c * left_mm,
                    self.heading_deg + heading_deg)

    def point(self, ahead_mm: float, left_mm: float) -> tuple[float, float]:
        p = self.local(ahead_mm, left_mm)
        return (p.x_mm, p.y_mm)


@dataclass(frozen=True)
class Piece:
    """One segment of a line path. ``kind`` is 'straight', 'arc' or 'gap' (not drawn).

    ``curvature`` is 1/radius, + = left; ``shift_mm`` is the sideways jump of a gap.
    """

    kind: str
    length_mm: float
    curvature: float = 0.0
    shift_mm: float = 0.0


class LinePath:
    """A line built from pieces, with its course distance ``s`` from the line start."""

    def __init__(self, name: str, start: Pose, pieces: tuple[Piece, ...], width_mm: float) -> None:
        self.name = name
        self.start = start
        self.pieces = pieces
        self.width_mm = width_mm
        self._starts: list[tuple[float, Pose]] = []
        pose, s = start, 0.0
        for piece in pieces:
            self._starts.append((s, pose))
            pose = _advance(pose, piece, piece.length_mm)
            s += piece.length_mm
        self.length_mm = s
        self.end = pose

    def pose_at(self, s_mm: float) -> Pose:
        """Pose on the line at course distance ``s_mm`` (extrapolated straight past the ends)."""
        if s_mm <= 0.0 or not self.pieces:
            return self.start.local(s_mm, 0.0)
        for (s0, pose), piece in zip(self._starts, self.pieces):
            if s_mm <= s0 + piece.length_mm:
                return _advance(pose, piece, s_mm - s0)
        return self.end.local(s_mm - self.length_mm, 0.0)

    def points(self, step_mm: float = 1.0) -> tuple[list[tuple[float, float]], list[float]]:
        """Points of the drawn pieces every ``step_mm`` and their course distances, as
        lists (no numpy: the simulator's course distance needs only these)."""
        pts: list[tuple[float, float]] = []
        ss: list[float] = []
        for (s0, pose), piece in zip(self._starts, self.pieces):
            if piece.kind == "gap":
                continue
            n = max(1, int(math.ceil(piece.length_mm / step_mm)))
            for i in range(n + 1):
                d = piece.length_mm * i / n
                p = _advance(pose, piece, d)
                pts.append((p.x_mm, p.y_mm))
                ss.append(s0 + d)
        return pts, ss

    def samples(self, step_mm: float = 1.0) -> tuple[Any, Any]:
        """:meth:`points` as numpy arrays, ``(n, 2)`` and ``(n,)`` (for drawing)."""
        import numpy as np

        pts, ss = self.points(step_mm)
        if not pts:
            return np.zeros((0, 2)), np.zeros(0)
        return np.asarray(pts, dtype=float), np.asarray(ss, dtype=float)


def _advance(pose: Pose, piece: Piece, d: float) -> Pose:
    """Pose after travelling ``d`` mm along ``piece`` from ``pose``."""
    if piece.kind == "gap":
        frac = d / piece.length_mm if piece.length_mm > 0 else 1.0
        return pose.local(d, piece.shift_mm * frac)
    if piece.curvature == 0.0:
        return pose.local(d, 0.0)
    k = piece.curvature
    dth = d * k
    r = 1.0 / k
    # chord in the local frame of the start pose
    ahead = r * math.sin(dth)
    left = r * (1.0 - math.cos(dth))
    return pose.local(ahead, left, math.degrees(dth))


def point_in_polygon(x: float, y: float, poly: tuple[tuple[float, float], ...]) -> bool:
    """Even-odd rule."""
    inside = False
    n = len(poly)
    j = n - 1
    for i in range(n):
        xi, yi = poly[i]
        xj, yj = poly[j]
        if (yi > y) != (yj > y) and x < (xj - xi) * (y - yi) / (yj - yi) + xi:
            inside = not inside
        j = i
    return inside


def segments_cross(ax: float, ay: float, bx: float, by: float,
                   cx: float, cy: float, dx: float, dy: float) -> bool:
    """True when segment AB properly crosses segment CD."""
    d1 = (dx - cx) * (ay - cy) - (dy - cy) * (ax - cx)
    d2 = (dx - cx) * (by - cy) - (dy - cy) * (bx - cx)
    if (d1 > 0) == (d2 > 0) or d1 == d2:
        return False
    d3 = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)
    d4 = (bx - ax) * (dy - ay) - (by - ay) * (dx - ax)
    return (d3 > 0) != (d4 > 0)


def crossed_edge(ax: float, ay: float, bx: float, by: float,
                 poly: tuple[tuple[float, float], ...]) -> int:
    """Index of the polygon edge (poly[i] → poly[i+1]) that segment AB crosses, or -1.

    When AB crosses several edges (a corner), the one nearest A is returned.
    """
    best, best_t = -1, 2.0
    n = len(poly)
    for i in range(n):
        cx, cy = poly[i]
        dx, dy = poly[(i + 1) % n]
        if segments_cross(ax, ay, bx, by, cx, cy, dx, dy):
            # parameter along AB of the crossing
            den = (bx - ax) * (dy - cy) - (by - ay) * (dx - cx)
            t = ((cx - ax) * (dy - cy) - (cy - ay) * (dx - cx)) / den if den else 0.0
            if t < best_t:
                best, best_t = i, t
    return best


def nearest_edge(x: float, y: float, poly: tuple[tuple[float, float], ...]) -> int:
    """Index of the polygon edge nearest to the point (for a wheel that left a polygon)."""
    best, best_d = 0, math.inf
    n = len(poly)
    for i in range(n):
        cx, cy = poly[i]
        dx, dy = poly[(i + 1) % n]
        ex, ey = dx - cx, dy - cy
        ll = ex * ex + ey * ey
        t = 0.0 if ll == 0 else max(0.0, min(1.0, ((x - cx) * ex + (y - cy) * ey) / ll))
        px, py = cx + t * ex - x, cy + t * ey - y
        d = px * px + py * py
        if d < best_d:
            best, best_d = i, d
    return best


def offset_polygon(poly: tuple[tuple[float, float], ...], by_mm: float) -> tuple[tuple[float, float], ...]:
    """Grow a simple polygon outwards by ``by_mm`` (mitred corners; either winding)."""
    n = len(poly)
    area = sum(poly[i][0] * poly[(i + 1) % n][1] - poly[(i + 1) % n][0] * poly[i][1]
               for i in range(n))
    sign = 1.0 if area > 0 else -1.0  # ccw: outward normal is to the right of each edge
    lines = []
    for i in range(n):
        (x1, y1), (x2, y2) = poly[i], poly[(i + 1) % n]
        ex, ey = x2 - x1, y2 - y1
        ln = math.hypot(ex, ey) or 1.0
        nx, ny = sign * ey / ln, -sign * ex / ln
        lines.append((x1 + nx * by_mm, y1 + ny * by_mm, ex, ey))
    out = []
    for i in range(n):
        px, py, ex, ey = lines[i - 1]
        qx, qy, fx, fy = lines[i]
        den = ex * fy - ey * fx
        if abs(den) < 1e-12:
            out.append((qx, qy))
            continue
        t = ((qx - px) * fy - (qy - py) * fx) / den
        out.append((px + t * ex, py + t * ey))
    return tuple(out)


def bbox(points: tuple[tuple[float, float], ...], margin: float = 0.0) -> tuple[float, float, float, float]:
    xs = [p[0] for p in points]
    ys = [p[1] for p in points]
    return (min(xs) - margin, min(ys) - margin, max(xs) + margin, max(ys) + margin)
