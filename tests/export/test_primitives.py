"""`etrobo-dsl primitives`: the whole catalog with parameters, units, ranges and docs."""

from __future__ import annotations

import json

import pytest

from etrobo_dsl.catalog import default_catalog
from etrobo_dsl.cli.main import main


def test_json_lists_every_primitive(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["primitives", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert [d["name"] for d in data] == default_catalog().names()
    drive = next(d for d in data if d["name"] == "drive")
    steer = next(p for p in drive["params"] if p["name"] == "steer")
    assert steer["unit"] == "deg" and steer["max"] == "robot.steer_limit_deg"
    assert steer["min"] == "-robot.steer_limit_deg"


def test_kind_filter_and_text(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["primitives", "--kind", "controller"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("pid(kp, ki, kd, speed)  [controller")
    assert "    kp: number (required, range 0.0..)" in out
    assert "line_trace" not in out


def test_one_primitive_and_did_you_mean(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["primitives", "wait"]) == 0
    assert "time: time [s] (required, range 0.0..)" in capsys.readouterr().out
    assert main(["primitives", "wiat"]) == 2
    assert "did you mean 'wait'?" in capsys.readouterr().err
