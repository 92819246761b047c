"""Without the etrobo-python library, both its users say so the same way (exit 2, the
extra to install): the backend (a DeviceError) and fit-robot's run-log reader (a usage
error). One function imports the library for both (devices/etrobo.py)."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

from etrobo_dsl.devices.etrobo import EtroboPythonDevice
from etrobo_dsl.errors import DeviceError, UsageError
from etrobo_dsl.robot import load_robot
from etrobo_dsl.runlog import load_recording

HINT = "pip install 'etrobo-dsl[etrobo]'"


@pytest.fixture()
def no_library(monkeypatch: pytest.MonkeyPatch) -> None:
    for name in [n for n in sys.modules if n == "etrobo_python" or n.startswith("etrobo_python.")]:
        monkeypatch.delitem(sys.modules, name)
    monkeypatch.setitem(sys.modules, "etrobo_python", None)  # import etrobo_python -> ImportError


def test_the_backend_without_the_library(no_library: None) -> None:
    with pytest.raises(DeviceError) as err:
        EtroboPythonDevice(load_robot("nxtrike"))
    assert err.value.message == "the etrobo-python backend needs the etrobo-python library"
    assert err.value.hint == HINT and err.value.exit_code == 2


def test_a_run_log_without_the_library(no_library: None, tmp_path: Path) -> None:
    names = b"hub:hub"
    log = tmp_path / "run.log"
    log.write_bytes(len(names).to_bytes(2, "big") + names + bytes(5 * 3))  # three hub records
    with pytest.raises(UsageError) as err:
        load_recording(log, load_robot("nxtrike"))
    assert err.value.message == "reading an etrobo-python run log needs the etrobo-python library"
    assert err.value.hint == HINT and err.value.exit_code == 2
