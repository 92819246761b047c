"""Area II: a route planned from the layout and driven through the 4-obstacle grid
without contact (seed REQ01-06/07), in the simulator."""

from __future__ import annotations

import pytest

from etrobo_dsl.mechanisms.control.pid import PID
from etrobo_dsl.mechanisms.running.follow_route import FollowRoute
from etrobo_dsl.mechanisms.running.line_trace import LineTrace
from etrobo_dsl.mechanisms.running.route import APPROACH_CELLS, CELL_MM, PlanRoute
from tests.mechanisms.sim.harness import Loop, Phase

pytest.importorskip("pymunk")

#: grid.yaml: the entry side at s 700 (x 900), the exit line 260 mm right (y 640)
ENTRY_S, EXIT_Y, GRID_END_X = 700.0, 900.0 - 260.0, 900.0 + 4 * 260.0

LAYOUTS = [(1, 3, 0, 2), (0, 0, 0, 0), (3, 0, 3, 0), (2, 1, 2, 1), (1, 2, 3, 3), (0, 2, 1, 3)]


@pytest.mark.parametrize("layout", LAYOUTS, ids=lambda lay: "".join(map(str, lay)))
@pytest.mark.parametrize("speed", [35.0, 50.0])
def test_route_through_the_grid_without_contact(layout: tuple[int, ...], speed: float) -> None:
    loop = Loop("grid", layout=layout)
    trace = LineTrace({"edge": "left", "profile": PID({"kp": 1.0, "kd": 0.05, "speed": 30.0})},
                      loop.robot)
    start_s = ENTRY_S - APPROACH_CELLS * CELL_MM  # where the route begins (route.py)
    loop.run([Phase(trace, until=lambda t: t.odo.distance_mm >= start_s, timeout_s=5.0)])
    plan = PlanRoute({"layout": layout, "exit_side": "right"}, loop.robot)
    loop.run([Phase(plan, until=None, timeout_s=1.0)])
    assert not plan.result.corrected
    drive = FollowRoute({"route": plan.result, "cell": CELL_MM, "speed": speed}, loop.robot)
    res = loop.run([Phase(drive, until=None, timeout_s=12.0)])[0]
    truth = loop.sim.truth
    assert res.ended_by == "done" and truth.failure is None
    assert truth.contacts == ()  # the area's clear criterion: no obstacle touched
    # (not the section record: grid.yaml's 800 mm section gates are narrower than the
    # 1040 mm grid, so a route along row 0 or 3 passes outside the entry gate)
    assert truth.x_mm > GRID_END_X
    # near the exit line: within reach of a 60 deg line return (the heading the trace
    # leaves at the start of the route is the main error, about 1.5 deg)
    assert abs(truth.y_mm - EXIT_Y) < 100.0
