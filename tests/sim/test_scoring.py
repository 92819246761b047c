"""The scorer on constructed runs, and each section's clear criterion."""

from __future__ import annotations

import pytest

from etrobo_dsl.sim import combine_scores, load_course
from etrobo_dsl.sim.scoring import Scorer


def _cross(sc: Scorer, t: float, s_mm: float, course) -> None:
    """Move the rear axle forwards across course distance ``s_mm`` at time ``t``."""
    a, b = course.line.pose_at(s_mm - 2), course.line.pose_at(s_mm + 2)
    sc.moved(t, a.x_mm, a.y_mm, b.x_mm, b.y_mm)


def test_gates_in_order_run_time_bonus_result() -> None:
    c = load_course("R")
    sc = Scorer(c)
    _cross(sc, 5.0, 11400, c)  # the goal before first gate R does not count
    _cross(sc, 15.0, 8800, c)
    _cross(sc, 25.0, 11400, c)
    _cross(sc, 30.0, 12750, c)  # Figure L entered...
    sc.wheels(("figure_l", "figure_l", "figure_l"))  # ...climbed...
    _cross(sc, 40.0, 14000, c)  # ...and left at its exit
    res = sc.result(60.0, None)
    assert res["completed"] and res["run_time_s"] == 25.0
    fl = res["sections"][0]
    assert fl["cleared"] and fl["time_s"] == 10.0
    assert res["bonus_s"] == 10 and res["result_time_s"] == 15.0
    assert [s["why"] for s in res["sections"][1:]] == ["not reached", "not reached"]


def test_goal_never_reached_counts_the_time_limit() -> None:
    res = Scorer(load_course("L")).result(120.0, {"kind": "time_limit"})
    assert not res["completed"] and res["run_time_s"] == 120.0 and res["result_time_s"] == 120.0


def test_figure_l_needs_all_wheels_up() -> None:
    c = load_course("R")
    sc = Scorer(c)
    _cross(sc, 30.0, 12750, c)
    sc.wheels(("figure_l", "figure_l", ""))
    _cross(sc, 40.0, 14000, c)
    assert sc.result(50, None)["sections"][0]["why"].startswith("did not get all wheels")


def test_shinkansen_contact_costs_thirty_seconds() -> None:
    c = load_course("R")
    sc = Scorer(c)
    _cross(sc, 30.0, 14450, c)
    sc.contact(31.0, [], True)
    _cross(sc, 35.0, 15500, c)
    sec = sc.result(50, None)["sections"][1]
    assert not sec["cleared"] and sec["bonus_s"] == -30


def test_train_touched_after_clearing_keeps_the_bonus_but_costs_the_penalty() -> None:
    c = load_course("R")
    sc = Scorer(c)
    _cross(sc, 30.0, 14450, c)
    _cross(sc, 35.0, 15500, c)
    sc.contact(40.0, [], True)
    sec = sc.result(50, None)["sections"][1]
    assert sec["cleared"] and sec["bonus_s"] == 0.0  # +30 bonus - 30 penalty


def test_area_two_lost_when_an_obstacle_is_touched() -> None:
    c = load_course("L")
    sc = Scorer(c)
    _cross(sc, 20.0, 4950, c)
    _cross(sc, 25.0, 6600, c)
    sc.wheels(("barcode_board",) * 3)
    sc.contact(30.0, ["area2.c0r1"], False)
    _cross(sc, 40.0, 8750, c)
    secs = sc.result(60, None)["sections"]
    assert "touched obstacle" in secs[1]["why"] and secs[1]["bonus_s"] == 0


@pytest.mark.parametrize("inside, still, seconds, cleared", [
    (True, True, 1.2, True), (True, False, 2.0, False), (False, True, 2.0, False)])
def test_parking_needs_inside_and_stopped(inside: bool, still: bool, seconds: float, cleared: bool) -> None:
    c = load_course("L")
    sc = Scorer(c)
    _cross(sc, 50.0, 11500, c)
    t = 50.0
    while t < 50.0 + seconds:
        t += 0.004
        sc.parking(t, "right_angle", inside, still)
    sc.parking(t, "right_angle", False, False)  # drove away: only a completed stop counts
    assert sc.result(t, None)["sections"][2]["cleared"] is cleared


def test_team_result_is_l_plus_r() -> None:
    r = {"course": "R", "result_time_s": 5.0, "run_time_s": 40.0, "bonus_s": 35.0, "completed": True}
    l_ = {"course": "L", "result_time_s": -30.0, "run_time_s": 75.0, "bonus_s": 105.0, "completed": True}
    total = combine_scores(l_, r)
    assert total["result_time_s"] == -25.0 and total["bonus_s"] == 140.0 and total["completed"]
