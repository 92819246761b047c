"""Parking is cleared only by standing still inside the space for the section's
``stop_s`` (1 s): a robot that drives through it, or stops there too briefly and drives
on, does not clear it."""

from __future__ import annotations

from pathlib import Path

import pytest

from etrobo_dsl.sim import Simulator, load_course
from etrobo_dsl.sim.scoring import Scorer
from tests.sim.drive import drive, drive_distance
from tests.sim.test_scoring import _cross
from tests.sim.test_sections import PARK


@pytest.mark.parametrize("still_s, cleared", [(0.5, False), (0.96, False), (1.04, True)])
def test_the_scorer_counts_only_a_whole_second_inside_and_still(still_s: float, cleared: bool) -> None:
    c = load_course("L")
    sc = Scorer(c)
    _cross(sc, 50.0, 11500, c)
    t = 50.0
    for _ in range(round(still_s / 0.004)):
        t += 0.004
        sc.parking(t, "right_angle", True, True)
    for _ in range(100):  # then it drives on, out of the space
        t += 0.004
        sc.parking(t, "right_angle", False, False)
    sec = sc.result(t, None)["sections"][2]
    assert sec["cleared"] is cleared, sec["why"]


@pytest.fixture()
def park(tmp_path: Path) -> str:
    p = tmp_path / "park.yaml"
    p.write_text(PARK, encoding="utf-8")
    return str(p)


def test_driving_through_the_space_without_stopping_does_not_clear_it(park: str) -> None:
    sim = Simulator(park)
    assert drive_distance(sim, 30, 30, 0, 1100.0, limit_s=10.0)  # in, across and out again
    sec = sim.score()["sections"][0]
    assert sec["cleared"] is False and sec["why"] == "not stopped inside space"


def test_stopping_half_a_second_and_driving_on_does_not_clear_it(park: str) -> None:
    sim = Simulator(park)
    drive_distance(sim, 30, 30, 0, 200.0)
    drive(sim, 0, 0, 0, 0.3 + 0.5)  # coast to a stop, then stand half a second
    drive_distance(sim, 30, 30, 0, 800.0)  # and leave the space
    sec = sim.score()["sections"][0]
    assert sec["cleared"] is False, sec
