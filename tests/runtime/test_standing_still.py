"""Standing still centres the steering: a line trace after a ``wait`` on a curve
starts straight and keeps the line (``wait``/``stop`` catalog entries, issue: a wait
used to hold the curve's last front angle)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from etrobo_dsl.catalog import default_catalog
from etrobo_dsl.simulate import simulate
from etrobo_dsl.tracefile import Trace, load_trace

# the s-curve's right arc runs from s 1228 to 2485 mm: the wait is in the middle of it
CURVE = """strategy wait_on_a_curve
robot nxtrike
course s_curve
calibration { black = sample  white = sample  threshold = 50 % }
profile sharp = advanced_pid(kp=1.8, ki=0.6, kd=0.04, max=65 %, high=65 %, low=26 %)
param held = 0 deg
plan {
  section curve { do line_trace(edge=left, profile=sharp) until course_distance >= 1800 mm }
  section pause { do {WAIT} until done }
  section on    { do line_trace(edge=left, profile=sharp) until course_distance >= 3650 mm }
}
"""


def _run(tmp_path: Path, wait: str) -> tuple[dict, Trace]:
    path = tmp_path / "curve.etr"
    path.write_text(CURVE.replace("{WAIT}", wait), encoding="utf-8")
    result = simulate(path, trace_path=str(tmp_path / "t.npz"))
    return result, load_trace(result["trace"])


def _angle_at_end_of(trace: Trace, label: str) -> tuple[float, float]:
    """The measured front angle as the item began and as it ended."""
    rows = np.flatnonzero(trace["label"] == trace.labels.index(label))
    return float(trace["steer_deg"][rows[0] - 1]), float(trace["steer_deg"][rows[-1]])


def test_a_wait_on_a_curve_centres_the_steering_and_the_trace_keeps_the_line(tmp_path: Path) -> None:
    result, trace = _run(tmp_path, "wait(time=1 s)")
    on_curve, after_wait = _angle_at_end_of(trace, "pause")
    assert abs(on_curve) > 5.0  # the trace was steering round the curve when the wait began
    assert abs(after_wait) < 1.0  # and the wait brought the front wheel to the centre
    assert result["completed"] and result["end_reason"] == "plan_complete"
    on = [s for s in result["sections"] if s["name"] == "on"][0]
    assert on["cleared"]


def test_a_wait_holds_the_angle_its_author_gives(tmp_path: Path) -> None:
    _, trace = _run(tmp_path, "wait(time=1 s, steer=25 deg)")
    assert _angle_at_end_of(trace, "pause")[1] == pytest.approx(25.0, abs=1.0)


def test_the_catalog_documents_the_centred_default() -> None:
    cat = default_catalog(plugins=False)
    for name in ("wait", "stop"):
        prim = cat.get(name)
        assert prim is not None and "centred" in prim.doc
        assert {p.name: p for p in prim.params}["steer"].default == 0.0
