"""Unit tests of the control mechanisms' formulas."""

from __future__ import annotations

import math

import pytest

from etrobo_dsl.errors import DeviceError
from etrobo_dsl.mechanisms.base import Odometry, Tick
from etrobo_dsl.mechanisms.control.advanced_pid import AdvancedPID, quadratic_power
from etrobo_dsl.mechanisms.control.battery import compensate, compensation_factor
from etrobo_dsl.mechanisms.control.circle import circle_wheels, inner_outer_ratio, min_radius_mm
from etrobo_dsl.mechanisms.control.normalise import Normaliser, normalise, threshold_raw
from etrobo_dsl.mechanisms.control.odometry import OdometryEstimator, reanchor, wheel_distance_mm
from etrobo_dsl.mechanisms.control.pid import DERIVATIVE_TAU_S, PID
from etrobo_dsl.mechanisms.control.steering import (
    heading_change_deg, radius_from_steer, steer_for_radius, steer_from_wheels, wheels_for_steer)


@pytest.mark.parametrize("black,white,raw,expected", [
    (591, 542, 591, 0.0), (591, 542, 542, 1.0), (591, 542, 566.5, 0.5),  # NXT: darker = larger
    (10, 90, 10, 0.0), (10, 90, 90, 1.0), (10, 90, 30, 0.25),  # brighter = larger
    (591, 542, 600, -9 / 49),  # darker than the calibrated black: below 0, not clamped
])
def test_normalise_either_sign(black: float, white: float, raw: float, expected: float) -> None:
    assert normalise(raw, black, white) == pytest.approx(expected)
    assert Normaliser(black, white)(raw) == pytest.approx(expected)


@pytest.mark.parametrize("black,white,frac,raw", [(591, 542, 0.5, 566.5), (10, 90, 0.25, 30)])
def test_threshold_from_calibration(black: float, white: float, frac: float, raw: float) -> None:
    assert threshold_raw(black, white, frac) == pytest.approx(raw)
    assert normalise(threshold_raw(black, white, frac), black, white) == pytest.approx(frac)


def test_calibration_without_contrast_is_refused_with_a_hint() -> None:
    with pytest.raises(DeviceError) as exc:
        Normaliser(500, 500)
    assert exc.value.hint


@pytest.mark.parametrize("nominal,measured,power,limit,expected", [
    (9.0, 9.0, 50, 100, 50), (9.0, 7.2, 50, 100, 62.5), (9.0, 7.2, -80, 100, -100),
    (9.0, 7.2, 90, 100, 100), (9.0, 0.0, 40, 100, 40), (9.0, 10.0, 50, 100, 45),
    (9.0, 3.0, 20, 100, 30),  # factor capped at 1.5
])
def test_battery_compensation(nominal: float, measured: float, power: float, limit: float,
                              expected: float) -> None:
    assert compensate(power, compensation_factor(nominal, measured), limit) == pytest.approx(expected)


@pytest.mark.parametrize("dl,dr,tread,expected", [
    (10.0, 0.0, 150.0, 10 * 180 / math.pi / 150), (0.0, 10.0, 150.0, -10 * 180 / math.pi / 150),
    (5.0, 5.0, 150.0, 0.0), (math.pi * 75, -math.pi * 75, 150.0, 180.0),  # spin half a turn
])
def test_seed_heading_change(dl: float, dr: float, tread: float, expected: float) -> None:
    assert heading_change_deg(dl, dr, tread) == pytest.approx(expected)


@pytest.mark.parametrize("steer", [-60.0, -30.0, -5.0, 0.0, 5.0, 30.0, 60.0])
def test_steering_and_wheel_ratio_agree(steer: float) -> None:
    left, right = wheels_for_steer(50.0, steer, 150.0, 170.0)
    assert (left + right) / 2 == pytest.approx(50.0)
    assert steer_from_wheels(left, right, 150.0, 170.0, 80.0) == pytest.approx(steer)
    # the rear wheels' ratio is the ratio of their radii about the turn centre
    if steer:
        r = radius_from_steer(steer, 170.0)
        assert left / right == pytest.approx((r + 75.0) / (r - 75.0))


@pytest.mark.parametrize("left,right,expected", [
    (50, 50, 0.0), (50, -50, 80.0), (-50, 50, -80.0), (100, 0, 80.0 if math.degrees(
        math.atan(170 * 2 / 150)) > 80 else math.degrees(math.atan(170 * 2 / 150))),
    (0, 0, 0.0),
])
def test_steer_from_wheels_edge_cases(left: float, right: float, expected: float) -> None:
    assert steer_from_wheels(left, right, 150.0, 170.0, 80.0) == pytest.approx(expected)


def test_steer_from_wheels_reversing_keeps_the_geometry() -> None:
    # backing up with the left wheel faster (in magnitude) turns the other way
    fwd = steer_from_wheels(60, 40, 150, 170, 80)
    rev = steer_from_wheels(-60, -40, 150, 170, 80)
    assert fwd > 0 and rev == pytest.approx(fwd)


def test_wheels_for_steer_scales_down_to_the_limit() -> None:
    left, right = wheels_for_steer(80.0, 70.0, 150.0, 170.0, 100.0)
    assert max(abs(left), abs(right)) == pytest.approx(100.0)
    assert steer_from_wheels(left, right, 150.0, 170.0, 80.0) == pytest.approx(70.0)


@pytest.mark.parametrize("radius,tread,ratio", [(300, 150, 225 / 375), (75, 150, 0.0), (1e9, 150, 1.0)])
def test_circle_ratio_is_a_over_a_plus_d(radius: float, tread: float, ratio: float) -> None:
    a = radius - tread / 2
    assert inner_outer_ratio(radius, tread) == pytest.approx(a / (a + tread)) == pytest.approx(ratio)


@pytest.mark.parametrize("right", [True, False])
def test_circle_wheels_match_the_steering(right: bool) -> None:
    left, rgt, steer = circle_wheels(300.0, 60.0, 150.0, 170.0, right)
    assert max(left, rgt) == 60.0
    assert steer_from_wheels(left, rgt, 150.0, 170.0, 80.0) == pytest.approx(steer)
    assert (steer > 0) == right
    assert abs(radius_from_steer(steer, 170.0)) == pytest.approx(300.0)
    assert steer_for_radius(-300.0, 170.0) == pytest.approx(-abs(steer))


def test_min_radius_from_the_steering_limit() -> None:
    assert min_radius_mm(80.0, 170.0) == pytest.approx(170.0 / math.tan(math.radians(80.0)))


def test_wheel_distance_formula() -> None:
    assert wheel_distance_mm(360.0, 81.6) == pytest.approx(81.6 * math.pi)


def test_odometry_straight_then_arc_then_reanchor() -> None:
    odo = Odometry()
    est = OdometryEstimator(81.6, 150.0)
    est.update(odo, 100.0, 100.0, 0.004)  # first call only sets the reference
    assert odo.distance_mm == 0.0
    for k in range(1, 361):
        est.update(odo, 100.0 + k, 100.0 + k, 0.004)
    assert odo.distance_mm == pytest.approx(81.6 * math.pi)
    assert odo.x_mm == pytest.approx(81.6 * math.pi) and odo.y_mm == pytest.approx(0.0, abs=1e-9)
    assert odo.heading_deg == 0.0
    assert odo.speed_mm_s == pytest.approx(81.6 * math.pi / 360 / 0.004, rel=1e-3)
    # a quarter circle to the right: the left wheel on radius R + 75, the right on R - 75
    R, mm = 300.0, 81.6 * math.pi / 360
    el, er = 460.0, 460.0
    steps = 2000
    for _ in range(steps):
        el += (math.pi / 2) * (R + 75) / steps / mm
        er += (math.pi / 2) * (R - 75) / steps / mm
        est.update(odo, el, er, 0.004)
    assert odo.heading_deg == pytest.approx(90.0)
    assert odo.x_mm == pytest.approx(81.6 * math.pi + R, rel=1e-4)
    assert odo.y_mm == pytest.approx(R, rel=1e-4)  # + y = to the start pose's right
    wheels = odo.left_mm, odo.right_mm
    reanchor(odo, 5000.0)
    assert odo.distance_mm == 5000.0 and (odo.left_mm, odo.right_mm) == wheels


def _tick(light: float, threshold: float = 0.5) -> Tick:
    return Tick(light=light, threshold=threshold, dt_s=0.004)


def test_pid_terms() -> None:
    pid = PID({"kp": 2.0, "ki": 10.0, "kd": 0.1})
    assert pid.step(10.0, 0.004) == pytest.approx(2 * 10 + 10 * 10 * 0.004)  # no D on the first
    a = 0.004 / (DERIVATIVE_TAU_S + 0.004)  # the derivative's first-order filter
    assert pid.step(20.0, 0.004) == pytest.approx(2 * 20 + 10 * 30 * 0.004 + 0.1 * a * 10 / 0.004)
    pid.reset()
    assert pid.step(5.0, 0.004) == pytest.approx(10 + 10 * 5 * 0.004)


def test_pid_derivative_settles_on_a_ramp() -> None:
    pid = PID({"kp": 0.0, "kd": 1.0})
    for k in range(200):  # error rising 100 %/s: the filtered derivative reaches 100
        u = pid.step(k * 0.4, 0.004)
    assert u == pytest.approx(100.0, rel=1e-3)


def test_pid_integral_is_bounded() -> None:
    pid = PID({"kp": 0.0, "ki": 1.0})
    for _ in range(100000):
        u = pid.step(50.0, 0.004)
    assert u == pytest.approx(100.0)


@pytest.mark.parametrize("edge,light,faster", [
    (1.0, 0.2, "right"),  # left edge, on black: drifted right onto the line, turn left
    (1.0, 0.8, "left"), (-1.0, 0.2, "left"), (-1.0, 0.8, "right"), (1.0, 0.5, "none")])
def test_pid_turns_towards_the_edge(edge: float, light: float, faster: str) -> None:
    left, right = PID({"kp": 1.0, "speed": 50.0}).wheels(_tick(light), edge, 0.5, None)
    assert (left + right) / 2 == pytest.approx(50.0)
    assert {"left": left > right, "right": right > left, "none": left == right}[faster]


def test_pid_inner_wheel_never_reverses() -> None:
    left, right = PID({"kp": 10.0, "speed": 40.0}).wheels(_tick(0.0), 1.0, 0.5, None)
    assert (left, right) == (0.0, 80.0)


PROFILES = [(100, 100, 84), (80, 80, 32), (65, 65, 26)]  # the seed's straight/curve/sharp


@pytest.mark.parametrize("mx,high,low", PROFILES)
@pytest.mark.parametrize("edge", [1.0, -1.0])
def test_advanced_pid_reaches_max_then_high_low(mx: float, high: float, low: float, edge: float) -> None:
    ctl = AdvancedPID({"kp": 1.0, "max": mx, "high": high, "low": low})
    assert ctl.wheels(_tick(0.5), edge, 0.5, None) == (mx, mx)  # on the threshold
    ctl.reset()
    left, right = ctl.wheels(_tick(0.0), edge, 0.5, None)  # full black
    # left edge on black: turn left, the right wheel is the outer (high) one
    assert (left, right) == ((low, high) if edge > 0 else (high, low))
    ctl.reset()
    left, right = ctl.wheels(_tick(1.0), edge, 0.5, None)  # full white: the other way
    assert (left, right) == ((high, low) if edge > 0 else (low, high))


def test_advanced_pid_is_quadratic_in_the_deviation() -> None:
    ctl = AdvancedPID({"kp": 1.0, "max": 80, "high": 80, "low": 32})
    inner_half, _ = ctl.wheels(_tick(0.75, 0.5), -1.0, 0.5, None)  # right edge, half-way to white: turn left
    assert inner_half == pytest.approx(80 - (80 - 32) * 0.25)
    assert quadratic_power(80, 32, 2.0) == 32  # ratio clamped at full deviation


def test_advanced_pid_full_deviation_depends_on_the_side_of_the_threshold() -> None:
    ctl = AdvancedPID({"kp": 1.0, "max": 80, "high": 80, "low": 32})
    # threshold 0.3: full black is 30 % away, full white 70 %
    assert min(ctl.wheels(_tick(0.0, 0.3), 1.0, 0.3, None)) == pytest.approx(32)
    ctl.reset()
    assert min(ctl.wheels(_tick(1.0, 0.3), 1.0, 0.3, None)) == pytest.approx(32)


def test_advanced_pid_speed_overrides_max_and_keeps_the_shape() -> None:
    ctl = AdvancedPID({"kp": 1.0, "max": 80, "high": 80, "low": 32})
    assert ctl.wheels(_tick(0.5), 1.0, 0.5, 40.0) == (40.0, 40.0)
    ctl.reset()
    assert sorted(ctl.wheels(_tick(0.0), 1.0, 0.5, 40.0)) == [pytest.approx(16.0), pytest.approx(40.0)]
