"""Every fault, through ``etrobo-dsl run``'s code path: motors stopped, trace intact.

One table for issue 7's fail-safe list: each fault is injected into a real run
(:func:`~etrobo_dsl.cli.cmd_run.execute` with a trace file) on every backend it
applies to -- python-ev3dev2 on the rehearsal's simulator-driven sysfs tree, and
nxt-python on the fake brick. After each, the last command every motor received is
stop and came within one control period of the fault, and the trace file written so
far loads with :func:`~etrobo_dsl.tracefile.load_trace` holding exactly the ticks
that ran before the fault.

Faults are injected at the ``FAULT_READ``-th sensor read of the run loop. The loop is
``read -> step -> row + write -> sync -> read ...``, so a fault in that read (or in the
mechanism step that follows it) comes after ``FAULT_READ - 1`` complete ticks.
"""

from __future__ import annotations

import os
import signal
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pytest

from etrobo_dsl.cli.cmd_run import _checked, execute
from etrobo_dsl.devices.fakes.nxt_brick import FakeNXT, FakeNXTBackend
from etrobo_dsl.devices.nxt import NXTDevice
from etrobo_dsl.errors import DeviceError, DeviceTimeout
from etrobo_dsl.rehearsal import Rehearsal
from etrobo_dsl.robot import load_robot
from etrobo_dsl.tracefile import load_trace

from .conftest import Confirm, connect_to

FAULT_READ = 15

STRATEGY = """strategy fault_run
robot {robot}
calibration {{
  black = sample
  white = sample
  threshold = 50 %
}}
profile gentle = pid(kp=0.6, ki=0.0, kd=0.04, speed=40 %)
plan {{
  section go {{
    do line_trace(edge=left, profile=gentle)
    until distance >= 600 mm
  }}
}}
"""


class MechanismBug(Exception):
    pass


class Faulty:
    """Wraps an adapter: counts the run loop's reads and injects a fault at one of them.

    The injected fault is the real one where the fakes can produce it (a sensor file
    that reads empty, a brick that stops answering, a dropped link, a signal); the
    wrapper only chooses the moment and notes the fake hardware's clock then.
    """

    def __init__(self, inner: Any, clock: Callable[[], float], inject: Callable[[], None] | None,
                 before_sample: Callable[[str], None] | None = None) -> None:
        self.inner, self.clock, self.inject = inner, clock, inject
        self.before_sample = before_sample
        self.period_s = inner.period_s
        self.timer = getattr(inner, "timer", None)
        self.reads = 0
        self.fault_t: float | None = None
        self.last_read_t = 0.0

    def read(self) -> Any:
        self.reads += 1
        self.last_read_t = self.clock()
        if self.reads == FAULT_READ and self.inject is not None:
            self.fault_t = self.clock()
            self.inject()
        return self.inner.read()

    def write(self, left: float, right: float, steer: float) -> None:
        self.inner.write(left, right, steer)

    def sync(self) -> bool:
        return bool(self.inner.sync())

    def stop_all(self) -> None:
        self.inner.stop_all()

    def calibration_sample(self, surface: str) -> float:
        if self.before_sample is not None:
            self.before_sample(surface)
        return float(self.inner.calibration_sample(surface))

    def timing(self) -> dict[str, float | int]:
        return dict(self.inner.timing())

    def close(self) -> None:
        self.inner.close()


@dataclass
class Backend:
    """One backend's run: the device to hand to ``execute`` and what its motors got."""

    kind: str
    device: Faulty
    all_stopped: Callable[[], bool]
    stop_time: Callable[[], float]
    faults: dict[str, Callable[[], None]]


def _ev3() -> Backend:
    rehearsal = Rehearsal("oval", load_robot("ev3"))
    fake = rehearsal.fake
    motors = ("outA", "outB", "outC")

    def stalled_driver() -> None:
        time.sleep(30.0)  # a sysfs read that never returns (an I2C driver stalling)

    faults = {"read_error": lambda: fake.break_sensor(rehearsal.ports["light"]),
              "read_timeout": stalled_driver}
    device = Faulty(rehearsal.device(), fake.clock, None)
    return Backend(
        "ev3dev", device,
        all_stopped=lambda: all(fake.is_stopped(p) and fake.last_command(p).value == "stop" for p in motors),
        stop_time=lambda: max(fake.last_command(p).t_s for p in motors),
        faults=faults)


def _nxt() -> Backend:
    brick = FakeNXT()
    link = FakeNXTBackend(brick)
    inner = NXTDevice(load_robot("nxtrike"), connect=connect_to(link), clock=brick.clock, sleep=brick.sleep,
                      prompt=Confirm())

    def over(surface: str) -> None:
        brick.light_raw = 591 if surface == "black" else 542  # docs/facts.md: NXT black 591 / white 542

    def fail_reads() -> None:
        brick.fail_reads = True

    faults = {"read_error": fail_reads, "read_timeout": brick.hang, "disconnect": link.drop_link}
    device = Faulty(inner, brick.clock, None, before_sample=over)
    return Backend(
        "nxt", device,
        all_stopped=lambda: all(brick.last_command(p).stops and brick.outputs[p].driving_power == 0
                                for p in range(3)),
        stop_time=lambda: max(brick.last_command(p).t_s for p in range(3)),
        faults=faults)


def _signal(signum: int) -> Callable[[], None]:
    return lambda: os.kill(os.getpid(), signum)


#: (fault, backends it applies to, what ``execute`` ends with: an exit code or an exception)
FAULTS: list[tuple[str, tuple[str, ...], int | type[BaseException]]] = [
    ("normal_end", ("ev3dev", "nxt"), 0),
    ("mechanism_exception", ("ev3dev", "nxt"), MechanismBug),
    ("read_error", ("ev3dev", "nxt"), DeviceError),
    ("read_timeout", ("ev3dev", "nxt"), DeviceTimeout),
    ("disconnect", ("nxt",), DeviceError),  # an EV3 runs the strategy on the brick: no link
    ("sigint", ("ev3dev", "nxt"), 130),
    ("sigterm", ("ev3dev", "nxt"), 143),
]
CASES = [pytest.param(kind, fault, outcome, id=f"{kind}-{fault}")
         for fault, kinds, outcome in FAULTS for kind in kinds]


@pytest.fixture
def mechanism_bug(monkeypatch: pytest.MonkeyPatch) -> Iterator[dict[str, Faulty]]:
    """Makes the line trace's step raise at the fault read's tick, when armed."""
    from etrobo_dsl.mechanisms.running.line_trace import LineTrace

    armed: dict[str, Faulty] = {}
    step = LineTrace.step

    def failing_step(self: LineTrace, tick: Any) -> None:
        dev = armed.get("device")
        if dev is not None and dev.reads == FAULT_READ:
            dev.fault_t = dev.clock()
            raise MechanismBug("a mechanism failed")
        step(self, tick)

    monkeypatch.setattr(LineTrace, "step", failing_step)
    yield armed


@pytest.mark.parametrize("kind,fault,outcome", CASES)
def test_fault_stops_motors_and_keeps_the_trace(kind: str, fault: str, outcome: int | type[BaseException],
                                                tmp_path: Path, mechanism_bug: dict[str, Faulty],
                                                capsys: pytest.CaptureFixture[str]) -> None:
    backend = (_ev3 if kind == "ev3dev" else _nxt)()
    dev = backend.device
    if fault == "mechanism_exception":
        mechanism_bug["device"] = dev
    elif fault in ("sigint", "sigterm"):
        dev.inject = _signal(signal.SIGINT if fault == "sigint" else signal.SIGTERM)
    elif fault != "normal_end":
        dev.inject = backend.faults[fault]
    source = tmp_path / "fault_run.etr"
    source.write_text(STRATEGY.format(robot="ev3" if kind == "ev3dev" else "nxtrike"), encoding="utf-8")
    strategy, overrides = _checked(str(source), [])
    profile = load_robot("ev3" if kind == "ev3dev" else "nxtrike")
    trace = tmp_path / "run.npz"

    def run() -> int:
        return execute(strategy, overrides, profile, dev, meta={"strategy": strategy.name},
                       trace_path=str(trace), confirm=None, time_limit_s=30, name=f"{kind} robot")

    if isinstance(outcome, int):
        assert run() == outcome
    else:
        with pytest.raises(outcome):
            run()

    # the motors: stop was the last command of every one, within one control period
    fault_t = dev.fault_t if fault != "normal_end" else dev.last_read_t
    assert fault_t is not None, "the fault was never injected"
    assert backend.all_stopped()
    assert backend.stop_time() - fault_t <= dev.period_s + 1e-9

    # the trace: written, loadable, holding exactly the ticks before the fault
    t = load_trace(trace)
    ran = dev.reads - 1  # the last read either failed or found the plan complete
    if fault == "normal_end":
        assert ran > FAULT_READ and t.meta["end_reason"] == "plan_complete" and t.meta["fault"] == ""
    else:
        assert dev.reads == FAULT_READ
        assert t.meta["end_reason"] == "aborted" and t.meta["fault"]
    assert len(t) == ran
    assert t.meta["timing"]["ticks"] == ran
    times = t["t_s"]
    assert all(b > a for a, b in zip(times[:-1], times[1:]))  # one row per tick, in order
    assert times[-1] <= fault_t + 1e-9
    assert t.meta["strategy"] == "fault_run"
