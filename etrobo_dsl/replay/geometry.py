"""The course as page data: polylines and polygons in course millimetres (0.1 mm)."""

from __future__ import annotations

from typing import Any, Sequence

import numpy as np

from etrobo_dsl.sim.course import Course

#: a jump between line samples longer than this is a gap in the drawn line
GAP_MM = 20.0


def _pts(points: Sequence[Sequence[float]] | np.ndarray) -> list[list[float]]:
    return [[round(float(x), 1), round(float(y), 1)] for x, y in points]


def _strokes(pts: np.ndarray) -> list[list[list[float]]]:
    """A sampled path split where it has gaps (the samples jump)."""
    if not len(pts):
        return []
    jumps = np.nonzero(np.hypot(*np.diff(pts, axis=0).T) > GAP_MM)[0] + 1
    return [_pts(seg) for seg in np.split(pts, jumps) if len(seg) > 1]


def course_geometry(course: Course, step_mm: float = 10.0) -> dict[str, Any]:
    """Everything the page draws of ``course``: mat, line and marks, grey markers, boards
    (climb and descent edges), parking spaces, grids, obstacles, barcode bits, gates,
    difficult sections' gates, the train's track and the start."""
    line_pts, line_s = course.line.samples(step_mm)
    markers = []
    for s0, length in course.markers:
        sel = line_pts[(line_s >= s0) & (line_s <= s0 + length)]
        if len(sel) > 1:
            markers.append(_pts(sel))
    bars = []
    for bc in course.barcodes:
        half, f = bc.width_mm / 2, bc.frame
        for i, bit in enumerate(course.barcode_bits(bc)):
            a, b = i * bc.bit_mm, (i + 1) * bc.bit_mm
            bars.append({"black": bool(bit),
                         "poly": _pts((f.point(a, half), f.point(a, -half), f.point(b, -half), f.point(b, half)))})
    sections = []
    for s in course.sections:
        gates = [g for g in (s.entry, s.exit) if g is not None]
        sections.append({"name": s.name, "kind": s.kind, "gates": [_pts((g.a, g.b)) for g in gates]})
    return {
        "name": course.name,
        "mat": [float(course.mat_mm[0]), float(course.mat_mm[1])],
        "line_width": float(course.line.width_mm),
        "lines": _strokes(line_pts) + [s for m in course.marks for s in _strokes(m.samples(step_mm)[0])],
        "line_s": [[round(float(x), 1), round(float(y), 1), round(float(s), 1)]
                   for (x, y), s in zip(line_pts[::5], line_s[::5])],
        "markers": markers,
        "boards": [{"name": b.name, "poly": _pts(b.polygon), "climb": sorted(b.climb),
                    "descent": sorted(b.descent)} for b in course.boards],
        "parking": [{"name": n, "poly": _pts(p)} for n, p in course.parking.items()],
        "grids": [_pts(g.outline()) for g in course.grids],
        "obstacles": [{"name": o.name, "poly": _pts(o.polygon)} for o in course.all_obstacles()],
        "barcode": bars,
        "gates": [{"name": g.name, "a": _pts([g.a])[0], "b": _pts([g.b])[0], "goal": g.goal}
                  for g in course.gates],
        "sections": sections,
        "train": _pts(course.train.track) if course.train is not None else None,
        "start": [round(course.start.x_mm, 1), round(course.start.y_mm, 1), round(course.start.heading_deg, 2)],
    }
