"""The nxt adapter on the real nxt-python, against a fake brick behind its socket interface."""

from __future__ import annotations

import time

import pytest

from etrobo_dsl.devices.fakes.nxt_brick import FakeNXT, FakeNXTBackend
from etrobo_dsl.devices.nxt import NXTDevice, locator_kwargs
from etrobo_dsl.devices.port import Device
from etrobo_dsl.errors import DeviceError
from etrobo_dsl.robot import load_robot


def test_is_a_device_port_at_the_profile_period(nxt_dev: NXTDevice) -> None:
    assert isinstance(nxt_dev, Device)
    assert nxt_dev.period_s == pytest.approx(0.050)  # nxtrike devices.nxt.period_ms


def test_reads_sensors_through_direct_commands(nxt_dev: NXTDevice, nxt_fake: FakeNXT) -> None:
    nxt_fake.light_raw, nxt_fake.sonar_cm, nxt_fake.touched, nxt_fake.battery_mv = 591, 37, True, 7600
    r = nxt_dev.read()
    assert r.light_raw == 591  # NXT raw, darker = larger (docs/facts.md: black 591)
    assert r.sonar_cm == 37  # I2C register 0x42 through LSWRITE/LSGETSTATUS/LSREAD
    assert r.touch is True
    assert r.battery_v == pytest.approx(7.6)
    assert r.gyro_dps == 0.0  # no gyro on the NXTrike


def test_sensor_modes_set_over_the_link(nxt_dev: NXTDevice, nxt_fake: FakeNXT) -> None:
    assert nxt_fake.inputs[2].sensor_type == 5  # S3: LIGHT_ACTIVE
    assert nxt_fake.inputs[0].sensor_type == 1  # S1: SWITCH
    assert nxt_fake.inputs[1].sensor_type == 11  # S2: LOW_SPEED_9V (I2C sonar)


def test_motor_commands_and_encoders(nxt_dev: NXTDevice, nxt_fake: FakeNXT) -> None:
    nxt_dev.read()
    nxt_dev.write(50.0, -30.0, 0.0)
    b, c = nxt_fake.last_command(1), nxt_fake.last_command(2)
    assert (b.power, c.power) == (50, -30) and not b.stops
    for _ in range(10):
        nxt_dev.sync()
        r = nxt_dev.read()
        nxt_dev.write(50.0, -30.0, 0.0)
    assert r.enc_left_deg > 0 > r.enc_right_deg
    assert len([c for c in nxt_fake.log if c.port == 1 and c.power == 50]) == 1  # unchanged: not resent


def test_steering_position_control(nxt_dev: NXTDevice, nxt_fake: FakeNXT) -> None:
    nxt_dev.period_s = nxt_dev.timer.period_s = 0.01
    for _ in range(200):
        nxt_dev.read()
        nxt_dev.write(0.0, 0.0, -25.0)
        nxt_dev.sync()
    assert abs(nxt_dev.read().steer_deg + 25.0) <= 1.0
    powers = [c.power for c in nxt_fake.log if c.port == 0]
    assert powers[0] == -75 and all(p == 0 or 30 <= abs(p) <= 75 for p in powers)


def test_stop_all_brakes_every_motor(nxt_dev: NXTDevice, nxt_fake: FakeNXT) -> None:
    nxt_dev.read()
    nxt_dev.write(70.0, 70.0, 40.0)
    nxt_dev.stop_all()
    for port in range(3):
        assert nxt_fake.last_command(port).stops
        assert nxt_fake.outputs[port].driving_power == 0


def test_stop_after_link_loss_reconnects(nxt_dev: NXTDevice, nxt_fake: FakeNXT,
                                         nxt_backend: FakeNXTBackend) -> None:
    nxt_dev.read()
    nxt_dev.write(70.0, 70.0, 0.0)
    nxt_backend.drop_link()
    with pytest.raises(ConnectionError):
        nxt_dev.read()
    nxt_dev.stop_all()
    assert all(nxt_fake.last_command(p).stops for p in range(3))
    assert len(nxt_backend.socks) == 2  # a second connection was opened for the stop


def test_stop_with_the_brick_gone_says_so(nxt_dev: NXTDevice, nxt_fake: FakeNXT,
                                          nxt_backend: FakeNXTBackend) -> None:
    nxt_dev.write(70.0, 70.0, 0.0)
    nxt_backend.drop_link()
    nxt_fake.gone = True
    with pytest.raises(DeviceError, match="stop the robot by hand|link to the NXT"):
        nxt_dev.stop_all()


def test_calibration_samples_the_light(nxt_dev: NXTDevice, nxt_fake: FakeNXT) -> None:
    nxt_fake.light_raw = 588
    assert nxt_dev.calibration_sample("black") == pytest.approx(588.0)


def test_absent_brick_is_a_clear_error_naming_the_address() -> None:
    import nxt.locator

    empty = FakeNXTBackend(None)
    with pytest.raises(DeviceError, match="00:16:53:AA:BB:CC"):
        NXTDevice(load_robot("nxtrike"), address="00:16:53:AA:BB:CC",
                  connect=lambda: nxt.locator.find(backends=[empty], config=None, host="00:16:53:AA:BB:CC"))


def test_wrong_brick_name_is_not_found(nxt_backend: FakeNXTBackend) -> None:
    import nxt.locator

    with pytest.raises(DeviceError, match="no NXT brick found"):
        NXTDevice(load_robot("nxtrike"), address="other",
                  connect=lambda: nxt.locator.find(backends=[nxt_backend], config=None, name="other"))


def test_brick_not_answering_fails_in_seconds(nxt_fake: FakeNXT, nxt_connect) -> None:  # noqa: ANN001
    nxt_fake.hang()
    t0 = time.monotonic()
    with pytest.raises(DeviceError, match="did not answer"):
        NXTDevice(load_robot("nxtrike"), address="usb", connect=nxt_connect, connect_timeout_s=0.3)
    assert time.monotonic() - t0 < 5.0  # seconds, not a hang


@pytest.mark.parametrize("address,expected", [
    ("usb", {"backends": ["usb"]}),
    ("00:16:53:01:02:0a", {"host": "00:16:53:01:02:0A"}),
    ("localhost:2727", {"backends": ["socket"], "server_host": "localhost", "server_port": 2727}),
    ("NXT", {"name": "NXT"}),
    (None, {}),
])
def test_address_forms(address: str | None, expected: dict) -> None:
    assert locator_kwargs(address) == expected


def test_bad_port_name_in_profile(nxt_connect) -> None:  # noqa: ANN001
    from etrobo_dsl.robot import RobotProfile

    profile = RobotProfile("x", {"name": "x", "devices": {"nxt": {"ports": {"left_motor": "D"}}}})
    with pytest.raises(DeviceError, match="port name"):
        NXTDevice(profile, connect=nxt_connect)
