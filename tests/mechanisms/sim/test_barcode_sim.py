"""Barcode reading run on the barcode board (seed REQ01-05: right while the position error
is under half a bit, 15 mm), in the simulator."""

from __future__ import annotations

import pytest

from etrobo_dsl.mechanisms.control.pid import PID
from etrobo_dsl.mechanisms.running.climb_step import ClimbStep
from etrobo_dsl.mechanisms.running.line_trace import LineTrace
from etrobo_dsl.mechanisms.running.read_barcode import ReadBarcode
from tests.mechanisms.sim.harness import Loop, Phase
from tests.mechanisms.sim.test_step_sim import CLIMB_ARGS, approach

pytest.importorskip("pymunk")

#: barcode.yaml: line start x 300 along +x, start bit's near edge at s 780, layout [1, 3, 0, 2]
START_BIT_X = 300.0 + 780.0
LAYOUT = (1, 3, 0, 2)


# The closed loop's own position estimate is off by about 2 mm when the read starts
# (measured here: whole-degree encoders and the stop between phases), so the start
# errors asserted leave that margin to the seed's half-bit (15 mm) limit.
@pytest.mark.parametrize("offset_mm", [-12.0, -7.0, 0.0, 7.0, 12.0])
def test_barcode_is_decoded_with_a_start_offset_under_15_mm(offset_mm: float) -> None:
    loop = Loop("barcode")
    approach(loop, 0.2)
    loop.run([Phase(ClimbStep(CLIMB_ARGS, loop.robot), until=None, timeout_s=5.0)])
    assert loop.sim.truth.boards == ("barcode_board",) * 3
    # square up on the line slowly (seed), stopping about 5 cm before the start bit
    trace = LineTrace({"edge": "left", "profile": PID({"kp": 1.0, "kd": 0.05, "speed": 20.0})},
                      loop.robot)
    loop.run([Phase(trace, until=lambda t: loop.sim.pose_of("sensor")[0] >= START_BIT_X - 60.0,
                    timeout_s=5.0)])
    true_lead = START_BIT_X - loop.sim.pose_of("sensor")[0]
    read = ReadBarcode({"bits": 8, "bit_length": 30.0, "lead": true_lead + offset_mm,
                        "speed": 25.0}, loop.robot)
    res = loop.run([Phase(read, until=None, timeout_s=5.0)])[0]
    assert res.ended_by == "done" and loop.sim.truth.failure is None
    assert read.result == LAYOUT, f"bits {read.bits}"
