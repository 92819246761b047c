"""The differential-drive model (sim/differential.py): top speed from the motor model,
pivot on the spot, turning radius from the wheel-speed ratio, encoder counts and the
odometry's error over a lap, for the two-wheel profiles ``spike`` and ``hackev``."""

from __future__ import annotations

import dataclasses
import math

import pytest

from etrobo_dsl.robot import load_robot

pytest.importorskip("pymunk")

from etrobo_dsl.sim import Simulator, load_course  # noqa: E402
from etrobo_dsl.sim.geometry import Pose  # noqa: E402
from tests.sim.drive import drive  # noqa: E402


def _nominal(robot: str, course: str = "straight", start: Pose | None = None) -> Simulator:
    """A run at the motor's nominal voltage (so PWM 100 % gives the no-load speed)."""
    c = load_course(course)
    if start is not None:
        c = dataclasses.replace(c, start=start)
    return Simulator(course=c, robot=robot, battery_v=load_robot(robot).section("motor")["nominal_v"])


def _v0(robot: str) -> float:
    """No-load surface speed from the profile: rpm / 60 x pi x wheel diameter (mm/s)."""
    p = load_robot(robot)
    return p.section("motor")["no_load_rpm"] / 60.0 * math.pi * p.section("geometry")["wheel_diameter_mm"]


@pytest.mark.parametrize("robot", ["spike", "hackev"])
def test_top_speed_is_the_motor_models(robot: str) -> None:
    sim = _nominal(robot, "oval")
    assert drive(sim, 100, 100, 0, 1.0)  # 20 time constants: at speed
    x0, y0, t0 = sim.x, sim.y, sim.t
    assert drive(sim, 100, 100, 0, 0.5)
    speed = math.hypot(sim.x - x0, sim.y - y0) / (sim.t - t0)
    assert speed == pytest.approx(_v0(robot), rel=0.01)  # spike 489 mm/s, hackev 890 mm/s
    # half power, half speed (the model is linear in PWM)
    assert drive(sim, 50, 50, 0, 1.0)
    assert sim.truth.speed_mm_s == pytest.approx(0.5 * _v0(robot), rel=0.01)


@pytest.mark.parametrize("robot", ["spike", "hackev"])
@pytest.mark.parametrize("power", [30.0, -60.0])
def test_pivot_turns_on_the_spot(robot: str, power: float) -> None:
    sim = _nominal(robot, "oval")
    x0, y0, th0 = sim.x, sim.y, sim.th
    assert drive(sim, power, -power, 0, 2.0)
    assert math.hypot(sim.x - x0, sim.y - y0) < 3.0  # the axle centre stays put
    turned = math.degrees(th0 - sim.th)  # + = clockwise (right), the left wheel forwards
    tread = load_robot(robot).section("geometry")["tread_mm"]
    rate = 2.0 * power / 100.0 * _v0(robot) / tread  # rad/s once at speed
    assert turned == pytest.approx(math.degrees(rate * 2.0), rel=0.05)  # minus the spin-up
    assert sim.read().steer_deg == 0.0  # no steering motor


@pytest.mark.parametrize("left,right", [(60.0, 30.0), (20.0, 80.0), (50.0, -10.0)])
def test_turning_radius_from_the_wheel_speed_ratio(left: float, right: float) -> None:
    sim = _nominal("spike", "oval", Pose(1500.0, 900.0, 0.0))  # mid-mat: room to circle
    assert drive(sim, left, right, 0, 1.0)
    pts = []
    for _ in range(200):
        assert drive(sim, left, right, 0, 0.02)
        pts.append((sim.x, sim.y))
    # the circle through the points: centre by least squares, radius the mean distance
    n = len(pts)
    mx, my = sum(p[0] for p in pts) / n, sum(p[1] for p in pts) / n
    suu = sum((p[0] - mx) ** 2 for p in pts)
    svv = sum((p[1] - my) ** 2 for p in pts)
    suv = sum((p[0] - mx) * (p[1] - my) for p in pts)
    suuu = sum((p[0] - mx) ** 3 + (p[0] - mx) * (p[1] - my) ** 2 for p in pts) / 2
    svvv = sum((p[1] - my) ** 3 + (p[1] - my) * (p[0] - mx) ** 2 for p in pts) / 2
    det = suu * svv - suv * suv
    uc, vc = (suuu * svv - svvv * suv) / det, (svvv * suu - suuu * suv) / det
    radius = sum(math.hypot(p[0] - mx - uc, p[1] - my - vc) for p in pts) / n
    tread = load_robot("spike").section("geometry")["tread_mm"]
    want = tread / 2.0 * abs(left + right) / abs(left - right)  # R = d/2 (vl + vr)/(vl - vr)
    assert radius == pytest.approx(want, rel=0.02)


def test_encoders_count_wheel_degrees() -> None:
    sim = _nominal("spike")
    r0 = sim.read()
    x0 = sim.x
    assert drive(sim, 40, 40, 0, 2.0)
    assert drive(sim, 0, 0, 0, 0.5)  # stopped: no rolling between the reading and the pose
    r = sim.read()
    diameter = load_robot("spike").section("geometry")["wheel_diameter_mm"]
    want = (sim.x - x0) / (math.pi * diameter) * 360.0  # 1 count per wheel degree
    for counts in (r.enc_left_deg - r0.enc_left_deg, r.enc_right_deg - r0.enc_right_deg):
        assert counts == float(int(counts))  # whole counts
        assert abs(counts - want) <= 1.0


def test_odometry_error_over_a_lap_of_the_oval() -> None:
    """Line tracing one 6.17 m lap on encoders alone (no re-anchoring): the pose estimate
    ends within 1 % of the lap of the truth, the heading within 2 deg."""
    from etrobo_dsl.mechanisms.control.pid import PID
    from etrobo_dsl.mechanisms.running.line_trace import LineTrace
    from tests.mechanisms.sim.harness import Loop, Phase

    loop = Loop("oval", robot="spike")
    sim = loop.sim
    x0, y0, th0 = sim.x, sim.y, sim.th
    trace = LineTrace({"edge": "left", "profile": PID({"kp": 0.8, "kd": 0.05, "speed": 40.0})},
                      loop.robot)
    res = loop.run([Phase(trace, until=lambda t: t.odo.distance_mm >= 6170.0, timeout_s=60.0)])[0]
    assert res.ended_by == "until"
    odo = loop.tick.odo
    # the truth in the odometry's frame: x along the start heading, y to its right
    dx, dy = sim.x - x0, sim.y - y0
    tx = dx * math.cos(th0) + dy * math.sin(th0)
    ty = dx * math.sin(th0) - dy * math.cos(th0)
    error = math.hypot(odo.x_mm - tx, odo.y_mm - ty)
    assert error < 0.01 * odo.distance_mm, error
    heading_true = math.degrees(th0 - sim.th)  # + = turned right; a lap: about -360
    assert heading_true == pytest.approx(-360.0, abs=20.0)
    assert abs(odo.heading_deg - heading_true) < 2.0
