"""Every way out of a run leaves the motors stopped, within one control period.

Each fault is injected into the real library stack (python-ev3dev2 on the fake sysfs
tree, nxt-python on the fake brick); the check is on what the fake *hardware*
received last for every motor, and when.
"""

from __future__ import annotations

import os
import signal
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

from etrobo_dsl.devices.ev3dev import EV3DevDevice
from etrobo_dsl.devices.failsafe import FailSafe, RunAborted
from etrobo_dsl.devices.fakes.ev3_sysfs import FakeEV3Sysfs
from etrobo_dsl.devices.fakes.nxt_brick import FakeNXT, FakeNXTBackend
from etrobo_dsl.devices.nxt import NXTDevice
from etrobo_dsl.errors import DeviceError, DeviceTimeout
from etrobo_dsl.robot import load_robot

from .conftest import Confirm, connect_to

FAULT_TICK = 5


class MechanismBug(Exception):
    pass


class Rig:
    """One backend on its fake: build the device, inject faults, inspect the motors."""

    def __init__(self, kind: str, fake_root: Path) -> None:
        self.kind = kind
        self.fault_t: float | None = None
        if kind == "ev3dev":
            self.ev3 = FakeEV3Sysfs(fake_root / "sys")
            self.device: Any = EV3DevDevice(load_robot("ev3"), sysfs_root=self.ev3.root, clock=self.ev3.clock,
                                            sleep=self.ev3.sleep, prompt=Confirm())
            self.clock = self.ev3.clock
        else:
            self.nxt = FakeNXT()
            self.backend = FakeNXTBackend(self.nxt)
            self.device = NXTDevice(load_robot("nxtrike"), connect=connect_to(self.backend), clock=self.nxt.clock,
                                    sleep=self.nxt.sleep, prompt=Confirm())
            self.clock = self.nxt.clock

    def on_tick(self, hook: Callable[[], None]) -> None:
        """Run ``hook`` inside the device's sleep (the fake hardware's time step)."""
        fake = self.ev3 if self.kind == "ev3dev" else self.nxt
        if self.kind == "ev3dev":
            fake.hooks.append(lambda f: hook())
        else:
            original = fake.advance

            def advance(dt: float) -> None:
                original(dt)
                hook()

            fake.advance = advance  # type: ignore[method-assign]

    def mark_fault(self) -> None:
        self.fault_t = self.clock()

    def fault_on_tick(self, inject: Callable[[], None]) -> None:
        """At the ``FAULT_TICK``-th time step: note the fault's time, then ``inject`` it."""
        ticks = iter(range(1000))

        def hook() -> None:
            if next(ticks) == FAULT_TICK:
                self.mark_fault()
                inject()

        self.on_tick(hook)

    def all_stopped(self) -> bool:
        if self.kind == "ev3dev":
            return all(self.ev3.is_stopped(p) and self.ev3.last_command(p).value == "stop"
                       for p in ("outA", "outB", "outC"))
        return all(self.nxt.last_command(p).stops and self.nxt.outputs[p].driving_power == 0 for p in range(3))

    def stop_time(self) -> float:
        if self.kind == "ev3dev":
            return max(self.ev3.last_command(p).t_s for p in ("outA", "outB", "outC"))
        return max(self.nxt.last_command(p).t_s for p in range(3))


def drive(safe: FailSafe, ticks: int, rig: Rig, bug_at: int | None = None) -> int:
    """The runtime's loop shape: read -> compute -> write -> sync, 40 % forward."""
    n = 0
    while n < ticks:
        safe.read()
        if bug_at is not None and n == bug_at:
            rig.mark_fault()
            raise MechanismBug("a mechanism failed")
        safe.write(40.0, 40.0, 10.0)
        n += 1
        if not safe.sync():
            break
    return n


@pytest.fixture(params=["ev3dev", "nxt"])
def rig(request: pytest.FixtureRequest, fake_root: Path) -> Rig:
    return Rig(request.param, fake_root)


def _check(rig: Rig) -> None:
    assert rig.all_stopped()
    assert rig.fault_t is not None
    assert rig.stop_time() - rig.fault_t <= rig.device.period_s + 1e-9


def test_normal_end_stops(rig: Rig) -> None:
    with FailSafe(rig.device) as safe:
        drive(safe, 20, rig)
        assert not rig.all_stopped()  # the motors really were running
        rig.mark_fault()
    _check(rig)


def test_mechanism_exception_stops(rig: Rig) -> None:
    with pytest.raises(MechanismBug):
        with FailSafe(rig.device) as safe:
            drive(safe, 50, rig, bug_at=FAULT_TICK)
    _check(rig)
    assert "a mechanism failed" in (safe.fault or "")


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM])
def test_signal_stops_and_handlers_are_restored(rig: Rig, signum: int) -> None:
    before = signal.getsignal(signum)
    rig.fault_on_tick(lambda: os.kill(os.getpid(), signum))
    with pytest.raises(RunAborted) as aborted:
        with FailSafe(rig.device) as safe:
            drive(safe, 100, rig)
    assert aborted.value.signum == signum
    assert aborted.value.exit_code == 128 + signum
    _check(rig)
    assert signal.getsignal(signum) == before


def test_failing_sensor_read_stops(rig: Rig) -> None:
    def break_light() -> None:
        if rig.kind == "ev3dev":
            rig.ev3.break_sensor("in3")
        else:
            rig.nxt.fail_reads = True

    rig.fault_on_tick(break_light)
    with pytest.raises(DeviceError) as err:
        with FailSafe(rig.device, name="robot") as safe:
            drive(safe, 100, rig)
    assert "read failed" in str(err.value)
    _check(rig)


def test_transport_disconnect_stops_nxt(fake_root: Path) -> None:
    rig = Rig("nxt", fake_root)
    rig.fault_on_tick(rig.backend.drop_link)
    with pytest.raises(DeviceError, match="link lost"):
        with FailSafe(rig.device) as safe:
            drive(safe, 100, rig)
    _check(rig)
    assert safe.stop_error is None  # the stop got through on a new connection


def test_read_that_hangs_times_out_and_stops_nxt(fake_root: Path) -> None:
    rig = Rig("nxt", fake_root)
    rig.fault_on_tick(rig.nxt.hang)
    with pytest.raises(DeviceTimeout, match="did not answer within 0.2 s"):
        with FailSafe(rig.device, read_deadline_s=0.2) as safe:
            drive(safe, 100, rig)
    _check(rig)


def test_stop_failure_is_reported_not_hidden(fake_root: Path) -> None:
    rig = Rig("nxt", fake_root)
    with FailSafe(rig.device) as safe:
        drive(safe, 3, rig)
        rig.backend.drop_link()
        rig.nxt.gone = True
    assert safe.stop_error is not None and "by hand" in safe.stop_error


def test_second_signal_during_the_stop_does_not_cut_it_short(fake_root: Path) -> None:
    rig = Rig("ev3dev", fake_root)
    inner_stop = rig.device.stop_all

    def slow_stop() -> None:
        os.kill(os.getpid(), signal.SIGINT)  # Ctrl-C again while stopping
        inner_stop()

    rig.device.stop_all = slow_stop  # type: ignore[method-assign]
    with pytest.raises(RunAborted):
        with FailSafe(rig.device) as safe:
            drive(safe, 3, rig)
            rig.mark_fault()
    _check(rig)


class _HangingRead:
    """Wraps an adapter; ``read`` blocks (an I2C sensor driver stalling a sysfs read)."""

    def __init__(self, inner: Any, hang_s: float) -> None:
        self.inner, self.hang_s = inner, hang_s
        self.period_s = inner.period_s
        self.stops = 0

    def read(self) -> Any:
        import time

        time.sleep(self.hang_s)
        return self.inner.read()

    def write(self, left: float, right: float, steer: float) -> None:
        self.inner.write(left, right, steer)

    def sync(self) -> bool:
        return self.inner.sync()

    def stop_all(self) -> None:
        self.stops += 1
        self.inner.stop_all()

    def calibration_sample(self, surface: str) -> float:
        return self.inner.calibration_sample(surface)

    def close(self) -> None:
        self.inner.close()


def test_hanging_read_times_out_on_ev3dev(fake_root: Path) -> None:
    rig = Rig("ev3dev", fake_root)
    rig.device.read()
    rig.device.write(50.0, 50.0, 0.0)
    hanging = _HangingRead(rig.device, hang_s=30.0)
    with pytest.raises(DeviceTimeout, match="sensor read did not answer"):
        with FailSafe(hanging, read_deadline_s=0.2) as safe:
            rig.mark_fault()
            safe.read()
    _check(rig)


def test_watchdog_off_the_main_thread_stops_from_its_own_thread(fake_root: Path) -> None:
    import threading

    rig = Rig("ev3dev", fake_root)
    rig.device.read()
    rig.device.write(50.0, 50.0, 0.0)
    hanging = _HangingRead(rig.device, hang_s=0.6)
    outcome: dict[str, BaseException] = {}

    def worker() -> None:
        safe = FailSafe(hanging, read_deadline_s=0.1, handle_signals=False)
        try:
            safe.read()
        except BaseException as exc:  # noqa: BLE001 - collected for the assertion
            outcome["exc"] = exc

    thread = threading.Thread(target=worker)
    rig.mark_fault()
    thread.start()
    thread.join(10)
    assert isinstance(outcome.get("exc"), DeviceTimeout)
    assert hanging.stops >= 1  # the watchdog stopped the motors while the read still hung
    _check(rig)
