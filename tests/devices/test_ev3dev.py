"""The ev3dev adapter on the real python-ev3dev2, against a fake sysfs tree."""

from __future__ import annotations

from pathlib import Path

import pytest

from etrobo_dsl.devices.ev3dev import EV3DevDevice
from etrobo_dsl.devices.fakes.ev3_sysfs import FakeEV3Sysfs
from etrobo_dsl.devices.port import Device
from etrobo_dsl.errors import DeviceError
from etrobo_dsl.robot import load_robot


def test_is_a_device_port(ev3: EV3DevDevice) -> None:
    assert isinstance(ev3, Device)
    assert ev3.period_s == pytest.approx(0.010)  # the ev3 profile's 10 ms


def test_reads_every_sensor_through_the_library(ev3: EV3DevDevice, ev3_fake: FakeEV3Sysfs) -> None:
    ev3_fake.set_sensor("in3", "COL-REFLECT", 17)
    ev3_fake.set_sensor("in4", "US-DIST-CM", 42.0)
    ev3_fake.set_sensor("in2", "GYRO-RATE", -12)
    ev3_fake.set_sensor("in1", "TOUCH", 1)
    ev3_fake.battery_v = 7.9
    ev3_fake.advance(0.0)
    r = ev3.read()
    assert r.light_raw == 17  # raw COL-REFLECT, lighter = larger
    assert r.sonar_cm == 42.0  # US-DIST-CM: value0 in mm (decimals 1) scaled by the library
    assert r.gyro_dps == -12
    assert r.touch is True
    assert r.battery_v == pytest.approx(7.9)


def test_sensor_modes_are_set_by_the_adapter(ev3: EV3DevDevice, ev3_fake: FakeEV3Sysfs) -> None:
    ev3.read()
    ev3_fake.poll()
    assert ev3_fake.sensors["in3"].mode == "COL-REFLECT"
    assert ev3_fake.sensors["in2"].mode == "GYRO-RATE"
    assert ev3_fake.sensors["in4"].mode == "US-DIST-CM"


def test_drive_commands_reach_the_motors(ev3: EV3DevDevice, ev3_fake: FakeEV3Sysfs) -> None:
    ev3.read()
    ev3.write(60.0, -25.4, 0.0)
    ev3.sync()
    assert ev3_fake.motors["outB"].duty_sp == 60 and ev3_fake.motors["outB"].command == "run-direct"
    assert ev3_fake.motors["outC"].duty_sp == -25
    for _ in range(20):
        ev3.read()
        ev3.write(60.0, -25.0, 0.0)
        ev3.sync()
    r = ev3.read()
    assert r.enc_left_deg > 0 > r.enc_right_deg
    assert r.t_s == pytest.approx(21 * 0.010)


def test_steering_follows_the_nxtrike_rule_to_the_target(ev3: EV3DevDevice, ev3_fake: FakeEV3Sysfs) -> None:
    duties = []
    for _ in range(200):
        r = ev3.read()
        ev3.write(0.0, 0.0, 30.0)
        ev3_fake.poll()
        duties.append(ev3_fake.motors["outA"].duty_sp)
        ev3.sync()
    assert duties[0] == 75  # 3 x (30 deg x 8 counts) error, clamped to 75
    assert all(d == 0 or 30 <= abs(d) <= 75 for d in duties)
    assert abs(ev3.read().steer_deg - 30.0) <= 1.0  # within the dead band
    assert r.steer_deg > 0


def test_sonar_is_polled_no_faster_than_its_period(ev3: EV3DevDevice, ev3_fake: FakeEV3Sysfs) -> None:
    ev3_fake.set_sensor("in4", "US-DIST-CM", 100.0)
    assert ev3.read().sonar_cm == 100.0
    ev3_fake.set_sensor("in4", "US-DIST-CM", 30.0)
    ev3.sync()
    assert ev3.read().sonar_cm == 100.0  # 10 ms later: still the last measurement
    for _ in range(4):
        ev3.sync()
    assert ev3.read().sonar_cm == 30.0  # 40 ms profile period reached


def test_stop_all_stops_every_motor(ev3: EV3DevDevice, ev3_fake: FakeEV3Sysfs) -> None:
    ev3.read()
    ev3.write(80.0, 80.0, 20.0)
    ev3.sync()
    ev3.stop_all()
    for port in ("outA", "outB", "outC"):
        assert ev3_fake.last_command(port).value == "stop"
        assert ev3_fake.is_stopped(port)
    assert ev3_fake.motors["outB"].stop_action == "brake"
    ev3.write(10.0, 10.0, 0.0)  # a run after a stop starts the motors again
    assert not ev3_fake.is_stopped("outB")


def test_calibration_averages_the_reflected_light(ev3: EV3DevDevice, ev3_fake: FakeEV3Sysfs) -> None:
    ev3_fake.set_sensor("in3", "COL-REFLECT", 8)
    assert ev3.calibration_sample("black") == pytest.approx(8.0)
    ev3_fake.set_sensor("in3", "COL-REFLECT", 61)
    assert ev3.calibration_sample("white") == pytest.approx(61.0)
    assert "BLACK" in ev3.prompt.shown[0] and "WHITE" in ev3.prompt.shown[1]


def test_calibration_waits_for_the_touch_button(fake_root: Path) -> None:
    fake = FakeEV3Sysfs(fake_root)
    fake.set_sensor("in3", "COL-REFLECT", 9)
    presses = iter([0] * 5 + [1] * 3 + [0] * 100)
    fake.hooks.append(lambda f: f.sensors["in1"].values.__setitem__("TOUCH", next(presses)))
    dev = EV3DevDevice(load_robot("ev3"), sysfs_root=fake.root, clock=fake.clock, sleep=fake.sleep)
    t0 = fake.clock()
    assert dev.calibration_sample("black") == pytest.approx(9.0)
    assert fake.clock() - t0 >= 8 * dev.period_s  # waited for press and release, then sampled


@pytest.mark.parametrize("missing,words", [
    ({"motors": {"outA": "lego-ev3-m-motor", "outB": "lego-ev3-l-motor"}}, ["right drive motor", "outC"]),
    ({"sensors": {"in1": "lego-ev3-touch", "in2": "lego-ev3-gyro", "in4": "lego-ev3-us"}},
     ["colour sensor", "in3"]),
])
def test_absent_device_is_a_clear_error(fake_root: Path, missing: dict, words: list[str]) -> None:
    fake = FakeEV3Sysfs(fake_root, **missing)
    with pytest.raises(DeviceError) as err:
        EV3DevDevice(load_robot("ev3"), sysfs_root=fake.root, clock=fake.clock, sleep=fake.sleep)
    for word in words:
        assert word in str(err.value)
    assert "devices.ev3dev.ports" in str(err.value)  # the hint says where to change it


def test_no_device_tree_at_all(fake_root: Path) -> None:
    with pytest.raises(DeviceError, match="outB"):
        EV3DevDevice(load_robot("ev3"), sysfs_root=str(fake_root / "nothing"))


def test_device_root_is_restored_after_construction(ev3: EV3DevDevice) -> None:
    import ev3dev2

    assert ev3dev2.Device.DEVICE_ROOT_PATH == "/sys/class"


def test_a_failing_sensor_read_raises(ev3: EV3DevDevice, ev3_fake: FakeEV3Sysfs) -> None:
    ev3_fake.break_sensor("in3")
    with pytest.raises(ValueError):  # the library's own error; FailSafe turns it into DeviceError
        ev3.read()


def test_fake_tree_permission_bits_drive_the_library_open_mode(ev3: EV3DevDevice, ev3_fake: FakeEV3Sysfs) -> None:
    import stat

    motor = ev3_fake.motors["outB"].path
    assert stat.S_IMODE((motor / "command").stat().st_mode) == 0o220  # write-only, like ev3dev
    assert stat.S_IMODE((motor / "duty_cycle_sp").stat().st_mode) == 0o664
    assert stat.S_IMODE((motor / "address").stat().st_mode) == 0o444
    large = ev3._m["left_motor"]
    with pytest.raises(OSError):  # python-ev3dev2 opened the read-only attribute for reading only
        large.set_attr_string(None, "address", "outX")


def test_shorter_value_after_a_longer_one_is_exact(ev3: EV3DevDevice, ev3_fake: FakeEV3Sysfs) -> None:
    ev3.read()
    ev3.write(100.0, -100.0, 0.0)
    ev3.sync()
    ev3.write(-5.0, 7.0, 0.0)  # the library writes "-5" at offset 0 of a file that held "100"
    ev3.sync()
    assert ev3_fake.motors["outB"].duty_sp == -5
    assert ev3_fake.motors["outC"].duty_sp == 7


def test_a_differential_profile_drives_two_motors_and_no_steering(fake_root: Path) -> None:
    """hackev: motors on outC (left) and outB (right), no steering motor plugged in."""
    from tests.devices.conftest import Confirm

    fake = FakeEV3Sysfs(fake_root / "diff", motors={"outB": "lego-ev3-l-motor", "outC": "lego-ev3-l-motor"},
                        sensors={"in1": "lego-ev3-touch", "in2": "lego-ev3-color", "in3": "lego-ev3-us",
                                 "in4": "lego-ev3-gyro"})
    profile = load_robot("hackev")
    dev = EV3DevDevice(profile, sysfs_root=fake.root, clock=fake.clock, sleep=fake.sleep, prompt=Confirm())
    try:
        assert "steering" not in dev.config.sensors and "steer_motor" not in dev.config.ports
        for _ in range(20):
            dev.read()
            dev.write(50.0, -30.0, 25.0)  # a steering target is ignored
            dev.sync()
        r = dev.read()
        assert fake.motors["outC"].duty_sp == 50 and fake.motors["outB"].duty_sp == -30
        assert r.enc_left_deg > 0 > r.enc_right_deg
        assert r.steer_deg == 0.0
        dev.stop_all()
        fake.poll()
        assert {m.command for m in fake.motors.values()} == {"stop"}
    finally:
        dev.close()


def test_a_differential_profile_may_not_name_a_steering_motor(fake_root: Path) -> None:
    import dataclasses

    profile = load_robot("hackev")
    data = {**profile.data, "devices": {"ev3dev": {"ports": {"steer_motor": "outA"}}}}
    fake = FakeEV3Sysfs(fake_root / "diff2")
    with pytest.raises(DeviceError, match="no steering motor"):
        EV3DevDevice(dataclasses.replace(profile, data=data), sysfs_root=fake.root, clock=fake.clock,
                     sleep=fake.sleep)
