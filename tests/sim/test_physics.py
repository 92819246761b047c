"""Physics sanity against docs/facts.md, driving the simulator through the device port only."""

from __future__ import annotations

import math

import numpy as np
import pytest

from etrobo_dsl.sim import Simulator
from tests.sim.drive import drive
from tests.sim.manoeuvres import climb, wait_stall


@pytest.mark.parametrize("battery_v, low, high", [(9.0, 700.0, 760.0), (7.2, 560.0, 610.0)])
def test_top_speed_follows_battery(battery_v: float, low: float, high: float) -> None:
    # docs/facts.md: ~170 rpm no-load at 9 V, PWM 100, 81.6 mm wheel -> ~0.73 m/s; scaled by voltage
    sim = Simulator("straight", battery_v=battery_v)
    drive(sim, 100, 100, 0, 1.5)
    assert low <= sim.truth.speed_mm_s <= high


def test_encoder_distance_matches_true_distance() -> None:
    sim = Simulator("straight")
    x0 = sim.truth.x_mm
    drive(sim, 70, 70, 0, 3.0)
    r = sim.read()
    enc_mm = (r.enc_left_deg + r.enc_right_deg) / 2 * math.pi * 81.6 / 360
    true_mm = sim.truth.x_mm - x0
    assert true_mm > 1000
    assert abs(enc_mm - true_mm) / true_mm < 0.01


def _circle_radius(steer: float, left: float, right: float) -> float:
    sim = Simulator("circle")
    drive(sim, left, right, steer, 1.0)  # let the steering reach its target
    xs, ys = [], []
    for _ in range(1500):
        sim.read()
        sim.write(left, right, steer)
        assert sim.sync()
        xs.append(sim.truth.x_mm)
        ys.append(sim.truth.y_mm)
    x, y = np.array(xs), np.array(ys)
    # least-squares circle: x^2 + y^2 + D x + E y + F = 0
    (d, e, f), *_ = np.linalg.lstsq(np.c_[x, y, np.ones_like(x)], -(x * x + y * y), rcond=None)
    return float(math.sqrt(d * d / 4 + e * e / 4 - f))


def _matched(steer_deg: float, v_pct: float) -> tuple[float, float]:
    """Rear powers that agree with a left turn at ``steer_deg`` (no wheel slip)."""
    h = 75.0 * math.tan(math.radians(abs(steer_deg))) / 170.0  # (tread / 2) tan / wheelbase
    return v_pct * (1 - h), v_pct * (1 + h)


@pytest.mark.parametrize("steer", [-80.0, -40.0, -120.0])  # left: into the mat; -120 is clamped
def test_turning_radius_follows_steering_angle(steer: float) -> None:
    left, right = _matched(max(steer, -80.0), 20.0)
    radius = _circle_radius(steer, left, right)
    expected = 170.0 / math.tan(math.radians(min(abs(steer), 80.0)))  # wheelbase / tan(steer)
    assert radius == pytest.approx(expected, rel=0.08)


def test_equal_rear_powers_understeer_at_hard_steering() -> None:
    # without the electronic differential the rear motors resist the turn and the light
    # front wheel slides (docs/facts.md: high rearward centre of gravity)
    assert _circle_radius(-80.0, 20.0, 20.0) == pytest.approx(30.0, rel=0.08)  # slow: grip holds
    assert _circle_radius(-80.0, 40.0, 40.0) > 3 * 30.0  # faster: the front wheel slides


def test_steering_is_limited_and_takes_time() -> None:
    sim = Simulator("straight")
    drive(sim, 0, 0, 120, 0.1)
    assert 0 < sim.read().steer_deg < 80  # still slewing after 100 ms
    drive(sim, 0, 0, 120, 1.0)
    assert sim.read().steer_deg == 80.0  # +-80 deg limit


def test_step_blocks_a_robot_that_just_drives_into_it() -> None:
    sim = Simulator("step")
    drive(sim, 90, 90, 0, 2.5)
    first = sim.read().enc_left_deg
    drive(sim, 90, 90, 0, 0.5)
    assert sim.read().enc_left_deg == first  # encoders stopped against the edge
    assert sim.truth.boards == ("", "", "")
    assert sim.failure is None


def test_surge_manoeuvre_climbs_the_step() -> None:
    sim = Simulator("step")
    assert wait_stall(sim, 40, "right")
    assert climb(sim)
    assert sim.truth.boards == ("step", "step", "step")


def test_a_skewed_robot_squares_itself_on_the_climb_edge() -> None:
    # seed rear-wheel stop: the rear wheel that meets the edge first stands, the other
    # rolls on round it until it meets the edge too; both then climb together
    sim = Simulator("step")
    drive(sim, 40, 40, 0, 1.0)
    drive(sim, 40, 40, 12, 0.6)  # turn ~12 deg right of the line
    assert sim.truth.heading_deg < -8.0
    assert wait_stall(sim, 40, "right", 0.2, 6.0, trace=False)  # front wheel at the edge
    assert drive(sim, 100, 100, 0, 0.25)  # the surge lifts the front wheel
    assert sim.truth.boards == ("step", "", "")
    assert wait_stall(sim, 30, "right", 0.2, 3.0, trace=False)  # both rear wheels against it
    assert abs(sim.truth.heading_deg) < 1.0  # squared on the edge (the line's normal)
    assert drive(sim, 80, 80, 0, 0.4)
    assert sim.truth.boards == ("step", "step", "step") and sim.failure is None


def test_leaving_a_board_at_its_side_is_a_fall() -> None:
    sim = Simulator("step")
    assert wait_stall(sim, 40, "right")
    assert climb(sim)
    assert not drive(sim, 50, 50, 45, 3.0)  # turn off the board's side
    failure = sim.score()["failure"]
    assert failure["kind"] == "fall" and "step" in failure["where"]
    assert 1000 <= failure["s_mm"] <= 1700  # where along the line: at the board (s 1000..1600)


def test_descending_at_the_descent_edge_is_fine() -> None:
    sim = Simulator("step")
    assert wait_stall(sim, 40, "right")
    assert climb(sim)
    assert drive(sim, 50, 50, 0, 2.5)
    assert sim.truth.boards == ("", "", "") and sim.failure is None
    assert sim.score()["sections"][0]["cleared"]


def test_leaving_the_mat_is_a_course_out() -> None:
    sim = Simulator("straight")
    assert not drive(sim, 60, 60, -10, 10.0)  # a 1.9 m circle does not fit the 1 m mat
    assert sim.score()["failure"]["kind"] == "course_out"


def test_longer_control_periods_are_sub_stepped() -> None:
    from etrobo_dsl.robot import RobotProfile, load_robot

    slow = RobotProfile("nxtrike_10ms", {**load_robot("nxtrike").data, "period_ms": 10})
    sim = Simulator("straight", robot=slow)  # 10 ms period -> 2 physics steps of 5 ms
    assert sim.period_s == 0.01 and sim.substeps == 2
    drive(sim, 50, 50, 0, 1.0)
    assert sim.read().t_s == pytest.approx(1.0) and sim.truth.speed_mm_s > 300
