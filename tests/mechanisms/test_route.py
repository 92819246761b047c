"""Route planning through the 4 x 4 grid (the seed's rules) and the path follow_route drives."""

from __future__ import annotations

import itertools
import math

import pytest

from etrobo_dsl.mechanisms.running.follow_route import path_points
from etrobo_dsl.mechanisms.running.route import (
    APPROACH_CELLS, CELL_MM, EXIT_CELLS, HALF_WIDTH_MM, OBSTACLE_MM, REAR_CELLS, Board, Leg, bend_shape,
    passable, plan_route)

LAYOUTS = list(itertools.product(range(4), repeat=4))
OVERHANG_MM = 250.0


@pytest.mark.parametrize("a,b,ok", [
    ((0, 0), (1, 2), True), ((0, 0), (1, 1), False), ((0, 3), (1, 1), True), ((0, 0), (1, 0), False),
    ((0, 0), (1, 3), True), ((2, 1), (3, 2), False)])
def test_sqrt5_rule(a: tuple[int, int], b: tuple[int, int], ok: bool) -> None:
    assert passable(a, b) is ok


@pytest.mark.parametrize("h", [0.1, 0.5, 1.0, 1.5, 2.0])
def test_bend_shape_moves_sideways_by_h(h: float) -> None:
    angle, straight, forward = bend_shape(h)
    r, a = 0.45, math.radians(angle)
    assert 2 * r * (1 - math.cos(a)) + straight * math.sin(a) == pytest.approx(h)
    assert forward == pytest.approx(2 * r * math.sin(a) + straight * math.cos(a))
    assert 0 < angle <= 60.0


def _body_hits(x: float, y: float, h: float, layout: tuple[int, ...],
               rear_mm: float = REAR_CELLS * CELL_MM, front_mm: float = OVERHANG_MM) -> bool:
    """Independent check in mm: the body rectangle against the true obstacle squares."""
    c, s = math.cos(h), math.sin(h)
    half = OBSTACLE_MM / 2
    for j, row in enumerate(layout):
        ox, oy = (j + 0.5) * CELL_MM, (row + 0.5) * CELL_MM
        # sample the square's outline; any point inside the body rectangle is a hit
        for k in range(16):
            t = k / 4.0
            side = int(t)
            f = t - side
            px, py = [(-half + 2 * half * f, -half), (half, -half + 2 * half * f),
                      (half - 2 * half * f, half), (-half, half - 2 * half * f)][side]
            dx, dy = ox + px - x, oy + py - y
            ax, ay = dx * c + dy * s, -dx * s + dy * c
            if -rear_mm <= ax <= front_mm and abs(ay) <= HALF_WIDTH_MM:
                return True
    return False


def _route_path(layout: tuple[int, ...]) -> list[tuple[float, float, float]]:
    route = plan_route(layout, "right", OVERHANG_MM)
    pts = path_points(route.legs, -APPROACH_CELLS * CELL_MM, 2.0 * CELL_MM, 0.0)
    out = []
    for (x0, y0), (x1, y1) in zip(pts, pts[1:]):
        out.append((x1, y1, math.atan2(y1 - y0, x1 - x0)))
    return out


@pytest.mark.parametrize("layout", LAYOUTS[::5] + [(1, 3, 0, 2)])
def test_planned_routes_keep_the_body_clear(layout: tuple[int, ...]) -> None:
    route = plan_route(layout, "right", OVERHANG_MM)
    path = _route_path(layout)
    assert not any(_body_hits(x, y, h, route.layout) for x, y, h in path)
    x_end, y_end, _ = path[-1]
    assert x_end >= (4 + EXIT_CELLS) * CELL_MM - 2.0  # at least EXIT_CELLS past the grid
    assert y_end == pytest.approx(3.0 * CELL_MM, abs=2.0)  # the exit line, 1 cell right of the middle
    # passing each column, the body's centre is clear of that column's obstacle row
    assert all(abs(y - (row + 0.5)) > 0.5 for y, row in zip(route.lanes, route.layout))


def test_exit_side_left() -> None:
    route = plan_route((1, 3, 0, 2), "left", OVERHANG_MM)
    pts = path_points(route.legs, 0.0, 2.0 * CELL_MM, 0.0)
    assert pts[-1][1] == pytest.approx(1.0 * CELL_MM, abs=2.0)


def test_default_layout_needs_no_correction() -> None:
    route = plan_route((1, 3, 0, 2), "right", OVERHANG_MM)
    assert not route.corrected and route.layout == (1, 3, 0, 2)
    # a quarter cell right of the middle past columns 0..1, then past column 3's obstacle
    # (row 2) on its right
    assert route.lanes == (2.25, 2.25, 3.25, 3.25)
    assert all(isinstance(leg, Leg) for leg in route.legs)


@pytest.mark.parametrize("layout", [(0, 1, 2, 3), (3, 2, 1, 0)])
def test_impossible_layout_is_corrected_in_column_1_first(layout: tuple[int, ...]) -> None:
    route = plan_route(layout, "right", OVERHANG_MM)
    assert route.corrected
    changed = [j for j in range(4) if route.layout[j] != layout[j]]
    assert changed == [1]
    assert bin(route.layout[1] ^ layout[1]).count("1") == 1  # one bit misread


def test_most_layouts_are_passable_without_correction() -> None:
    corrected = [lay for lay in LAYOUTS if plan_route(lay, "right", OVERHANG_MM).corrected]
    # only the diagonal walls need passing between sqrt(2) neighbours
    assert corrected == [(0, 1, 2, 3), (3, 2, 1, 0)]


@pytest.mark.parametrize("approach_mm", [390.0, 450.0, 700.0])
def test_route_starts_the_given_approach_before_the_grid(approach_mm: float) -> None:
    route = plan_route((1, 3, 0, 2), "right", OVERHANG_MM, approach_mm)
    assert not route.corrected
    pts = path_points(route.legs, -approach_mm, 2.0 * CELL_MM, 0.0)
    assert pts[-1][0] >= (4 + EXIT_CELLS) * CELL_MM - 2.0
    for (x0, y0), (x1, y1) in zip(pts, pts[1:]):
        h = math.atan2(y1 - y0, x1 - x0)
        assert not _body_hits(x1, y1, h, route.layout)


def test_path_points_follow_the_legs() -> None:
    pts = path_points([Leg("straight", 100.0), Leg("arc", angle_deg=90.0, radius_mm=200.0)], 0, 0, 0)
    assert pts[-1][0] == pytest.approx(300.0, abs=0.5) and pts[-1][1] == pytest.approx(200.0, abs=0.5)


# the L course's barcode board (L.yaml): 300 mm wide, its far end 150 mm before the grid
L_BOARD = Board(width_mm=300.0, gap_mm=150.0, wheelbase_mm=170.0, tread_mm=150.0)


def _wheels_off_board(x: float, y: float, h: float, board: Board) -> bool:
    """Independent check in mm: a wheel still short of the board's far end is outside
    its sides (the board centred on the grid's middle, y = 2 cells)."""
    end, mid = -board.gap_mm, 2.0 * CELL_MM
    c, s = math.cos(h), math.sin(h)
    for ahead, left in ((board.wheelbase_mm, 0.0), (0.0, board.tread_mm / 2), (0.0, -board.tread_mm / 2)):
        wx, wy = x + ahead * c - left * s, y + ahead * s + left * c
        if wx < end and abs(wy - mid) > board.width_mm / 2:
            return True
    return False


@pytest.mark.parametrize("layout", LAYOUTS[::11] + [(1, 1, 2, 3), (2, 1, 0, 0), (1, 3, 0, 2)])
def test_routes_from_a_board_keep_the_wheels_on_it(layout: tuple[int, ...]) -> None:
    # without the board the planner side-steps from the route's first millimetre: on
    # the L course the wheels then drove off the barcode board's side (a fall)
    route = plan_route(layout, "right", OVERHANG_MM, board=L_BOARD)
    pts = path_points(route.legs, -APPROACH_CELLS * CELL_MM, 2.0 * CELL_MM, 0.0)
    for (x0, y0), (x1, y1) in zip(pts, pts[1:]):
        h = math.atan2(y1 - y0, x1 - x0)
        assert not _wheels_off_board(x1, y1, h, L_BOARD)
        assert not _body_hits(x1, y1, h, route.layout)
    assert pts[-1][1] == pytest.approx(3.0 * CELL_MM, abs=2.0)


def test_board_delays_the_first_side_step() -> None:
    free = plan_route((1, 1, 2, 3), "right", OVERHANG_MM)
    assert free.legs[0].kind == "arc"  # side-steps at once: off the board's side
    path = path_points(free.legs, -APPROACH_CELLS * CELL_MM, 2.0 * CELL_MM, 0.0)
    assert any(_wheels_off_board(x, y, 0.0, L_BOARD) for x, y in path)
    held = plan_route((1, 3, 0, 2), "right", OVERHANG_MM, board=L_BOARD)
    assert held.legs[0].kind == "straight" and not held.corrected


def test_board_leaves_most_layouts_passable() -> None:
    sample = LAYOUTS[::4]
    corrected = [lay for lay in sample if plan_route(lay, "right", OVERHANG_MM, board=L_BOARD).corrected]
    # only layouts whose first columns need a side-step longer than the 150 mm between
    # the board and the grid allows, and the two diagonal walls (all 256: 14 of them)
    assert len(corrected) <= len(sample) // 10
    assert all(lay[0] in (1, 2) or lay in ((0, 1, 2, 3), (3, 2, 1, 0)) for lay in corrected)


def test_plan_route_action_reads_the_board() -> None:
    from etrobo_dsl.mechanisms.running.route import PlanRoute
    action = PlanRoute({"layout": (1, 1, 2, 3), "board_width": 300.0, "board_gap": 150.0},
                       {"wheelbase_mm": 170.0, "tread_mm": 150.0, "sensor_offset_mm": 60.0})
    assert action.board == L_BOARD
    assert PlanRoute({"layout": (1, 3, 0, 2)}, {}).board is None


def test_a_trailing_caster_is_part_of_the_body() -> None:
    """spike: the sensor 70 mm ahead (body front 90 mm), the caster 90 mm behind the axle
    (body rear 110 mm): plan_route keeps that body clear, which a trike's 65 mm rear
    does not (99 of the 256 layouts plan differently)."""
    from etrobo_dsl.mechanisms.running.route import PlanRoute
    from etrobo_dsl.mechanisms.sensing import robot_constants
    from etrobo_dsl.robot import load_robot

    action = PlanRoute({"layout": (0, 0, 0, 3)}, robot_constants(load_robot("spike").data))
    assert action.rear_mm == pytest.approx(110.0) and action.overhang_mm == pytest.approx(90.0)
    trike = PlanRoute({"layout": (0, 0, 0, 3)}, robot_constants(load_robot("nxtrike").data))
    assert trike.rear_mm == pytest.approx(REAR_CELLS * CELL_MM) and trike.overhang_mm == pytest.approx(250.0)
    changed = 0
    for layout in LAYOUTS[::3]:
        route = plan_route(layout, "right", 90.0, rear_mm=110.0)
        pts = path_points(route.legs, -APPROACH_CELLS * CELL_MM, 2.0 * CELL_MM, 0.0)
        path = [(x1, y1, math.atan2(y1 - y0, x1 - x0)) for (x0, y0), (x1, y1) in zip(pts, pts[1:])]
        if route.corrected:
            continue
        assert not any(_body_hits(x, y, h, route.layout, 110.0, 90.0) for x, y, h in path), layout
        changed += route.legs != plan_route(layout, "right", 90.0).legs
    assert changed > 0


# the 7 layouts with no route inside the grid from the L board that pass beside its left
# side (tools/area2_layouts.py lists all 14 and why)
BESIDE = [(2, 1, 0, 0), (2, 1, 0, 1), (2, 1, 0, 2), (2, 1, 0, 3), (2, 1, 1, 0), (2, 2, 1, 0), (3, 2, 1, 0)]
ROOM_MM = 400.0  # strategies/l_course.etr: room_left


def _body_corners_lateral(x: float, y: float, h: float, rear_mm: float = REAR_CELLS * CELL_MM,
                          front_mm: float = OVERHANG_MM) -> list[float]:
    """Independent check in mm: the lateral of the body rectangle's four corners."""
    return [y + a * math.sin(h) + side * math.cos(h)
            for a in (-rear_mm, front_mm) for side in (-HALF_WIDTH_MM, HALF_WIDTH_MM)]


@pytest.mark.parametrize("layout", BESIDE)
def test_no_route_inside_passes_beside_the_grid_on_the_declared_mat(layout: tuple[int, ...]) -> None:
    assert plan_route(layout, "right", OVERHANG_MM, board=L_BOARD).corrected  # none inside the grid
    route = plan_route(layout, "right", OVERHANG_MM, board=L_BOARD, room_left_mm=ROOM_MM)
    assert not route.corrected and route.beside and route.layout == layout
    assert min(route.lanes) < 0.5  # a column passed on the mat left of the grid
    pts = path_points(route.legs, -APPROACH_CELLS * CELL_MM, 2.0 * CELL_MM, 0.0)
    lateral = []
    for (x0, y0), (x1, y1) in zip(pts, pts[1:]):
        h = math.atan2(y1 - y0, x1 - x0)
        assert not _body_hits(x1, y1, h, layout)
        assert not _wheels_off_board(x1, y1, h, L_BOARD)
        lateral += _body_corners_lateral(x1, y1, h)
    assert min(lateral) >= -ROOM_MM - 1.0  # the body stays on the room declared beside the grid
    assert max(lateral) <= 4 * CELL_MM + 80.0  # nothing of the right side's mat used but a bend's swing
    assert pts[-1][0] <= (4 + EXIT_CELLS) * CELL_MM + 2.0  # ends on the exit line, as inside
    assert pts[-1][1] == pytest.approx(3.0 * CELL_MM, abs=2.0)


def test_the_room_beside_the_grid_is_a_bound() -> None:
    # the bends of these routes reach 280 mm beyond the grid's left side: with less room
    # declared they have no route, and no room on the left never lends the right side's
    for layout in BESIDE:
        assert plan_route(layout, "right", OVERHANG_MM, board=L_BOARD, room_left_mm=260.0).corrected
        assert plan_route(layout, "right", OVERHANG_MM, board=L_BOARD, room_right_mm=ROOM_MM).corrected


def test_room_changes_no_route_that_exists_inside_the_grid() -> None:
    for layout in LAYOUTS[::37] + [(1, 3, 0, 2)]:
        inside = plan_route(layout, "right", OVERHANG_MM, board=L_BOARD)
        if not inside.corrected:
            assert plan_route(layout, "right", OVERHANG_MM, board=L_BOARD, room_left_mm=ROOM_MM) == inside
            assert not inside.beside


def test_plan_route_action_reads_the_room() -> None:
    from etrobo_dsl.mechanisms.running.route import PlanRoute
    action = PlanRoute({"layout": (2, 1, 0, 0), "board_width": 300.0, "board_gap": 150.0,
                        "room_left": ROOM_MM}, {"wheelbase_mm": 170.0, "tread_mm": 150.0, "sensor_offset_mm": 60.0})
    assert action.room_mm == (ROOM_MM, 0.0)
    assert PlanRoute({"layout": (1, 3, 0, 2)}, {}).room_mm == (0.0, 0.0)


def test_the_layout_report_says_why_a_layout_has_no_route() -> None:
    import importlib.util
    from pathlib import Path

    path = Path(__file__).resolve().parents[2] / "tools" / "area2_layouts.py"
    spec = importlib.util.spec_from_file_location("area2_layouts", path)
    assert spec and spec.loader
    tool = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(tool)
    act = tool.planner(tool.argparse.Namespace(board_width=300.0, board_gap=150.0, room_left=ROOM_MM,
                                               room_right=0.0, robot="nxtrike", back_out=BACK_OUT_MM))
    why = tool.why_not((1, 2, 3, 1), act, None)
    assert why.startswith("gets past column 0 on lanes 3.25, 3.5; at column 1:")
    assert "between the obstacles of columns 0 and 1: closer than sqrt(5)" in why
    assert tool.why_not((1, 3, 0, 2), act, None) == "a route exists"
    # the strategy declares the room the report assumes
    text = (path.parents[1] / "strategies" / "l_course.etr").read_text(encoding="utf-8")
    assert "board_width=300 mm, board_gap=150 mm, room_left=400 mm, back_out=200 mm" in text
    # and says why a layout cannot back out either
    why = tool.why_no_back_out((1, 2, 3, 1), act, None)
    assert "touch an obstacle" in why and "back a wheel onto the board" in why
    assert tool.why_no_back_out((0, 1, 2, 3), act, (ROOM_MM / CELL_MM, 0.0)) == "a back-out exists"


@pytest.mark.parametrize("angle", [60.0, 90.0])  # BEND_ANGLE_DEG, EXIT_BEND_ANGLE_DEG
@pytest.mark.parametrize("layout,board", [((1, 3, 0, 2), L_BOARD), ((0, 1, 2, 3), None), ((2, 2, 1, 0), L_BOARD)])
def test_bend_check_answers_as_every_pose_does(layout: tuple[int, ...], board: Board | None,
                                               angle: float) -> None:
    """The bend check asks only the obstacles near the bend's box and the board before
    its end, the last blocking pose first: the answer is that of every pose asked, for
    the usual bends and the exit's bend of up to 90 deg beside the grid."""
    from etrobo_dsl.mechanisms.running.route import _Plan
    plan = _Plan(layout, OVERHANG_MM / CELL_MM, board=board)
    blocked = 0
    for y0, y1 in [(2.0, 2.75), (2.0, 1.0), (3.25, 2.25), (1.5, 3.0), (0.5, 0.75)]:
        for i in range(-25, 50):
            x0 = i * 0.1
            every = any(plan.hits(x0 + dx, y0 + dy, h) or plan.off_board(x0 + dx, y0 + dy, h)
                        for dx, dy, h in plan.bend_poses(y1 - y0, angle))
            assert plan.bend_blocked(x0, y0, y1, angle) == every, (x0, y0, y1)
            blocked += every
    assert 0 < blocked < 5 * 75  # both answers were asked for


# (0, 1, 2, 3) from the L board: no forward route (tools/area2_layouts.py), one that
# backs out of the dead end before column 1 and passes beside the grid's left side
BACK_OUT_MM = 200.0  # strategies/l_course.etr: back_out


def _pieces_path(route: object) -> list[tuple[float, float, float, float]]:
    """(x, y, heading, way) along the route in mm; way -1 while reversing."""
    from etrobo_dsl.mechanisms.running.follow_route import pieces

    out = []
    for way, pts in pieces(route.legs, -APPROACH_CELLS * CELL_MM, 2.0 * CELL_MM, 0.0):  # type: ignore[attr-defined]
        for (x0, y0), (x1, y1) in zip(pts, pts[1:]):
            h = math.atan2(y1 - y0, x1 - x0) + (math.pi if way < 0 else 0.0)
            out.append((x1, y1, h, way))
    return out


def test_a_layout_without_a_forward_route_backs_out() -> None:
    layout = (0, 1, 2, 3)
    assert plan_route(layout, "right", OVERHANG_MM, board=L_BOARD, room_left_mm=ROOM_MM).corrected
    route = plan_route(layout, "right", OVERHANG_MM, board=L_BOARD, room_left_mm=ROOM_MM,
                       back_out_mm=BACK_OUT_MM)
    assert not route.corrected and route.layout == layout
    assert [leg.kind for leg in route.legs].count("back_arc") == 1
    path = _pieces_path(route)
    back = [p for p in path if p[3] < 0]
    assert back and sum(math.dist(a[:2], b[:2]) for a, b in zip(back, back[1:])) <= BACK_OUT_MM
    lateral = []
    for x, y, h, _ in path:
        assert not _body_hits(x, y, h, layout)
        assert not _wheels_off_board(x, y, h, L_BOARD)
        lateral += _body_corners_lateral(x, y, h)
    # the wheels never back onto the board: reversing starts past its end
    assert min(x for x, _, _, _ in back) - 75.0 > -L_BOARD.gap_mm
    assert min(lateral) >= -ROOM_MM - 1.0 and max(lateral) <= 4 * CELL_MM + 1.0
    assert path[-1][0] <= (4 + EXIT_CELLS) * CELL_MM + 2.0
    assert path[-1][1] == pytest.approx(3.0 * CELL_MM, abs=2.0)


def test_the_back_out_is_bounded_and_only_where_no_forward_route_exists() -> None:
    layout = (0, 1, 2, 3)
    # the reverse quarter circle is 184 mm: a shorter back-out is none
    assert plan_route(layout, "right", OVERHANG_MM, board=L_BOARD, room_left_mm=ROOM_MM,
                      back_out_mm=150.0).corrected
    for lay in [(1, 3, 0, 2), (2, 1, 0, 0), (0, 0, 0, 0)]:
        forward = plan_route(lay, "right", OVERHANG_MM, board=L_BOARD, room_left_mm=ROOM_MM)
        assert not forward.corrected
        assert plan_route(lay, "right", OVERHANG_MM, board=L_BOARD, room_left_mm=ROOM_MM,
                          back_out_mm=BACK_OUT_MM) == forward


def test_routes_that_exist_are_unchanged_by_the_back_out() -> None:
    """Every forward route of a sample (every 5th layout, both exits, with and without
    the L board and the mat beside the grid; 410 routes) planned with ``back_out``
    hashes as it did before the back-out existed (pinned from that code)."""
    import hashlib

    digest = hashlib.sha256()
    count = 0
    for lay in LAYOUTS[::5]:
        for exit_side in ("right", "left"):
            for board in (None, L_BOARD):
                for room in (0.0, ROOM_MM):
                    route = plan_route(lay, exit_side, OVERHANG_MM, board=board, room_left_mm=room,
                                       back_out_mm=BACK_OUT_MM)
                    if route.corrected:
                        continue
                    digest.update(repr((lay, exit_side, board, room, route.legs, route.lanes)).encode())
                    count += 1
    assert count == 410
    assert digest.hexdigest() == "fad1e7aa21acba9cff18ad4195970d559d84489792ed038fb1b0679d462857a5"
