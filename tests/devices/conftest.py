"""Fixtures: the real hardware libraries on fake hardware, on a simulated clock."""

from __future__ import annotations

import shutil
from collections.abc import Iterator
from pathlib import Path

import pytest

from etrobo_dsl.devices.ev3dev import EV3DevDevice
from etrobo_dsl.devices.fakes.ev3_sysfs import FakeEV3Sysfs, scratch_dir
from etrobo_dsl.devices.fakes.nxt_brick import FakeNXT, FakeNXTBackend
from etrobo_dsl.devices.nxt import NXTDevice
from etrobo_dsl.robot import load_robot


class Confirm:
    """A calibration prompt that a test confirms at once and that remembers what it showed."""

    def __init__(self) -> None:
        self.shown: list[str] = []

    def show(self, message: str) -> None:
        self.shown.append(message)

    def confirmed(self) -> bool:
        return True


@pytest.fixture
def fake_root() -> Iterator[Path]:
    """A folder for a fake sysfs tree (in RAM where possible: the fake rewrites files each tick)."""
    root = Path(scratch_dir())
    yield root
    shutil.rmtree(root, ignore_errors=True)


@pytest.fixture
def ev3_fake(fake_root: Path) -> FakeEV3Sysfs:
    return FakeEV3Sysfs(fake_root / "sys-class")


@pytest.fixture
def ev3(ev3_fake: FakeEV3Sysfs) -> Iterator[EV3DevDevice]:
    device = EV3DevDevice(load_robot("ev3"), sysfs_root=ev3_fake.root, clock=ev3_fake.clock,
                          sleep=ev3_fake.sleep, prompt=Confirm())
    yield device
    device.close()


@pytest.fixture
def nxt_fake() -> FakeNXT:
    return FakeNXT()


@pytest.fixture
def nxt_backend(nxt_fake: FakeNXT) -> FakeNXTBackend:
    return FakeNXTBackend(nxt_fake)


def connect_to(backend: FakeNXTBackend):  # noqa: ANN201 - a zero-arg connect callable
    import nxt.locator

    return lambda: nxt.locator.find(backends=[backend], config=None)


@pytest.fixture
def nxt_connect(nxt_backend: FakeNXTBackend):  # noqa: ANN201
    """A connect callable through nxt.locator.find to the fake brick."""
    return connect_to(nxt_backend)


@pytest.fixture
def nxt_dev(nxt_fake: FakeNXT, nxt_backend: FakeNXTBackend) -> Iterator[NXTDevice]:
    device = NXTDevice(load_robot("nxtrike"), connect=connect_to(nxt_backend), clock=nxt_fake.clock,
                       sleep=nxt_fake.sleep, prompt=Confirm())
    yield device
    device.close()
