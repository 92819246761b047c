"""The etrobo-python backend on RasPike-ART, without a hub: etrobo-python's own
``raspike_art`` device objects over a fake of its compiled serial layer
(tests/devices/fake_raspike_art.py). Port map from the spike profile, reversed motor,
sensor scales, and a stop that leaves every motor at 0 and ends the library's loop."""

from __future__ import annotations

import sys

import pytest

pytest.importorskip("etrobo_python")

from etrobo_dsl.robot import load_robot  # noqa: E402
from tests.devices.fake_raspike_art import FakeHub, pbio_port, pup_direction  # noqa: E402


@pytest.fixture
def hub(monkeypatch: pytest.MonkeyPatch) -> FakeHub:
    fake = FakeHub()
    monkeypatch.setitem(sys.modules, "libraspike_art_python", fake.module())
    for name in [m for m in sys.modules if m.startswith("etrobo_python.backends.raspike_art")]:
        monkeypatch.delitem(sys.modules, name)
    return fake


def test_spike_on_raspike_art_through_the_librarys_devices(hub: FakeHub) -> None:
    from etrobo_dsl.devices.etrobo import EtroboPythonDevice

    profile = load_robot("spike")
    dev = EtroboPythonDevice(profile, backend="raspike_art", serial="/dev/ttyFAKE", timeout_s=2.0)
    try:
        assert hub.opened == "/dev/ttyFAKE"
        ports = profile.section("devices")["raspike_art"]["ports"]
        left, right = int(getattr(pbio_port, f"ID_{ports['left_motor']}")), \
            int(getattr(pbio_port, f"ID_{ports['right_motor']}"))
        # each motor is set up the way the library's own Motor decides for its port
        from etrobo_python.backends.raspike_art.device import Motor

        for port in (left, right):
            want = pup_direction.COUNTERCLOCKWISE if Motor(pbio_port(port)).reversed \
                else pup_direction.CLOCKWISE
            assert hub.directions[port] == int(want)
        r = dev.read()
        assert r.light_raw == 42.0
        assert r.sonar_cm == 255.0  # SPIKE's 2000 mm "nothing" is the port's 255
        assert r.battery_v == pytest.approx(8.1)
        hub.distance_mm = 500
        for _ in range(5):
            dev.write(30.0, 40.0, 0.0)
            assert dev.sync()
        r = dev.read()
        assert r.sonar_cm == 50.0
        assert hub.powers[left][-1] == 30 and hub.powers[right][-1] == 40
        assert r.enc_left_deg > 0 and r.enc_right_deg > 0  # counts through the library's signs
    finally:
        dev.stop_all()
    assert hub.powers[left][-1] == 0 and hub.powers[right][-1] == 0
    assert not dev._thread.is_alive()  # the library's dispatch has ended
