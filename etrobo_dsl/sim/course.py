"""Course models: the data a course file describes (see docs/courses.md for the format).

A course is immutable; randomising the obstacle layout makes a new one with
:meth:`Course.with_layout`, which also re-encodes the barcode that belongs to it.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

from etrobo_dsl.errors import CourseError
from etrobo_dsl.fileio import input_problem
from etrobo_dsl.locate import is_path
from etrobo_dsl.sim.course_io import MAX_COURSE_BYTES, Node, parse_yaml
from etrobo_dsl.sim.geometry import LinePath, Pose

Poly = tuple[tuple[float, float], ...]
RECT_EDGES = {"entry": 0, "right": 1, "exit": 2, "left": 3}


@dataclass(frozen=True)
class Gate:
    """A segment across the main line; crossing it forwards passes the gate."""

    name: str
    s_mm: float
    a: tuple[float, float]
    b: tuple[float, float]
    goal: bool = False


@dataclass(frozen=True)
class Board:
    """A raised board (a height zone). Edge i joins polygon[i] and polygon[i+1]."""

    name: str
    height_mm: float
    polygon: Poly
    climb: frozenset[int]
    descent: frozenset[int]
    edge_names: tuple[str, ...] = ()  # rect boards: entry, right, exit, left

    def edge_name(self, i: int) -> str:
        return self.edge_names[i] if i < len(self.edge_names) else f"edge {i}"


@dataclass(frozen=True)
class Obstacle:
    name: str
    polygon: Poly
    section: str = ""


@dataclass(frozen=True)
class Grid:
    """Unspecified area II: ``size`` x ``size`` cells; obstacle of column j in row layout[j].

    Columns follow each other along the travel direction (column 0 nearest the entry),
    rows lie across it (row 0 leftmost, seen travelling in).
    """

    name: str
    frame: Pose  # middle of the entry side, heading into the area
    cell_mm: float
    size: int
    obstacle_mm: float
    layout: tuple[int, ...]

    def cell_centre(self, column: int, row: int) -> tuple[float, float]:
        return self.frame.point((column + 0.5) * self.cell_mm, (self.size / 2 - row - 0.5) * self.cell_mm)

    def outline(self) -> Poly:
        n = self.size * self.cell_mm
        f = self.frame
        return (f.point(0, n / 2), f.point(0, -n / 2), f.point(n, -n / 2), f.point(n, n / 2))

    def obstacles(self) -> tuple[Obstacle, ...]:
        h = self.obstacle_mm / 2
        out = []
        for col, row in enumerate(self.layout):
            cx, cy = self.cell_centre(col, row)
            f = Pose(cx, cy, self.frame.heading_deg)
            out.append(Obstacle(f"{self.name}.c{col}r{row}",
                                (f.point(-h, -h), f.point(h, -h), f.point(h, h), f.point(-h, h)),
                                self.name))
        return tuple(out)


@dataclass(frozen=True)
class Barcode:
    """Start bit + data bits + stop bit across the line, ``bit_mm`` each; black = 1."""

    name: str
    frame: Pose  # the near edge of the start bit, on the line, heading along it
    bit_mm: float
    width_mm: float
    encodes: str  # name of the grid whose layout it encodes ("" = use ``layout``)
    layout: tuple[int, ...] = (0, 0, 0, 0)  # rows encoded when no grid is named

    @staticmethod
    def bits_for(layout: tuple[int, ...]) -> tuple[int, ...]:
        """docs/facts.md: pair j = row of column j, row = 2*b[2j] + b[2j+1]; start/stop bits black."""
        data = []
        for row in layout:
            data += [row >> 1 & 1, row & 1]
        return (1, *data, 1)


@dataclass(frozen=True)
class Train:
    """A train running round a closed track (a stadium: two straights, two half circles)."""

    track: Poly  # closed polyline, resampled evenly
    length_mm: float
    width_mm: float
    speed_mm_s: float
    speed_range_mm_s: tuple[float, float]
    phase_mm: float

    @property
    def perimeter_mm(self) -> float:
        return sum(math.dist(self.track[i], self.track[(i + 1) % len(self.track)])
                   for i in range(len(self.track)))


@dataclass(frozen=True)
class Section:
    """A difficult section and its clear criterion (every listed condition must hold)."""

    name: str
    kind: str
    bonus_s: float
    s_mm: float
    entry: Gate
    exit: Gate | None
    on_boards: tuple[str, ...] = ()
    no_contact: tuple[str, ...] = ()  # "train" and/or "obstacles"
    parked_in: str = ""
    stop_s: float = 1.0
    penalty_s: float = 0.0  # subtracted from the bonus on contact (Shinkansen: 30 s)


@dataclass(frozen=True)
class Course:
    name: str
    doc: str
    source: str
    mat_mm: tuple[float, float]
    time_limit_s: float
    line: LinePath
    start: Pose
    marks: tuple[LinePath, ...]
    markers: tuple[tuple[float, float], ...]  # (s_mm, length_mm) grey patches on the line
    gates: tuple[Gate, ...]
    boards: tuple[Board, ...]
    obstacles: tuple[Obstacle, ...]
    grids: tuple[Grid, ...]
    barcodes: tuple[Barcode, ...]
    parking: dict[str, Poly] = field(default_factory=dict)
    train: Train | None = None
    sections: tuple[Section, ...] = ()

    @property
    def layout(self) -> tuple[int, ...] | None:
        return self.grids[0].layout if self.grids else None

    def with_layout(self, layout: tuple[int, ...] | list[int]) -> "Course":
        """The same course with the first grid's obstacles at ``layout`` (row per column)."""
        if not self.grids:
            raise CourseError(f"course {self.name!r} has no obstacle grid to lay out")
        g = self.grids[0]
        lay = tuple(int(v) for v in layout)
        if len(lay) != g.size or any(not 0 <= v < g.size for v in lay):
            raise CourseError(f"layout {list(layout)} must have {g.size} rows in 0..{g.size - 1}")
        grids = (dataclasses.replace(g, layout=lay), *self.grids[1:])
        return dataclasses.replace(self, grids=grids)

    def all_obstacles(self) -> tuple[Obstacle, ...]:
        out = list(self.obstacles)
        for g in self.grids:
            out += g.obstacles()
        return tuple(out)

    def barcode_bits(self, barcode: Barcode) -> tuple[int, ...]:
        grid = next((g for g in self.grids if g.name == barcode.encodes), None)
        return Barcode.bits_for(grid.layout if grid else barcode.layout)

    def gate(self, name: str) -> Gate:
        for g in self.gates:
            if g.name == name:
                return g
        raise CourseError(f"course {self.name!r} has no gate {name!r}")


def shipped_courses() -> list[str]:
    """Names of the courses shipped in ``etrobo_dsl/data/courses``."""
    root = resources.files("etrobo_dsl") / "data" / "courses"
    return sorted(p.name[:-5] for p in root.iterdir() if p.name.endswith(".yaml"))


def load_course(name_or_path: "str | Path | Course") -> Course:
    """A shipped course by name (``"R"``, ``"L"``, ``"oval"`` …) or a course file by path."""
    if isinstance(name_or_path, Course):
        return name_or_path
    path = Path(name_or_path)
    if path.suffix in (".yaml", ".yml") or is_path(str(name_or_path)):
        if path.is_dir():
            raise CourseError(f"{path}: is a directory, not a course file",
                              hint="give a .yaml course file or a shipped course name (etrobo-dsl courses)")
        problem = input_problem(path, missing="not found")
        if problem != "not found" and problem is not None:  # a FIFO would hang the read
            raise CourseError(f"{path}: cannot read the course file: {problem}")
        if problem is not None:
            raise CourseError(f"course file {str(path)!r} not found",
                              hint="give a .yaml course file or a shipped course name (etrobo-dsl courses)")
        try:
            size = path.stat().st_size
            if size > MAX_COURSE_BYTES:
                raise CourseError(f"{path}: the course file is {size:,} bytes; the limit is {MAX_COURSE_BYTES:,}",
                                  hint="a course file is a few KB (docs/courses.md, Limits)")
            text = path.read_text(encoding="utf-8")
        except UnicodeDecodeError:
            raise CourseError(f"{path}: the course file is not UTF-8 text",
                              hint="save the file as UTF-8") from None
        except OSError as exc:
            raise CourseError(f"{path}: cannot read the course file: {exc.strerror or exc}") from None
        try:
            return _cached(str(path), text)
        except CourseError as exc:
            raise CourseError(f"malformed course file {str(path)!r}: {exc}",
                              hint="docs/courses.md describes the course file format") from None
    res = resources.files("etrobo_dsl") / "data" / "courses" / f"{name_or_path}.yaml"
    if not res.is_file():
        import difflib

        known = shipped_courses()
        close = difflib.get_close_matches(str(name_or_path), known, n=1)
        raise CourseError(f"unknown course {str(name_or_path)!r} (known: {', '.join(known)})",
                          hint=f"did you mean {close[0]!r}?" if close else
                          "pass a shipped name or the path of a .yaml course file")
    return _cached(f"{name_or_path}.yaml", res.read_text(encoding="utf-8"))


_CACHE: dict[tuple[str, str], Course] = {}


def _cached(source: str, text: str) -> Course:
    key = (source, text)
    if key not in _CACHE:
        from etrobo_dsl.sim.course_build import build_course

        _CACHE[key] = build_course(Node(parse_yaml(text, source), source, ""))
    return _CACHE[key]


def rect_polygon(frame: Pose, length_mm: float, width_mm: float, left_mm: float = 0.0) -> Poly:
    """Rectangle along ``frame``: edges 0 entry, 1 right side, 2 exit, 3 left side."""
    w = width_mm / 2
    return (frame.point(0, left_mm + w), frame.point(0, left_mm - w),
            frame.point(length_mm, left_mm - w), frame.point(length_mm, left_mm + w))


__all__ = ["Course", "Gate", "Board", "Obstacle", "Grid", "Barcode", "Train", "Section",
           "load_course", "shipped_courses", "rect_polygon"]
