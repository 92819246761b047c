"""Build a :class:`Course` from a parsed course file, checking every key (docs/courses.md)."""

from __future__ import annotations

import math

from etrobo_dsl.sim.course import (RECT_EDGES, Barcode, Board, Course, Gate, Grid, Obstacle,
                                   Poly, Section, Train, rect_polygon)
from etrobo_dsl.sim.course_io import (MAX_DRAWN_MM, MAX_GRID_SIZE, MAX_LINE_WIDTH_MM, MAX_MAT_AREA_MM2,
                                      MAX_MAT_SIDE_MM, Node)
from etrobo_dsl.sim.course_shapes import check_boards, check_unique
from etrobo_dsl.sim.geometry import LinePath, Piece, Pose

TOP_KEYS = ("name", "doc", "mat", "time_limit_s", "line", "start", "marks", "markers", "gates",
            "boards", "obstacles", "grids", "barcodes", "parking", "train", "sections")
#: the smallest side of a mat (it is drawn in 2 mm pixels; the robot is about 300 mm long)
MIN_MAT_SIDE_MM = 100.0
#: the tightest curve a course may draw (the R course's T-junction corner is 10 mm)
MIN_RADIUS_MM = 1.0
SECTION_KINDS = ("bridge", "area", "figure_l", "shinkansen", "parking", "other")


def _pose(node: Node) -> Pose:
    node.check_keys(("x_mm", "y_mm", "heading_deg"))
    return Pose(node.num("x_mm"), node.num("y_mm"), node.num("heading_deg", 0.0))


def _path(node: Node, key: str = "path") -> tuple[Piece, ...]:
    pieces = []
    for item in node.items(key):
        if len(item.data) != 1:
            item.fail("each piece is one of: straight, arc, gap")
        kind = next(iter(item.data))
        if kind == "straight":
            pieces.append(Piece("straight", item.num("straight", positive=True)))
        elif kind == "arc":
            arc = item.child("arc")
            arc.check_keys(("radius_mm", "left_deg", "right_deg"))
            r = arc.num("radius_mm", minimum=MIN_RADIUS_MM)
            if arc.has("left_deg") == arc.has("right_deg"):
                arc.fail("give exactly one of left_deg or right_deg")
            ang = arc.num("left_deg") if arc.has("left_deg") else -arc.num("right_deg")
            if ang == 0:
                arc.fail("the arc angle must not be 0")
            pieces.append(Piece("arc", r * math.radians(abs(ang)), math.copysign(1.0 / r, ang)))
        elif kind == "gap":
            gap = item.child("gap")
            gap.check_keys(("length_mm", "left_mm"))
            pieces.append(Piece("gap", gap.num("length_mm", positive=True), 0.0, gap.num("left_mm", 0.0)))
        else:
            item.fail(f"unknown piece {kind!r}", hint="use straight, arc or gap")
    return tuple(pieces)


class _Builder:
    def __init__(self, root: Node) -> None:
        self.root = root
        root.check_keys(TOP_KEYS)
        ln = root.child("line")
        ln.check_keys(("start", "path", "width_mm"))
        self.width = ln.num("width_mm", 20.0, positive=True, maximum=MAX_LINE_WIDTH_MM)
        self.line = LinePath("main", _pose(ln.child("start")), _path(ln), self.width)
        if self.line.length_mm <= 0:
            ln.fail("the path must not be empty", "path")
        self.drawn = 0.0
        self.draw(ln, "path", self.line.length_mm)

    def draw(self, node: Node, key: str, length_mm: float) -> None:
        """Count a drawn length against :data:`MAX_DRAWN_MM` (lines are sampled every mm)."""
        self.drawn += length_mm
        if self.drawn > MAX_DRAWN_MM:
            node.fail(f"the lines drawn so far are {self.drawn:,.0f} mm long; the limit is "
                      f"{MAX_DRAWN_MM:,.0f} mm", key, hint="the official line is about 17 m long")

    def at_s(self, node: Node, key: str) -> float:
        """A course distance on the main line: 0 up to the line's length."""
        return node.num(key, minimum=0.0, maximum=self.line.length_mm)

    def frame(self, node: Node, key: str = "frame") -> Pose:
        """A local frame: world pose, or ``at_s_mm`` on the main line plus offsets."""
        if not node.has(key):
            return Pose(0.0, 0.0, 0.0)
        f = node.child(key)
        if f.has("x_mm"):
            return _pose(f)
        f.check_keys(("at_s_mm", "ahead_mm", "left_mm", "heading_deg"))
        base = self.line.pose_at(f.num("at_s_mm"))
        return base.local(f.num("ahead_mm", 0.0), f.num("left_mm", 0.0), f.num("heading_deg", 0.0))

    def polygon(self, node: Node) -> Poly:
        """``polygon`` (points in the frame) or ``rect`` (length/width along the frame)."""
        fr = self.frame(node)
        if node.has("rect"):
            r = node.child("rect")
            r.check_keys(("length_mm", "width_mm", "left_mm"))
            return rect_polygon(fr, r.num("length_mm", positive=True), r.num("width_mm", positive=True),
                                r.num("left_mm", 0.0))
        return tuple(fr.point(a, b) for a, b in node.points("polygon"))

    def gate(self, node: Node, name: str, goal: bool = False) -> Gate:
        s = self.at_s(node, "at_s_mm")
        half = node.num("width_mm", 600.0, positive=True) / 2
        p = self.line.pose_at(s)
        return Gate(name, s, p.point(0, half), p.point(0, -half), goal)

    def edges(self, node: Node, key: str, count: int) -> frozenset[int]:
        out = set()
        value = node.raw(key, [])
        if not isinstance(value, list):
            node.fail(f"expected a list of edges, found {value!r}", key)
        for v in value:
            if isinstance(v, str) and v in RECT_EDGES:
                out.add(RECT_EDGES[v])
            elif isinstance(v, int) and not isinstance(v, bool) and 0 <= v < count:
                out.add(v)
            else:
                node.fail(f"edge {v!r} is not an edge index 0..{count - 1} or entry/exit/left/right", key)
        return frozenset(out)

    def build(self) -> Course:
        r = self.root
        mat = r.child("mat")
        mat.check_keys(("width_mm", "height_mm"))
        mat_mm = (mat.num("width_mm", minimum=MIN_MAT_SIDE_MM, maximum=MAX_MAT_SIDE_MM),
                  mat.num("height_mm", minimum=MIN_MAT_SIDE_MM, maximum=MAX_MAT_SIDE_MM))
        if mat_mm[0] * mat_mm[1] > MAX_MAT_AREA_MM2:
            r.fail(f"{mat_mm[0]:g} x {mat_mm[1]:g} mm is {mat_mm[0] * mat_mm[1] / 1e6:g} m²; the limit is "
                   f"{MAX_MAT_AREA_MM2 / 1e6:g} m²", "mat", hint="the official mat is 5460 x 3640 mm")
        start = self.frame(r, "start") if r.has("start") else self.line.start
        marks = []
        for m in r.items("marks"):
            m.check_keys(("name", "frame", "path", "width_mm"))
            marks.append(LinePath(m.text("name", "mark"), self.frame(m), _path(m),
                                  m.num("width_mm", self.width, positive=True, maximum=MAX_LINE_WIDTH_MM)))
            self.draw(m, "path", marks[-1].length_mm)
        markers = []
        for m in r.items("markers"):
            m.check_keys(("at_s_mm", "length_mm"))
            markers.append((self.at_s(m, "at_s_mm"), m.num("length_mm", 40.0, positive=True)))
            self.draw(m, "length_mm", markers[-1][1])
        gates = []
        for g in r.items("gates"):
            g.check_keys(("name", "at_s_mm", "width_mm", "goal"))
            gates.append(self.gate(g, g.text("name"), g.flag("goal")))
        check_unique(r, "gates", [g.name for g in gates])
        if sum(g.goal for g in gates) > 1:
            r.fail("only one gate may be the goal", "gates")
        boards = []
        for b in r.items("boards"):
            b.check_keys(("name", "height_mm", "frame", "polygon", "rect", "climb", "descent"))
            poly = self.polygon(b)
            names = ("entry edge", "right side", "exit edge", "left side") if b.has("rect") else ()
            boards.append(Board(b.text("name"), b.num("height_mm", 10.0, positive=True), poly,
                                self.edges(b, "climb", len(poly)), self.edges(b, "descent", len(poly)),
                                names))
        check_boards(r, boards)
        obstacles = []
        for o in r.items("obstacles"):
            o.check_keys(("name", "frame", "polygon", "rect"))
            obstacles.append(Obstacle(o.text("name"), self.polygon(o)))
        check_unique(r, "obstacles", [o.name for o in obstacles])
        grids = []
        for g in r.items("grids"):
            g.check_keys(("name", "frame", "cell_mm", "size", "obstacle_mm", "layout"))
            size = g.whole("size", 4, 1, MAX_GRID_SIZE)
            grids.append(Grid(g.text("name"), self.frame(g), g.num("cell_mm", 260.0, positive=True), size,
                              g.num("obstacle_mm", 80.0, positive=True),
                              tuple(g.int_list("layout", 0, size - 1, size))))
        barcodes = []
        for b in r.items("barcodes"):
            b.check_keys(("name", "frame", "bit_mm", "width_mm", "encodes", "layout"))
            enc = b.text("encodes", "")
            if enc and enc not in {g.name for g in grids}:
                b.fail(f"no grid named {enc!r}", "encodes")
            barcodes.append(Barcode(b.text("name"), self.frame(b), b.num("bit_mm", 30.0, positive=True),
                                    b.num("width_mm", 100.0, positive=True), enc,
                                    tuple(b.int_list("layout", 0, 3, 4)) if b.has("layout") else (0, 0, 0, 0)))
        check_unique(r, "grids", [g.name for g in grids])
        check_unique(r, "barcodes", [b.name for b in barcodes])
        parking = {}
        for p in r.items("parking"):
            p.check_keys(("name", "frame", "polygon", "rect"))
            name = p.text("name")
            if name in parking:
                p.fail(f"a second parking space named {name!r}", "name", hint="give each one its own name")
            parking[name] = self.polygon(p)
        train = self.train(r.child("train")) if r.has("train") else None
        sections = [self.section(s, boards, parking, train) for s in r.items("sections")]
        check_unique(r, "sections", [s.name for s in sections])
        return Course(r.text("name"), r.text("doc", ""), r.source, mat_mm,
                      r.num("time_limit_s", 120.0, positive=True), self.line, start, tuple(marks),
                      tuple(markers), tuple(gates), tuple(boards), tuple(obstacles), tuple(grids),
                      tuple(barcodes), parking, train, tuple(sections))

    def train(self, t: Node) -> Train:
        t.check_keys(("track", "length_mm", "width_mm", "speed_mm_s", "speed_range_mm_s", "phase_mm"))
        tr = t.child("track")
        tr.check_keys(("frame", "straight_mm", "radius_mm"))
        f = self.frame(tr)
        straight = tr.num("straight_mm", minimum=0.0)
        radius = tr.num("radius_mm", minimum=MIN_RADIUS_MM)
        # stadium centred on the frame origin, straights along the frame heading, counter-clockwise
        loop = LinePath("track", f.local(-straight / 2, -radius),
                        (Piece("straight", straight) if straight else Piece("straight", 1e-6),
                         Piece("arc", math.pi * radius, 1.0 / radius),
                         Piece("straight", straight) if straight else Piece("straight", 1e-6),
                         Piece("arc", math.pi * radius, 1.0 / radius)), 10.0)
        self.draw(t, "track", loop.length_mm)
        pts, _ = loop.points(5.0)
        track = tuple(pts[:-1])
        rng = t.raw("speed_range_mm_s", [250, 400])
        if (not isinstance(rng, list) or len(rng) != 2
                or not 0 < t.number(rng[0], "speed_range_mm_s") <= t.number(rng[1], "speed_range_mm_s")):
            t.fail("expected [low, high] with 0 < low <= high", "speed_range_mm_s")
        return Train(track, t.num("length_mm", 400.0, positive=True), t.num("width_mm", 80.0, positive=True),
                     t.num("speed_mm_s", 320.0, positive=True), (float(rng[0]), float(rng[1])),
                     t.num("phase_mm", 0.0))

    def section(self, s: Node, boards: list[Board], parking: dict[str, Poly], train: Train | None) -> Section:
        s.check_keys(("name", "kind", "bonus_s", "at_s_mm", "exit_s_mm", "gate_width_mm", "clear",
                      "penalty_s"))
        name = s.text("name")
        kind = s.text("kind", "other")
        if kind not in SECTION_KINDS:
            s.fail(f"unknown kind {kind!r}", "kind", hint=f"one of {', '.join(SECTION_KINDS)}")
        width = s.num("gate_width_mm", 800.0, positive=True)
        entry = self.gate(Node({"at_s_mm": self.at_s(s, "at_s_mm"), "width_mm": width}, s.source, s.where),
                          f"{name}.entry")
        exit_gate = None
        if s.has("exit_s_mm"):
            exit_gate = self.gate(Node({"at_s_mm": self.at_s(s, "exit_s_mm"), "width_mm": width}, s.source,
                                       s.where), f"{name}.exit")
        c = s.child("clear") if s.has("clear") else Node({}, s.source, s.where + ".clear")
        c.check_keys(("on_boards", "no_contact", "parked_in", "stop_s"))
        on_boards = tuple(c.names("on_boards"))
        names = {b.name for b in boards}
        for b in on_boards:
            if b not in names:
                c.fail(f"no board named {b!r}", "on_boards", hint=f"boards: {', '.join(sorted(names))}")
        no_contact = tuple(c.names("no_contact"))
        for v in no_contact:
            if v not in ("train", "obstacles"):
                c.fail(f"{v!r} is not 'train' or 'obstacles'", "no_contact")
        if "train" in no_contact and train is None:
            c.fail("the course has no train", "no_contact")
        parked = c.text("parked_in", "")
        if parked and parked not in parking:
            c.fail(f"no parking space named {parked!r}", "parked_in")
        if exit_gate is None and not parked:
            s.fail("a section needs exit_s_mm or clear.parked_in", "exit_s_mm")
        return Section(name, kind, s.num("bonus_s", 0.0, minimum=0.0), entry.s_mm, entry, exit_gate,
                       on_boards, no_contact, parked, c.num("stop_s", 1.0, minimum=0.0),
                       s.num("penalty_s", 0.0, minimum=0.0))


def build_course(root: Node) -> Course:
    return _Builder(root).build()
