"""Running mechanisms on a kinematic stand-in (tests/mechanisms/plant.py)."""

from __future__ import annotations

import math

import pytest

from etrobo_dsl.mechanisms.base import Tick
from etrobo_dsl.mechanisms.control.advanced_pid import AdvancedPID
from etrobo_dsl.mechanisms.running.circle_turn import CircleTurn
from etrobo_dsl.mechanisms.running.climb_step import (
    CLIMB, ON_TOP_MM, SETTLE, SETTLE_S, SQUARE, SURGE, ClimbStep)
from etrobo_dsl.mechanisms.running.drive import Drive
from etrobo_dsl.mechanisms.running.escape import Escape
from etrobo_dsl.mechanisms.running.line_trace import LineTrace
from etrobo_dsl.mechanisms.running.read_barcode import ReadBarcode
from etrobo_dsl.mechanisms.running.reanchor import Reanchor
from etrobo_dsl.mechanisms.running.search_line import SearchLine
from etrobo_dsl.mechanisms.running.stop import Stop
from etrobo_dsl.mechanisms.running.straight import Straight
from etrobo_dsl.mechanisms.running.turn import Turn
from etrobo_dsl.mechanisms.running.wait import Wait
from etrobo_dsl.mechanisms.detection.barcode import bits_from_layout
from tests.mechanisms.plant import ROBOT, Plant

MM_PER_DEG = 81.6 * math.pi / 360


def travel(p: Plant) -> float:
    return 0.5 * (p.tick.odo.left_mm + p.tick.odo.right_mm)


@pytest.mark.parametrize("left,right,distance", [(-30, -30, 15.0), (80, 0, 50.0), (40, 40, 200.0)])
def test_drive_stops_after_the_distance(left: float, right: float, distance: float) -> None:
    p = Plant()
    act = Drive({"steer": 55.0, "left": left, "right": right, "distance": distance, "time": None}, ROBOT)
    p.run(act)
    assert act.done
    assert abs(travel(p)) == pytest.approx(distance, abs=1.5)  # one tick at 80 % is 1.2 mm
    assert (p.tick.left_pct, p.tick.right_pct) == (0.0, 0.0)


def test_drive_by_time_and_steering() -> None:
    p = Plant()
    act = Drive({"steer": 20.0, "left": 50, "right": 50, "distance": None, "time": 0.5}, ROBOT)
    act.start(p.tick)
    act.step(p.tick)
    assert p.tick.steer_deg_cmd == 20.0
    n = p.run(act)
    assert n * 0.004 == pytest.approx(0.5, abs=0.0041)


@pytest.mark.parametrize("distance", [300.0, -150.0])
def test_straight_signed_distance_holds_heading(distance: float) -> None:
    p = Plant()
    p.tick.odo.heading_deg = 3.0  # a small disturbance it must not turn back into a curve
    act = Straight({"distance": distance, "speed": 50.0}, ROBOT)
    p.run(act)
    assert travel(p) == pytest.approx(distance, abs=2.0)


def test_straight_corrects_heading_error() -> None:
    p = Plant()
    act = Straight({"distance": 500.0, "speed": 50.0}, ROBOT)
    act.start(p.tick)
    p.tick.odo.heading_deg = 5.0  # knocked right: steer left, left wheel slower
    act.step(p.tick)
    assert p.tick.steer_deg_cmd < 0 and p.tick.left_pct < p.tick.right_pct
    act2 = Straight({"distance": -500.0, "speed": 50.0}, ROBOT)
    act2.start(p.tick)
    p.tick.odo.heading_deg = 10.0
    act2.step(p.tick)
    assert p.tick.steer_deg_cmd > 0  # backwards: the other way


@pytest.mark.parametrize("angle", [90.0, -55.0, 180.0])
def test_turn_reaches_the_heading(angle: float) -> None:
    p = Plant()
    act = Turn({"angle": angle, "speed": 40.0, "steer": None}, ROBOT)
    act.start(p.tick)
    act.step(p.tick)
    assert p.tick.steer_deg_cmd == pytest.approx(math.copysign(80.0, angle))
    p.run(act)
    assert p.tick.odo.heading_deg == pytest.approx(angle, abs=2.0)


@pytest.mark.parametrize("angle,radius", [(90.0, 300.0), (-45.0, 400.0)])
def test_circle_turn_follows_the_radius(angle: float, radius: float) -> None:
    p = Plant()
    p.run(CircleTurn({"angle": angle, "radius": radius, "speed": 50.0}, ROBOT))
    odo = p.tick.odo
    assert odo.heading_deg == pytest.approx(angle, abs=1.0)
    th = math.radians(abs(angle))
    assert odo.x_mm == pytest.approx(radius * math.sin(th), rel=0.02)
    assert odo.y_mm == pytest.approx(math.copysign(radius * (1 - math.cos(th)), angle), rel=0.03)


def test_climb_step_phases() -> None:
    p = Plant()
    act = ClimbStep({"surge": 100.0, "surge_time": 0.25, "low": 35.0, "climb": 100.0,
                     "stall": 0.2, "climb_time": 0.6}, ROBOT)
    act.start(p.tick)
    phases = []
    blocked_until = 1.0  # the "edge" holds the rear wheels from 0.4 s to 1.0 s
    for _ in range(1000):
        act.step(p.tick)
        if act.done:
            break
        phases.append((round(p.tick.t_s, 3), act.phase, p.tick.left_pct))
        if 0.4 <= p.tick.t_s < blocked_until:
            p.tick.t_s += 0.004  # time passes, the wheels do not turn
        else:
            p.advance()
    kinds = [ph for _, ph, _ in phases]
    assert kinds[0] == SETTLE and SURGE in kinds and SQUARE in kinds and kinds[-1] == CLIMB
    assert {pw for _, ph, pw in phases if ph == SETTLE} == {0.0}
    assert {pw for _, ph, pw in phases if ph == SURGE} == {100.0}
    t_square = next(t for t, ph, _ in phases if ph == SQUARE)
    t_climb = next(t for t, ph, _ in phases if ph == CLIMB)
    assert t_square == pytest.approx(SETTLE_S + 0.25, abs=0.005)
    assert t_climb == pytest.approx(0.4 + 0.2, abs=0.01)  # stall window after the block
    assert {pw for _, ph, pw in phases if ph == SQUARE} == {35.0}
    # still blocked until 1.0 s, then done once the rear wheels rolled ON_TOP_MM (7.3 mm/s per %)
    assert act.done and p.tick.t_s == pytest.approx(blocked_until + ON_TOP_MM / 730.0, abs=0.01)


def test_climb_step_counts_on_top_from_the_last_block() -> None:
    # a skewed robot: the first rear wheel gets up at 0.7 s, the robot rolls 20 mm and the
    # second wheel is blocked from 0.75 s to 0.9 s; done ON_TOP_MM after that, not before
    p = Plant()
    act = ClimbStep({"surge": 100.0, "surge_time": 0.25, "low": 35.0, "climb": 100.0,
                     "stall": 0.2, "climb_time": 0.6}, ROBOT)
    act.start(p.tick)
    for _ in range(1000):
        act.step(p.tick)
        if act.done:
            break
        if 0.4 <= p.tick.t_s < 0.7 or 0.75 <= p.tick.t_s < 0.9:
            p.tick.t_s += 0.004  # the wheels do not turn
        else:
            p.advance()
    assert act.done and p.tick.t_s == pytest.approx(0.9 + ON_TOP_MM / 730.0, abs=0.01)


def test_climb_step_gives_up_climbing_after_climb_time() -> None:
    p = Plant()
    act = ClimbStep({"surge": 100.0, "surge_time": 0.1, "low": 35.0, "climb": 100.0,
                     "stall": 0.1, "climb_time": 0.5}, ROBOT)
    act.start(p.tick)
    while not act.done and p.tick.t_s < 5.0:
        act.step(p.tick)
        if p.tick.t_s < 0.2 or act.done:
            p.advance()
        else:
            p.tick.t_s += 0.004  # blocked for good: the rear wheels never get up
    # wheels last moved at 0.2 s; stall window 0.1 s; then climb_time 0.5 s without getting up
    assert act.done and p.tick.t_s == pytest.approx(0.2 + 0.1 + 0.5, abs=0.01)


def test_search_line_swings_out_and_back_then_finds() -> None:
    # the line 30 mm to the right of the sensor, parallel to the heading
    sensor = ROBOT["wheelbase_mm"] + ROBOT["sensor_offset_mm"]
    p = Plant()

    def line_at_right(x: float, y: float) -> float:
        h = math.radians(p.tick.odo.heading_deg)
        sy = y + sensor * math.sin(h)
        return 0.0 if 20.0 <= sy <= 40.0 else 1.0

    p.light = line_at_right
    p.tick.light = 1.0
    act = SearchLine({"swing": 60.0, "speed": 30.0, "first": "left"}, ROBOT)
    p.run(act, limit_s=10.0)
    assert act.done and act.leg >= 2  # out left, back, then towards the right
    assert p.tick.light < 0.5


def test_search_line_swing_width() -> None:
    p = Plant()
    p.tick.light = 1.0
    act = SearchLine({"swing": 60.0, "speed": 30.0, "first": "right"}, ROBOT)
    act.start(p.tick)
    headings = []
    for _ in range(3000):
        act.step(p.tick)
        p.advance()
        headings.append(p.tick.odo.heading_deg)
    assert max(headings) == pytest.approx(60.0, abs=3.0)
    assert min(headings) == pytest.approx(-60.0, abs=3.0)
    assert act.leg >= 3


@pytest.mark.parametrize("offset", [-12.0, 0.0, 12.0])
def test_read_barcode_decodes_the_layout(offset: float) -> None:
    layout = (2, 0, 3, 1)
    code = (1, *bits_from_layout(layout), 1)
    lead = 50.0
    p = Plant()

    def bars(x: float, y: float) -> float:
        k = int((x - lead - offset) // 30.0)
        return 0.1 if 0 <= k < 10 and code[k] and x - lead - offset >= 0 else 0.9

    p.light = bars
    p.tick.light = 0.9
    act = ReadBarcode({"bits": 8, "bit_length": 30.0, "lead": lead, "speed": 25.0}, ROBOT)
    p.run(act)
    assert act.result == layout
    # one sample per encoder degree over lead + 10 bits: 350 mm / 0.712 mm
    assert len(act.positions) == pytest.approx(350 / MM_PER_DEG, rel=0.03)


def test_line_trace_follows_a_straight_edge() -> None:
    # line along +x, its left edge at y = 0 (the line lies at y > 0, right of the robot)
    p = Plant()
    sensor = ROBOT["wheelbase_mm"] + ROBOT["sensor_offset_mm"]

    def edge(x: float, y: float) -> float:
        h = math.radians(p.tick.odo.heading_deg)
        sy = y + sensor * math.sin(h) + 10.0  # start 10 mm left of the edge
        return min(1.0, max(0.0, 0.5 - sy / 8.0))  # 8 mm spot: a ramp across the edge

    p.light = edge
    p.tick.light = 1.0
    act = LineTrace({"edge": "left", "profile": AdvancedPID(
        {"kp": 3.0, "ki": 0.0, "kd": 0.0, "max": 60, "high": 60, "low": 20}), "speed": None,
        "threshold": None}, ROBOT)
    act.start(p.tick)
    ys = []
    for _ in range(1500):
        act.step(p.tick)
        p.advance()
        ys.append(p.tick.odo.y_mm + sensor * math.sin(math.radians(p.tick.odo.heading_deg)) + 10.0)
    assert max(abs(y) for y in ys[-500:]) < 8.0  # the sensor stays on the edge
    assert not act.done


def test_escape_stop_wait_reanchor() -> None:
    p = Plant()
    esc = Escape({"power": 100.0, "distance": 100.0}, ROBOT)
    p.run(esc)
    assert esc.done and travel(p) == pytest.approx(100.0, abs=4.0)
    tick = Tick(left_pct=50.0, right_pct=50.0, steer_deg_cmd=20.0)
    stop = Stop()
    stop.start(tick)
    assert stop.done and (tick.left_pct, tick.right_pct, tick.steer_deg_cmd) == (0.0, 0.0, 0.0)
    w = Wait({"time": 1.0})
    n = p.run(w)
    assert w.done and n * 0.004 == pytest.approx(1.0, abs=0.005)
    r = Reanchor({"course_distance": 3900.0})
    r.start(p.tick)
    assert r.done and p.tick.odo.distance_mm == 3900.0
