"""Line trace in the simulator at the seed's three settings (docs/facts.md, "The seed's experiments").

The seed's max/high/low per section; the gains are ours, tuned on these courses (the
seed gives them only as small/medium/large). The straight setting's extreme wheel
ratio (84/100) steers at most an 870 mm radius, so it cannot hold the 700 mm circle or
the 400 mm S-curve by geometry; it is tested on the straight course.
"""

from __future__ import annotations

import pytest

from etrobo_dsl.mechanisms.control.advanced_pid import AdvancedPID
from etrobo_dsl.mechanisms.detection.line import LineFound, LineLost
from etrobo_dsl.mechanisms.running.line_trace import LineTrace
from tests.mechanisms.sim.harness import Loop, Phase

pytest.importorskip("pymunk")

SETTINGS = {  # seed: max/high/low; gains tuned here
    "straight": {"kp": 1.0, "ki": 0.0, "kd": 0.05, "max": 100, "high": 100, "low": 84},
    "curve": {"kp": 1.0, "ki": 0.0, "kd": 0.1, "max": 80, "high": 80, "low": 32},
    "sharp_curve": {"kp": 1.0, "ki": 0.0, "kd": 0.1, "max": 65, "high": 65, "low": 26},
}

CASES = [
    ("straight", "straight", "left", 2500.0),
    ("straight", "straight", "right", 2500.0),
    ("curve", "circle", "right", 3000.0),  # the robot starts right of the circle's line
    ("curve", "s_curve", "left", 2800.0),
    ("curve", "s_curve", "right", 2800.0),
    ("sharp_curve", "circle", "right", 3000.0),
    ("sharp_curve", "s_curve", "left", 2800.0),
    ("sharp_curve", "s_curve", "right", 2800.0),
]


@pytest.mark.parametrize("setting,course,edge,travel_mm", CASES,
                         ids=[f"{s}-{c}-{e}" for s, c, e, _ in CASES])
def test_line_trace_keeps_the_line(setting: str, course: str, edge: str, travel_mm: float) -> None:
    loop = Loop(course)
    trace = LineTrace({"edge": edge, "profile": AdvancedPID(SETTINGS[setting]), "speed": None,
                       "threshold": None}, loop.robot)
    found = loop.run([Phase(trace, until=LineFound(), timeout_s=2.0)])[0]
    assert found.ended_by == "until"
    lost = LineLost({"length": 40.0})
    res = loop.run([Phase(trace, until=lambda t: t.odo.distance_mm >= travel_mm, timeout_s=8.0,
                          watch={"line_lost": lost})])[0]
    assert loop.sim.truth.failure is None
    assert res.fired == {}, f"line lost after {res.fired}"
    assert res.ended_by == "until"  # it got round, not stuck


DEFAULT_CASES = [("s_curve", "left"), ("s_curve", "right"), ("straight", "left")]


@pytest.mark.parametrize("course,edge", DEFAULT_CASES, ids=[f"{c}-{e}" for c, e in DEFAULT_CASES])
@pytest.mark.parametrize("speed", [30.0, None])  # None: the default controller's 50 %
def test_line_trace_default_controller(course: str, edge: str, speed: float | None) -> None:
    loop = Loop(course)
    trace = LineTrace({"edge": edge, "profile": None, "speed": speed, "threshold": None}, loop.robot)
    # settle over the first 300 mm (the start is not on the edge), then hold the line
    settle = loop.run([Phase(trace, until=lambda t: t.odo.distance_mm >= 300.0, timeout_s=4.0)])
    assert settle[0].ended_by == "until"
    res = loop.run([Phase(trace, until=lambda t: t.odo.distance_mm >= 2300.0, timeout_s=12.0,
                          watch={"line_lost": LineLost({"length": 40.0})})])[0]
    assert loop.sim.truth.failure is None and res.fired == {} and res.ended_by == "until"
