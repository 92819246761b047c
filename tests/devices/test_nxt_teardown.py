"""A brick that fails to set up is closed quietly: nothing printed at exit.

nxt-python's ``Brick.__del__`` closes the connection again; when that close fails (the
link already broken) Python prints "Exception ignored in ... Traceback" after the
user's clean error. These tests catch that output through ``sys.unraisablehook``.
"""

from __future__ import annotations

import gc
import sys
from typing import Any, Iterator

import nxt.brick
import pytest

from etrobo_dsl.devices.nxt import NXTDevice
from etrobo_dsl.errors import DeviceError
from etrobo_dsl.robot import load_robot


class _BrokenLink:
    """A connection that answers with a truncated reply and whose close always fails."""

    def __init__(self) -> None:
        self.close_calls = 0

    def send(self, data: bytes) -> None:
        pass

    def recv(self) -> bytes:
        return b"\x02"  # too short for any reply: the setup's first command fails

    def close(self) -> None:
        self.close_calls += 1
        raise OSError(9, "Bad file descriptor")


@pytest.fixture
def unraisable() -> Iterator[list[Any]]:
    """What Python would print as "Exception ignored in ..." during the test."""
    seen: list[Any] = []
    old = sys.unraisablehook
    sys.unraisablehook = seen.append
    try:
        yield seen
    finally:
        sys.unraisablehook = old


def test_failed_setup_closes_the_brick_and_its_del_stays_quiet(unraisable: list[Any]) -> None:
    link = _BrokenLink()
    with pytest.raises(DeviceError, match="did not set up"):
        NXTDevice(load_robot("nxtrike"), address="11:22", connect=lambda: nxt.brick.Brick(link))
    gc.collect()  # the brick (and its __del__) goes now, not at interpreter exit
    assert link.close_calls == 1  # closed deliberately once, not again by __del__
    assert unraisable == []


def test_close_after_a_broken_link_is_quiet(unraisable: list[Any]) -> None:
    link = _BrokenLink()
    device = NXTDevice.__new__(NXTDevice)  # only the brick matters for close()
    device.brick = nxt.brick.Brick(link)
    device.close()
    del device
    gc.collect()
    assert link.close_calls == 1
    assert unraisable == []


def test_a_brick_given_by_the_caller_is_left_to_the_caller() -> None:
    link = _BrokenLink()
    brick = nxt.brick.Brick(link)
    with pytest.raises(DeviceError, match="did not set up"):
        NXTDevice(load_robot("nxtrike"), brick=brick)
    assert link.close_calls == 0
    brick._sock = None  # the test's own brick: no close at collection
