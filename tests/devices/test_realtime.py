"""Real-time pacing and overrun accounting, on a simulated clock (no timed tests)."""

from __future__ import annotations

import pytest

from etrobo_dsl.devices.config import device_config
from etrobo_dsl.devices.ev3dev import DEFAULT_PORTS
from etrobo_dsl.devices.realtime import LoopTimer, format_timing
from etrobo_dsl.devices.steering import SteeringRule
from etrobo_dsl.errors import DeviceError
from etrobo_dsl.robot import RobotProfile, load_robot


class SimClock:
    def __init__(self) -> None:
        self.t = 100.0
        self.sleeps: list[float] = []

    def __call__(self) -> float:
        return self.t

    def sleep(self, dt: float) -> None:
        self.sleeps.append(dt)
        self.t += dt


def test_sleeps_to_each_deadline_and_counts_overruns() -> None:
    clock = SimClock()
    timer = LoopTimer(0.010, clock, clock.sleep)
    timer.start()
    work = [0.002, 0.004, 0.013, 0.001, 0.0]  # the third tick overruns its 10 ms
    for w in work:
        clock.t += w
        timer.wait()
    assert clock.sleeps == pytest.approx([0.008, 0.006, 0.009, 0.010])  # no sleep after the overrun
    t = timer.timing()
    assert t["ticks"] == 5 and t["deadlines_missed"] == 1
    assert t["max_loop_ms"] == pytest.approx(13.0)
    assert t["mean_loop_ms"] == pytest.approx(4.0)
    assert "1 of 5 deadlines missed" in format_timing(t)


def test_deadlines_do_not_drift() -> None:
    clock = SimClock()
    timer = LoopTimer(0.004, clock, clock.sleep)
    timer.start()
    for _ in range(1000):
        clock.t += 0.001
        timer.wait()
    assert clock.t - 100.0 == pytest.approx(4.0)  # 1000 periods exactly
    assert timer.elapsed_s() == pytest.approx(4.0)


@pytest.mark.parametrize("target,measured,pwm", [
    (30.0, 0.0, 75.0), (-30.0, 0.0, -75.0), (2.0, 0.0, 48.0), (1.0, 0.0, 30.0), (-1.5, 0.0, -36.0),
    (0.5, 0.0, 0.0), (90.0, 78.0, 48.0), (90.0, 80.0, 0.0),
])
def test_nxtrike_steering_rule(target: float, measured: float, pwm: float) -> None:
    assert SteeringRule().pwm(target, measured) == pytest.approx(pwm)


def test_profile_ports_override_defaults() -> None:
    cfg = device_config(load_robot("ev3"), "ev3dev", DEFAULT_PORTS)
    assert cfg.ports["steer_motor"] == "outA" and cfg.period_s == pytest.approx(0.010)
    assert set(cfg.sensors) >= {"light", "sonar", "gyro", "touch", "encoders"}
    unplugged = RobotProfile("x", {"name": "x", "devices": {"ev3dev": {"ports": {"gyro": None}}}})
    assert "gyro" not in device_config(unplugged, "ev3dev", DEFAULT_PORTS).sensors


@pytest.mark.parametrize("section,match", [
    ({"ports": {"gyroscope": "in2"}}, "unknown port role"),
    ({"ports": {"left_motor": None}}, "needs left_motor"),
    ({"period_ms": 0}, "period_ms"),
    ({"period_ms": "fast"}, "number"),
])
def test_bad_device_sections(section: dict, match: str) -> None:
    profile = RobotProfile("x", {"name": "x", "devices": {"ev3dev": section}})
    with pytest.raises(DeviceError, match=match):
        device_config(profile, "ev3dev", DEFAULT_PORTS)
