"""Area II's back-out in the simulator: the layout (0, 1, 2, 3) has no forward route
from the L course's barcode board (``tools/area2_layouts.py``); the L strategy's
``plan_route(…, back_out=200 mm)`` plans one that reverses out of the dead end before
column 1, and the robot drives it without touching an obstacle."""

from __future__ import annotations

from pathlib import Path

import pytest

pytest.importorskip("pymunk")

from etrobo_dsl.simulate import simulate  # noqa: E402
from etrobo_dsl.tracefile import load_trace  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
L = ROOT / "strategies" / "l_course.etr"
COURSE = ROOT / "etrobo_dsl" / "data" / "courses" / "L.yaml"


def test_a_layout_with_no_forward_route_clears_area_2_by_backing_out(tmp_path: Path) -> None:
    text = COURSE.read_text(encoding="utf-8")
    course = tmp_path / "L.yaml"
    course.write_text(text.replace("layout: [1, 3, 0, 2]", "layout: [0, 1, 2, 3]", 1), encoding="utf-8")
    assert course.read_text(encoding="utf-8") != text
    trace = tmp_path / "run.trace"
    # from before the r 250 curve, area II's own machine: the barcode, the route, the return
    r = simulate(L, course=str(course), start="s=6000mm", from_item="area_2", trace_path=str(trace))
    area = next(s for s in r["sections"] if s["name"] == "area_2" and s.get("kind") == "difficult")
    assert area["cleared"], area.get("why")
    t = load_trace(trace)
    labels = t.label_names()
    follow = [i for i, name in enumerate(labels) if name.endswith("follow")]
    assert follow
    # the route was driven backwards for a while: both rear wheels commanded in reverse
    back = [i for i in follow if t["left_pct"][i] < 0.0 and t["right_pct"][i] < 0.0]
    assert len(back) >= 10, len(back)
    assert min(t["speed_mm_s"][i] for i in back) < -50.0
