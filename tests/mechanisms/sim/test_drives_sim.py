"""Every action of the catalog on both drives, in the simulator: the NXTrike (a steered
trike) and ``spike`` (a differential drive). Each scenario checks what the action is
for on that robot; an action without a scenario here fails the completeness test, and
what one drive lacks (``steer=``, ``steering``) is refused by the linter
(tests/lint/test_drives.py)."""

from __future__ import annotations

import dataclasses
import math
from typing import Callable

import pytest

from etrobo_dsl.catalog import Kind, default_catalog
from etrobo_dsl.mechanisms.control.pid import PID
from etrobo_dsl.mechanisms.registry import ACTIONS
from etrobo_dsl.sim.course import load_course
from etrobo_dsl.sim.geometry import Pose
from tests.mechanisms.sim.harness import Loop, Phase

pytest.importorskip("pymunk")

ROBOTS = ("nxtrike", "spike")
SLOW = {"kp": 1.0, "kd": 0.05, "speed": 30.0}


def _act(name: str, loop: Loop, **args: object):  # type: ignore[no-untyped-def]
    return ACTIONS[name](args, loop.robot)


def _done(loop: Loop, action, timeout_s: float = 10.0) -> None:  # type: ignore[no-untyped-def]
    res = loop.run([Phase(action, until=None, timeout_s=timeout_s)])[0]
    assert res.ended_by == "done", res
    assert loop.sim.truth.failure is None


def _trace(loop: Loop, until: Callable[..., bool], timeout_s: float = 20.0) -> None:
    trace = _act("line_trace", loop, edge="left", profile=PID(SLOW))
    res = loop.run([Phase(trace, until=until, timeout_s=timeout_s)])[0]
    assert res.ended_by == "until", res


def _line_gap(loop: Loop) -> float:
    """Distance of the light sensor from the line's centre (ground truth)."""
    pts, _ = loop.sim.course.line.samples(5.0)
    sx, sy = loop.sim.pose_of("sensor")
    return float(((pts[:, 0] - sx) ** 2 + (pts[:, 1] - sy) ** 2).min() ** 0.5)


def _turned(loop: Loop, th0: float) -> float:
    return math.degrees(th0 - loop.sim.th)  # + = right


def line_trace(robot: str) -> None:
    loop = Loop("oval", robot=robot)
    _trace(loop, lambda t: t.odo.distance_mm >= 2400.0)  # the straight and into the curve
    assert loop.sim.course_distance_mm() > 2200.0 and _line_gap(loop) < 25.0


def drive(robot: str) -> None:
    loop = Loop("straight", robot=robot)
    x0 = loop.sim.x
    _done(loop, _act("drive", loop, left=50.0, right=50.0, distance=300.0))
    assert loop.sim.x - x0 == pytest.approx(300.0, abs=30.0)
    th0 = loop.sim.th
    # a right arc: the trike steers to agree with the wheels, spike has no steer=
    steer = 0.0 if robot == "spike" else 30.0
    _done(loop, _act("drive", loop, steer=steer, left=60.0, right=20.0, time=0.5))
    assert _turned(loop, th0) > 10.0


def straight(robot: str) -> None:
    loop = Loop("straight", robot=robot)
    x0, th0 = loop.sim.x, loop.sim.th
    _done(loop, _act("straight", loop, distance=500.0, speed=50.0))
    assert loop.sim.x - x0 == pytest.approx(500.0, abs=40.0)
    assert abs(_turned(loop, th0)) < 3.0
    _done(loop, _act("straight", loop, distance=-200.0, speed=40.0))
    assert loop.sim.x - x0 == pytest.approx(300.0, abs=50.0)


def turn(robot: str) -> None:
    loop = Loop("oval", robot=robot)
    x0, y0, th0 = loop.sim.x, loop.sim.y, loop.sim.th
    _done(loop, _act("turn", loop, angle=-90.0, speed=40.0))  # to the left, inside the mat
    assert _turned(loop, th0) == pytest.approx(-90.0, abs=10.0)
    moved = math.hypot(loop.sim.x - x0, loop.sim.y - y0)
    if robot == "spike":
        assert moved < 10.0  # a pivot on the spot
    else:
        assert moved > 20.0  # the trike's tightest arc (30 mm radius at the rear axle)


def circle_turn(robot: str) -> None:
    loop = Loop("oval", robot=robot)
    x0, y0, th0 = loop.sim.x, loop.sim.y, loop.sim.th
    _done(loop, _act("circle_turn", loop, angle=-180.0, radius=300.0, speed=50.0), 15.0)
    assert _turned(loop, th0) == pytest.approx(-180.0, abs=12.0)
    # half a circle: the axle centre ends a diameter away from where it began
    assert math.hypot(loop.sim.x - x0, loop.sim.y - y0) == pytest.approx(600.0, rel=0.1)


def climb_step(robot: str) -> None:
    loop = Loop("step", robot=robot)
    edge_x = 300.0 + 1000.0  # step.yaml: the board's entry edge
    _trace(loop, lambda t: loop.sim.pose_of("sensor")[0] >= edge_x - 40.0)
    _done(loop, _act("climb_step", loop, surge=100.0, surge_time=0.25, low=35.0, climb=100.0,
                     stall=0.2, climb_time=0.6))
    assert loop.sim.truth.boards == ("step",) * 3


def search_line(robot: str) -> None:
    course = dataclasses.replace(load_course("straight"), start=Pose(300.0, 530.0, 0.0))
    loop = Loop(course, robot=robot)  # 30 mm left of the line
    search = _act("search_line", loop, swing=60.0, speed=30.0, first="right")
    _done(loop, search)
    assert search.leg == 0 and abs(loop.sim.pose_of("sensor")[1] - 500.0) <= 15.0


def read_barcode(robot: str) -> None:
    loop = Loop("barcode", robot=robot)
    start_bit_x = 300.0 + 780.0  # barcode.yaml: layout (1, 3, 0, 2)
    _trace(loop, lambda t: loop.sim.pose_of("sensor")[0] >= 300.0 + 500.0 - 40.0)
    _done(loop, _act("climb_step", loop, surge=100.0, surge_time=0.25, low=35.0, climb=100.0,
                     stall=0.2, climb_time=0.6))
    trace = _act("line_trace", loop, edge="left", profile=PID({"kp": 1.0, "kd": 0.05, "speed": 20.0}))
    loop.run([Phase(trace, until=lambda t: loop.sim.pose_of("sensor")[0] >= start_bit_x - 60.0,
                    timeout_s=5.0)])
    lead = start_bit_x - loop.sim.pose_of("sensor")[0]
    read = _act("read_barcode", loop, bits=8, bit_length=30.0, lead=lead, speed=25.0)
    _done(loop, read)
    assert read.result == (1, 3, 0, 2)


def plan_route(robot: str) -> None:
    follow_route(robot)  # planned and driven together


def follow_route(robot: str) -> None:
    from etrobo_dsl.mechanisms.running.route import APPROACH_CELLS, CELL_MM

    layout = (1, 3, 0, 2)
    loop = Loop("grid", robot=robot, layout=layout)
    _trace(loop, lambda t: t.odo.distance_mm >= 700.0 - APPROACH_CELLS * CELL_MM)
    plan = _act("plan_route", loop, layout=layout, exit_side="right", approach=520.0,
                board_width=0.0, board_gap=0.0)
    _done(loop, plan, 1.0)
    _done(loop, _act("follow_route", loop, route=plan.result, cell=CELL_MM, speed=40.0), 15.0)
    assert loop.sim.truth.contacts == () and loop.sim.x > 900.0 + 4 * 260.0


def escape(robot: str) -> None:
    loop = Loop("straight", robot=robot)
    x0 = loop.sim.x
    _done(loop, _act("escape", loop, power=100.0, distance=150.0))
    assert loop.sim.x - x0 == pytest.approx(150.0, abs=40.0)


def stop(robot: str) -> None:
    loop = Loop("straight", robot=robot)
    _done(loop, _act("drive", loop, left=60.0, right=60.0, time=0.5))
    loop.run([Phase(_act("stop", loop), until=lambda t: t.t_s > 1.5, timeout_s=2.0)])
    assert abs(loop.sim.truth.speed_mm_s) < 1.0


def wait(robot: str) -> None:
    loop = Loop("straight", robot=robot)
    x0, t0 = loop.sim.x, loop.sim.t
    _done(loop, _act("wait", loop, time=0.5))
    assert loop.sim.t - t0 == pytest.approx(0.5, abs=0.05) and loop.sim.x == x0


def reanchor(robot: str) -> None:
    loop = Loop("straight", robot=robot)
    _done(loop, _act("reanchor", loop, course_distance=1234.0))
    assert loop.tick.odo.distance_mm == 1234.0


SCENARIOS: dict[str, Callable[[str], None]] = {f.__name__: f for f in (
    line_trace, drive, straight, turn, circle_turn, climb_step, search_line, read_barcode,
    plan_route, follow_route, escape, stop, wait, reanchor)}


def test_every_action_has_a_scenario_on_every_drive_it_supports() -> None:
    actions = {p.name for p in default_catalog().of_kind(Kind.ACTION)}
    assert actions == set(SCENARIOS)
    for p in default_catalog().of_kind(Kind.ACTION):
        assert set(p.drives) == {"steered_trike", "differential"}, p.name  # both run here


@pytest.mark.parametrize("robot", ROBOTS)
@pytest.mark.parametrize("name", sorted(set(SCENARIOS) - {"plan_route"}))
def test_action_on_both_drives(name: str, robot: str) -> None:
    SCENARIOS[name](robot)
