"""REQ03-05 battery compensation, end to end: the same run on a worn battery takes
about as long as on a fresh one with compensation, and clearly longer without it."""

from __future__ import annotations

from functools import partial

import pytest

from etrobo_dsl.lang import load_text
from etrobo_dsl.mechanisms.sensing import FrontEnd
from etrobo_dsl.robot import load_robot
from etrobo_dsl.runtime import bind
from etrobo_dsl.sim import Simulator

LAP = """strategy battery_lap
robot nxtrike
course oval
calibration { black = sample  white = sample  threshold = 50 % }
profile steady = pid(kp=1.0, ki=0.0, kd=0.05, speed=50 %)
plan { section lap { do line_trace(edge=left, profile=steady) until course_distance >= 6100 mm } }
"""


def _run_time(battery_v: float, *, compensate: bool = True) -> float:
    loaded = load_text(LAP, "battery_lap.etr")
    assert loaded.strategy is not None
    robot = load_robot("nxtrike")
    program = bind(loaded.strategy, robot=robot)
    sim = Simulator(course="oval", robot=robot, seed=0, battery_v=battery_v)
    # the factory the runtime uses by default, unless the test switches compensation off
    frontend = FrontEnd if compensate else partial(FrontEnd, compensate_battery=False)
    program.run(sim, time_limit_s=120.0, frontend=frontend)
    score = sim.score()
    assert score["completed"], score
    return float(score["run_time_s"])


@pytest.fixture(scope="module")
def fresh() -> float:
    return _run_time(load_robot("nxtrike").section("battery").get("new_v", 9.0))


def test_a_worn_battery_with_compensation_runs_as_fast_as_a_fresh_one(fresh: float) -> None:
    worn_v = load_robot("nxtrike").section("battery").get("worn_v", 7.2)
    # a few per cent remain: the steering's slew rate follows the battery too (the
    # organisers' steering control, not compensated); 7.2 V measured +4.4 % on the oval
    assert _run_time(worn_v) == pytest.approx(fresh, rel=0.06)


def test_without_compensation_a_worn_battery_is_clearly_slower(fresh: float) -> None:
    worn_v = load_robot("nxtrike").section("battery").get("worn_v", 7.2)
    assert _run_time(worn_v, compensate=False) > 1.15 * fresh  # measured +24.6 %
