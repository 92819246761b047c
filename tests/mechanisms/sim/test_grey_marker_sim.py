"""Grey marker detection while tracing an edge, in the simulator.

An edge trace hovers at its threshold; a grey marker (half way between black and
white, docs/courses.md) is that same grey. Tracing at a 30 % threshold keeps the trace
dark of the marker, so a 40..65 % band sees only the marker.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from etrobo_dsl.mechanisms.control.advanced_pid import AdvancedPID
from etrobo_dsl.mechanisms.detection.grey_marker import GreyMarker
from etrobo_dsl.mechanisms.running.line_trace import LineTrace
from tests.mechanisms.sim.harness import Loop, Phase

pytest.importorskip("pymunk")

COURSE = """\
name: marker_test
doc: A straight with one grey marker at s 1500.
mat: {width_mm: 4000, height_mm: 1000}
time_limit_s: 120
line:
  start: {x_mm: 300, y_mm: 500, heading_deg: 0}
  path:
    - straight: 3400
"""
MARKER = "markers:\n  - {at_s_mm: 1500, length_mm: 60}\n"
MARKER_X = (300.0 + 1500.0, 300.0 + 1560.0)


@pytest.mark.parametrize("with_marker", [True, False])
def test_grey_marker_seen_only_on_the_marker(tmp_path: Path, with_marker: bool) -> None:
    path = tmp_path / "marker_test.yaml"
    path.write_text(COURSE + (MARKER if with_marker else ""), encoding="utf-8")
    loop = Loop(str(path))
    trace = LineTrace({"edge": "left", "threshold": 30.0, "speed": None, "profile": AdvancedPID(
        {"kp": 1.0, "kd": 0.1, "max": 80, "high": 80, "low": 32})}, loop.robot)
    loop.run([Phase(trace, until=lambda t: t.odo.distance_mm >= 300.0, timeout_s=5.0)])
    marker = GreyMarker({"length": 20.0, "low": 40.0, "high": 65.0})
    seen: list[float] = []

    def until(tick):  # type: ignore[no-untyped-def]
        if not seen and marker.update(tick):
            seen.append(loop.sim.pose_of("sensor")[0])
        return tick.odo.distance_mm >= 2800.0  # past the marker, before the line ends

    res = loop.run([Phase(trace, until=until, timeout_s=8.0)])[0]
    assert res.ended_by == "until" and loop.sim.truth.failure is None
    if with_marker:
        assert len(seen) == 1 and MARKER_X[0] <= seen[0] <= MARKER_X[1] + 20.0
    else:
        assert seen == []
