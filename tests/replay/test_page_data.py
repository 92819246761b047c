"""The replay page's data and file, without a browser: sizes, exact events, timelines."""

from __future__ import annotations

import base64
import json
import re
from pathlib import Path

import numpy as np
import pytest

from etrobo_dsl.errors import UsageError
from etrobo_dsl.replay import build_replay, write_replay
from etrobo_dsl.replay.page import render_html
from etrobo_dsl.replay.runs import status, timelines
from tests.replay.conftest import synthetic_trace

MB = 1_000_000


def _decode(b64: str) -> np.ndarray:
    return np.frombuffer(base64.b64decode(b64), dtype="<f4")


def _page_data(text: str) -> dict:
    m = re.search(r'<script type="application/json" id="replay-data">(.*?)</script>', text, re.S)
    assert m, "the page has no data element"
    return json.loads(m.group(1))


def test_a_60_s_run_at_4_ms_fits_2_mb_with_every_event_exact(tmp_path: Path) -> None:
    trace = synthetic_trace(15_000)
    out = write_replay(build_replay([("run", trace)]), tmp_path / "run.html")
    size = out.stat().st_size
    assert size <= 2 * MB, f"{size / MB:.2f} MB"
    run = _page_data(out.read_text(encoding="utf-8"))["runs"][0]
    assert run["ticks"] == 15_000
    assert [tuple(e) for e in run["events"]] == [(round(e.t_s, 6), e.kind, e.text, e.source) for e in trace.events]
    t = _decode(run["pose"]["t_s"])
    assert t[-1] == pytest.approx(trace["t_s"][-1], abs=1e-4)  # the last row is always kept
    # label changes come from every row, not from the decimated samples
    assert [lr[0] for lr in run["label_runs"]] == pytest.approx([0.0, 5.0, 10.0, 15.0, 20.0, 25.0, 30.0, 35.0,
                                                                 40.0, 45.0, 50.0, 55.0], abs=1e-6)


def test_thirty_overlaid_60_s_runs_fit_10_mb(tmp_path: Path) -> None:
    runs = [(f"trial-{i:03d}", synthetic_trace(15_000, seed=i, fail_at=30.0 if i % 7 == 3 else None))
            for i in range(30)]
    out = write_replay(build_replay(runs), tmp_path / "all.html")
    size = out.stat().st_size
    assert size <= 10 * MB, f"{size / MB:.2f} MB"
    data = _page_data(out.read_text(encoding="utf-8"))
    assert len(data["runs"]) == 30
    assert max(r["stride"] for r in data["runs"]) > 1  # decimated to fit...
    assert sum(r["status"]["failed"] for r in data["runs"]) == 4  # ...and the failures (3, 10, 17, 24) are known
    for (_n, tr), run in zip(runs, data["runs"]):
        assert len(run["events"]) == len(tr.events)


def test_a_smaller_limit_decimates_more_and_an_impossible_one_is_a_usage_error() -> None:
    trace = synthetic_trace(15_000)
    loose = build_replay([("r", trace)])["runs"][0]["stride"]
    tight = build_replay([("r", trace)], limit_bytes=300_000)["runs"][0]["stride"]
    assert tight > loose
    assert len(render_html(build_replay([("r", trace)], limit_bytes=300_000)).encode()) <= 300_000
    with pytest.raises(UsageError, match="size limit"):
        build_replay([("r", trace)], limit_bytes=50_000)


def test_samples_are_the_trace_rows_at_the_stride() -> None:
    trace = synthetic_trace(3000)
    run = build_replay([("r", trace)], limit_bytes=200_000)["runs"][0]
    k = run["stride"]
    assert k > 1
    x = _decode(run["pose"]["x_mm"])
    expect = np.append(trace["x_mm"][::k], trace["x_mm"][-1]) if (len(trace) - 1) % k else trace["x_mm"][::k]
    assert np.allclose(x, expect, atol=1e-3)


def test_a_column_a_newer_recorder_adds_is_plotted_as_a_channel() -> None:
    trace = synthetic_trace(500)
    run = build_replay([("r", trace)])["runs"][0]
    names = [c[0] for c in run["channels"]]
    assert names[:6] == ["light_raw", "sonar_cm", "left_pct", "right_pct", "steer_deg", "speed_mm_s"]
    assert "gyro_dps" in names
    trace.columns["new_sensor"] = np.ones(len(trace))
    assert "new_sensor" in [c[0] for c in build_replay([("r", trace)])["runs"][0]["channels"]]


def test_timelines_follow_the_events() -> None:
    tl = timelines(synthetic_trace(15_000))
    assert [iv[2] for iv in tl["plan"]] == ["part_0", "part_1", "part_2", "part_3", "part_4", "part_5"]
    assert tl["plan"][0][:2] == [0.0, 10.0]
    assert tl["plan"][0][3] == "x.etr:10:3"
    machines = dict(tl["machines"])
    assert machines["m_0"] == [[5.0, 10.0, "st_1", "x.etr:101:3"]]  # ends with the item running it


def test_status_comes_from_the_stored_result_else_from_the_events() -> None:
    ok, bad = synthetic_trace(500), synthetic_trace(500, fail_at=1.0)
    assert status(ok)["failed"] is False
    assert status(bad) == {"failed": True, "why": "fall: front wheel fell off bridge", "missed": [],
                           "result_time_s": None, "run_time_s": None}
    ok.meta["result"] = {"completed": True, "failure": None, "result_time_s": 40.0,
                         "sections": [{"name": "area_2", "cleared": False}]}
    assert status(ok)["missed"] == ["area_2"] and not status(ok)["failed"]


def test_the_page_references_nothing_outside_itself(tmp_path: Path) -> None:
    out = write_replay(build_replay([("r", synthetic_trace(500, extra_kind="odd"))]), tmp_path / "r.html")
    text = out.read_text(encoding="utf-8")
    assert "default-src 'none'" in text  # the browser itself refuses any fetch
    assert not re.search(r"<(script|img|link|iframe)[^>]+(src|href)=\"(?!data:)", text)
    assert "https://" not in text
    # user text cannot end the data element early
    assert text.count("</script>") == 2


def test_non_finite_numbers_become_null_and_too_many_traces_are_refused() -> None:
    from etrobo_dsl.replay.page import MAX_TRACES

    trace = synthetic_trace(10)
    trace.events.append(type(trace.events[0])(float("nan"), "odd", "x", ""))
    text = render_html(build_replay([("r", trace)]))
    assert '[null,"odd","x",""]' in text
    with pytest.raises(UsageError, match=f"at most {MAX_TRACES}"):
        build_replay([("r", trace)] * (MAX_TRACES + 1))
