"""Line return (seed: a 60 deg swing found the line within one back-and-forth, 30/30)."""

from __future__ import annotations

import dataclasses

import pytest

from etrobo_dsl.mechanisms.running.search_line import SearchLine
from etrobo_dsl.sim.course import load_course
from etrobo_dsl.sim.geometry import Pose
from tests.mechanisms.sim.harness import Loop, Phase

pytest.importorskip("pymunk")

LINE_Y, HALF_WIDTH = 500.0, 10.0  # straight.yaml: the line along y = 500, 20 mm wide


@pytest.mark.parametrize("offset_mm", [30.0, -30.0])  # + = the robot 30 mm left of the line
@pytest.mark.parametrize("first", ["left", "right"])
def test_search_line_finds_the_line_within_one_swing(offset_mm: float, first: str) -> None:
    course = dataclasses.replace(load_course("straight"), start=Pose(300.0, LINE_Y + offset_mm, 0.0))
    loop = Loop(course)
    search = SearchLine({"swing": 60.0, "speed": 30.0, "first": first}, loop.robot)
    res = loop.run([Phase(search, until=None, timeout_s=10.0)])[0]
    assert res.ended_by == "done" and loop.sim.truth.failure is None
    towards = (first == "right") == (offset_mm > 0)  # swinging towards the line first
    # out and back on the wrong side, then found on the way out on the other (legs 0..2)
    assert search.leg == (0 if towards else 2)
    _, sy = loop.sim.pose_of("sensor")
    assert abs(sy - LINE_Y) <= HALF_WIDTH + 5.0  # really over the line (spot blur 4 mm)
