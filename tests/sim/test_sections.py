"""Difficult sections in the simulator: Figure L back-up window, double bridge, parking."""

from __future__ import annotations

from pathlib import Path

import pytest

from etrobo_dsl.sim import Simulator
from tests.sim.drive import drive, drive_distance, trace
from tests.sim.manoeuvres import climb, wait_stall


FIGURE_L = Path(__file__).resolve().parents[2] / "examples" / "experiments" / "figure_l.etr"


@pytest.mark.parametrize("back_up_mm, cleared", [(0.0, True), (15.0, True), (25.0, True),
                                                 (35.0, False), (45.0, False)])
def test_figure_l_back_up_window(back_up_mm: float, cleared: bool) -> None:
    # seed REQ01-11: 0-30 mm worked, outside the robot fell off; 15 mm best. The board
    # (figure_l.yaml = R.yaml's) is sized for the R strategy's machine (the seed's turn
    # finished on a steady circle), so the window is checked with that machine; nominal
    # conditions, where it clears 0-25 mm and falls from 30 mm (randomized: 30 mm 22/30)
    from etrobo_dsl.simulate import simulate

    r = simulate(FIGURE_L, overrides=[f"back_up={back_up_mm:g}mm"])
    sec = next(s for s in r["sections"] if s["name"] == "figure_l")
    assert sec["cleared"] is cleared
    if not cleared:
        assert r["failure"]["kind"] == "fall"
        assert "rear-right wheel fell off figure_l (edge 1)" in r["failure"]["where"]


def _onto_bridge() -> Simulator:
    sim = Simulator("L")
    sim.calibration_sample("black")
    # trace to just before the bridge (boards from s 5091), then stall, surge and climb
    trace(sim, 50, 30.0, gain=80.0, until=lambda s: s.scorer.states[0].t_enter is not None)
    assert wait_stall(sim, 35, "left")
    assert climb(sim)
    return sim


def test_double_bridge_crossed_straight_is_cleared() -> None:
    sim = _onto_bridge()
    assert set(sim.truth.boards) <= {"bridge_left", "bridge_right"}
    assert drive(sim, 40, 40, 0, 4.5)  # down the exit edge and past the exit gate (s 6100)
    assert sim.truth.boards == ("", "", "")
    sec = sim.score()["sections"][0]
    assert sec["name"] == "double_bridge" and sec["cleared"], sec["why"]


def test_double_bridge_side_is_a_fall() -> None:
    sim = _onto_bridge()
    assert not drive(sim, 40, 40, 25, 3.0)
    assert sim.failure["kind"] == "fall" and "bridge" in sim.failure["where"]


PARK = """
name: park
mat: {width_mm: 2000, height_mm: 1000}
line:
  start: {x_mm: 200, y_mm: 500, heading_deg: 0}
  path: [{straight: 1500}]
parking:
  - {name: space, frame: {at_s_mm: 0}, rect: {length_mm: 600, width_mm: 350, left_mm: 0}}
sections:
  - {name: parking, kind: parking, bonus_s: 10, at_s_mm: 50, clear: {parked_in: space, stop_s: 1.0}}
"""


@pytest.mark.parametrize("forward_mm, wait_s, cleared", [(200.0, 1.5, True), (200.0, 0.0, True),
                                                         (600.0, 1.5, False)])
def test_parking_inside_and_stopped(tmp_path: Path, forward_mm: float, wait_s: float,
                                    cleared: bool) -> None:
    p = tmp_path / "park.yaml"
    p.write_text(PARK, encoding="utf-8")
    sim = Simulator(str(p))
    drive_distance(sim, 30, 30, 0, forward_mm)
    drive(sim, 0, 0, 0, 0.3 + wait_s)  # stop (coasting takes a moment), then wait
    sec = sim.score()["sections"][0]
    assert sec["cleared"] is cleared, sec["why"]
