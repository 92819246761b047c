"""Drawing a course (and a run on it) with matplotlib; the caller picks the backend (Agg)."""

from __future__ import annotations

from typing import Any

from etrobo_dsl.sim.course import Course

LINE_COLOUR = "#222222"


def draw_course(ax: Any, course: Course, *, labels: bool = True) -> None:
    """Draw the mat, line, marks, grey markers, boards, gates, obstacles, barcode, train track."""
    from matplotlib.patches import Polygon, Rectangle

    w, h = course.mat_mm
    ax.add_patch(Rectangle((0, 0), w, h, facecolor="#fbfbf7", edgecolor="#999999", lw=1, zorder=0))
    for board in course.boards:
        ax.add_patch(Polygon(board.polygon, closed=True, facecolor="#d9c7a3", edgecolor="#8a6d3b",
                             lw=1, alpha=0.8, zorder=1))
        n = len(board.polygon)
        for i in range(n):
            (x1, y1), (x2, y2) = board.polygon[i], board.polygon[(i + 1) % n]
            if i in board.climb:
                ax.plot([x1, x2], [y1, y2], color="#2a9d2a", lw=2.5, zorder=2)
            elif i in board.descent:
                ax.plot([x1, x2], [y1, y2], color="#2a6fdb", lw=2.5, zorder=2)
        if labels:
            cx = sum(p[0] for p in board.polygon) / n
            cy = sum(p[1] for p in board.polygon) / n
            ax.annotate(board.name, (cx, cy), fontsize=6, ha="center", color="#6b4f1d", zorder=6)
    for name, poly in course.parking.items():
        ax.add_patch(Polygon(poly, closed=True, fill=False, edgecolor="#7b3fa0", lw=1.2, ls="--", zorder=2))
        if labels:
            ax.annotate(name, poly[0], fontsize=6, color="#7b3fa0", zorder=6)
    for grid in course.grids:
        ax.add_patch(Polygon(grid.outline(), closed=True, fill=False, edgecolor="#888888", lw=0.8, zorder=2))
    for path in (course.line, *course.marks):
        pts, ss = path.samples(5.0)
        if len(pts):
            # break the stroke where the path has gaps (samples jump)
            import numpy as np

            jumps = np.nonzero(np.hypot(*np.diff(pts, axis=0).T) > 20.0)[0] + 1
            for seg in np.split(pts, jumps):
                ax.plot(seg[:, 0], seg[:, 1], color=LINE_COLOUR, lw=1.2, zorder=3)
    pts, ss = course.line.samples(5.0)
    for s0, length in course.markers:
        sel = pts[(ss >= s0) & (ss <= s0 + length)]
        ax.plot(sel[:, 0], sel[:, 1], color="#999999", lw=3, zorder=4)
    for bc in course.barcodes:
        bits = course.barcode_bits(bc)
        half = bc.width_mm / 2
        for i, bit in enumerate(bits):
            f = bc.frame
            a, b = i * bc.bit_mm, (i + 1) * bc.bit_mm
            ax.add_patch(Polygon((f.point(a, half), f.point(a, -half), f.point(b, -half), f.point(b, half)),
                                 closed=True, facecolor="black" if bit else "white",
                                 edgecolor="#555555", lw=0.3, zorder=4))
    for o in course.all_obstacles():
        ax.add_patch(Polygon(o.polygon, closed=True, facecolor="#c0392b", edgecolor="black", lw=0.5, zorder=5))
    for g in course.gates:
        ax.plot([g.a[0], g.b[0]], [g.a[1], g.b[1]], color="#e67e22" if not g.goal else "#c0392b",
                lw=2, zorder=5)
        if labels:
            ax.annotate(g.name, g.a, fontsize=6, color="#a04000", zorder=6)
    for s in course.sections:
        for gate in (s.entry, s.exit):
            if gate is not None:
                ax.plot([gate.a[0], gate.b[0]], [gate.a[1], gate.b[1]], color="#16a085", lw=0.8,
                        ls=":", zorder=5)
        if labels:
            ax.annotate(s.name, s.entry.a, fontsize=6, color="#0e6655", zorder=6)
    if course.train is not None:
        xs = [p[0] for p in course.train.track] + [course.train.track[0][0]]
        ys = [p[1] for p in course.train.track] + [course.train.track[0][1]]
        ax.plot(xs, ys, color="#5d6d7e", lw=3, alpha=0.5, zorder=2)
    st = course.start
    ax.plot([st.x_mm], [st.y_mm], marker="o", color="#27ae60", zorder=6)
    ax.set_xlim(-50, w + 50)
    ax.set_ylim(-50, h + 50)
    ax.set_aspect("equal")
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    ax.set_title(f"course {course.name}")
