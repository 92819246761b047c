"""T-junction detection on the Figure L board (seed REQ01-09/10), in the simulator."""

from __future__ import annotations

import pytest

from etrobo_dsl.mechanisms.control.pid import PID
from etrobo_dsl.mechanisms.detection.t_junction import TJunction
from etrobo_dsl.mechanisms.running.climb_step import ClimbStep
from etrobo_dsl.mechanisms.running.line_trace import LineTrace
from tests.mechanisms.sim.harness import Loop, Phase
from tests.mechanisms.sim.test_step_sim import CLIMB_ARGS, approach

pytest.importorskip("pymunk")

#: figure_l.yaml: the stem meets the T bar, a 20 mm line across it, at x 1240.6 .. 1260.6
BAR_X = (1240.6, 1260.6)


@pytest.mark.parametrize("speed", [25.0, 30.0, 35.0])
def test_t_junction_is_detected_at_the_bar(speed: float) -> None:
    """Armed after 150 mm on the board, as a strategy guards it (``if distance > ...``):
    the trace starts with the sensor inside the line after the climb."""
    loop = Loop("figure_l")
    approach(loop, 0.2, edge="right")  # seed: climb on the right side of the line
    loop.run([Phase(ClimbStep(CLIMB_ARGS, loop.robot), until=None, timeout_s=5.0)])
    assert loop.sim.truth.boards == ("figure_l",) * 3
    trace = LineTrace({"edge": "right", "profile": PID({"kp": 1.0, "kd": 0.05, "speed": speed})},
                      loop.robot)
    start = loop.tick.odo.distance_mm
    settle = loop.run([Phase(trace, until=lambda t: t.odo.distance_mm - start >= 150.0,
                             timeout_s=2.0)])[0]
    assert settle.ended_by == "until"
    # the bar is a 20 mm line: crossing it gives 15..20 mm of deep black
    res = loop.run([Phase(trace, until=TJunction({"length": 15.0}), timeout_s=4.0)])[0]
    assert res.ended_by == "until" and loop.sim.truth.failure is None
    sx, _ = loop.sim.pose_of("sensor")
    assert BAR_X[0] <= sx <= BAR_X[1] + 20.0  # on the bar, not before it
