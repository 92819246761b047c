"""The replay page in a real browser (headless Chromium): it loads offline without a
console error or a request, the robot stands where the trace says at the slider's
time, events jump to their time, and each view is saved as a screenshot."""

from __future__ import annotations

from pathlib import Path
from typing import Any, Iterator

import numpy as np
import pytest

from etrobo_dsl.replay import build_replay, diff_traces, write_replay
from etrobo_dsl.sim.plot import course_of
from etrobo_dsl.tracefile import Trace, load_trace
from tests.replay.browser import Page, artifacts, chromium_or_skip
from tests.replay.conftest import synthetic_trace


@pytest.fixture(scope="module")
def browser() -> Iterator[Any]:
    executable = chromium_or_skip()
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=executable, args=["--no-sandbox"])
        try:
            yield b
        finally:
            b.close()


@pytest.fixture()
def open_page(browser: Any) -> Iterator[Any]:
    contexts = []

    def load(path: Path, width: int = 1500, height: int = 1300) -> Page:
        ctx = browser.new_context(viewport={"width": width, "height": height})
        contexts.append(ctx)
        page = ctx.new_page()
        wrapped = Page(page)
        # every request but the file itself is recorded and refused
        def route(r: Any) -> None:
            if r.request.url == path.resolve().as_uri():
                r.continue_()
            else:
                wrapped.requests.append(r.request.url)
                r.abort()
        page.route("**/*", route)
        page.goto(path.resolve().as_uri())
        page.wait_for_selector("body[data-ready='1']", timeout=15_000)
        return wrapped

    yield load
    for ctx in contexts:
        ctx.close()


def _pose(trace: Trace, t: float) -> tuple[float, float, float]:
    ts = trace["t_s"]
    return (float(np.interp(t, ts, trace["x_mm"])), float(np.interp(t, ts, trace["y_mm"])),
            float(np.interp(t, ts, np.unwrap(np.radians(trace["heading_deg"])))))


def _page(tmp_path: Path, runs: list[tuple[str, Trace]], name: str, **kw: Any) -> Path:
    return write_replay(build_replay(runs, **kw), tmp_path / f"{name}.html")


def test_one_run_loads_clean_and_the_slider_moves_the_robot_to_the_traced_pose(
        tmp_path: Path, open_page: Any, sim_traces: dict[str, Path]) -> None:
    trace = load_trace(sim_traces["nominal"])
    page = open_page(_page(tmp_path, [("nominal", trace)], "one"))
    assert page.console == [] and page.requests == []
    for t in (0.0, 3.21, 11.5, 20.0, 33.333, float(trace["t_s"][-1])):
        page.move_slider(t)
        robot = page.robot()
        assert robot["t"] == pytest.approx(t, abs=0.002 + 1e-6)  # the slider snaps to a tick (4 ms)
        x, y, h = _pose(trace, robot["t"])
        assert robot["x"] == pytest.approx(x, abs=1.0) and robot["y"] == pytest.approx(y, abs=1.0), t
        dh = (robot["heading"] - np.degrees(h) + 180) % 360 - 180
        assert abs(dh) < 0.5, t
    panels = page.page.locator("#plots .plot").evaluate_all("(ps) => ps.map((p) => p.dataset.panel)")
    assert panels == ["light", "motors and steering", "speed and sonar", "gyro"]
    page.move_slider(20.0)
    page.page.screenshot(path=str(artifacts() / "one-run.png"), full_page=True)
    page.page.locator("#map-pane").screenshot(path=str(artifacts() / "one-run-map.png"))
    page.page.locator("#timeline-pane").screenshot(path=str(artifacts() / "one-run-timeline.png"))
    page.page.locator("#plots").screenshot(path=str(artifacts() / "one-run-plots.png"))
    assert page.console == []


def test_between_decimated_samples_the_robot_is_where_the_full_trace_says(
        tmp_path: Path, open_page: Any, sim_traces: dict[str, Path]) -> None:
    trace = load_trace(sim_traces["nominal"])
    data = build_replay([("nominal", trace)], limit_bytes=300_000)
    stride = data["runs"][0]["stride"]
    assert stride >= 3
    page = open_page(write_replay(data, tmp_path / "decimated.html"))
    worst = 0.0
    for k in range(1, 200):
        t = round((k * 61 + 1) * 0.004, 3)  # ticks between the kept samples, all along the run
        if t > trace["t_s"][-1]:
            break
        page.move_slider(t)
        robot = page.robot()
        x, y, _h = _pose(trace, robot["t"])
        worst = max(worst, float(np.hypot(robot["x"] - x, robot["y"] - y)))
    assert worst < 2.0, f"{worst:.2f} mm from the traced pose with one sample every {stride} ticks"


def test_keys_step_a_tick_play_and_jump_between_events(tmp_path: Path, open_page: Any,
                                                       sim_traces: dict[str, Path]) -> None:
    trace = load_trace(sim_traces["nominal"])
    page = open_page(_page(tmp_path, [("nominal", trace)], "keys"))
    page.move_slider(10.0)
    page.page.keyboard.press("ArrowRight")
    assert page.state()["t"] == pytest.approx(10.004, abs=1e-6)
    x, y, _h = _pose(trace, 10.004)
    assert page.robot()["x"] == pytest.approx(x, abs=1.0) and page.robot()["y"] == pytest.approx(y, abs=1.0)
    page.page.keyboard.press("Shift+ArrowLeft")
    assert page.state()["t"] == pytest.approx(9.004, abs=1e-6)
    page.page.keyboard.press("]")
    later = [e.t_s for e in trace.events if e.t_s > 9.004 + 1e-6]
    assert page.state()["t"] == pytest.approx(later[0], abs=1e-6)
    page.page.keyboard.press(" ")
    page.page.wait_for_timeout(400)
    page.page.keyboard.press(" ")
    assert page.state()["t"] > later[0] + 0.1 and not page.state()["playing"]
    assert page.console == []


def test_clicking_an_event_jumps_to_its_time(tmp_path: Path, open_page: Any, sim_traces: dict[str, Path]) -> None:
    trace = load_trace(sim_traces["nominal"])
    page = open_page(_page(tmp_path, [("nominal", trace)], "click"))
    gate = next(e for e in trace.events if e.kind == "gate")
    mark = page.page.locator(f"#timeline rect.evm[data-kind='gate'][data-t='{round(gate.t_s, 6)}']")
    mark.click()
    assert page.state()["t"] == pytest.approx(gate.t_s, abs=1e-6)
    x, y, _h = _pose(trace, gate.t_s)
    assert page.robot()["x"] == pytest.approx(x, abs=1.0)
    # an event in the list, and a state in the timeline, jump too
    state = next(e for e in trace.events if e.kind == "state" and e.t_s > 20)
    page.page.locator("#events .ev", has_text=state.text).first.click()
    assert page.state()["t"] == pytest.approx(state.t_s, abs=1e-6)
    # the place in the strategy file is named beside the state
    assert "l_course.etr:" in page.page.locator("#here").inner_text()
    page.page.locator("#timeline rect.iv").nth(2).click()
    assert page.state()["t"] == pytest.approx(
        [iv[0] for iv in build_replay([("n", trace)])["runs"][0]["timelines"]["plan"]][2], abs=1e-6)


def test_an_unknown_event_kind_is_drawn_and_jumps_like_the_others(tmp_path: Path, open_page: Any) -> None:
    trace = synthetic_trace(5000, extra_kind="train_contact_new")
    page = open_page(_page(tmp_path, [("synthetic", trace)], "unknown"))
    assert page.console == [] and page.requests == []
    odd = next(e for e in trace.events if e.kind == "train_contact_new")
    page.page.locator("#timeline rect.evm[data-kind='train_contact_new']").click()
    assert page.state()["t"] == pytest.approx(odd.t_s, abs=1e-6)
    # its text (with markup in it) is shown as text
    assert page.page.locator("#events .ev", has_text="something new </script><b>x</b>").count() == 1


def test_overlaid_trials_highlight_the_failures(tmp_path: Path, open_page: Any, sim_traces: dict[str, Path]) -> None:
    runs = [(n, load_trace(sim_traces[n])) for n in ("nominal", "good", "failed")]
    page = open_page(_page(tmp_path, runs, "overlay"))
    assert page.console == [] and page.requests == []
    # the failed run is selected first and animated; the others are faint
    assert page.state()["run"] == 2
    assert page.page.locator(".run.failed").count() == 1
    assert "FAILED" in page.page.locator("#run-status").inner_text()
    assert page.page.locator("#paths polyline.other").count() == 2
    page.page.locator(".run[data-run='0']").click()
    assert page.state()["run"] == 0
    assert page.page.locator("#paths polyline.other.failed").count() == 1
    assert page.page.locator("#marks .fail-mark").count() == 1
    # the overview has a row per run; clicking one selects it at the time clicked
    assert page.page.locator("#overview .ov-row").count() == 3
    assert page.page.locator("#overview .ov-row.failed").count() == 1
    page.page.locator("#overview .ov-row[data-run='1']").click(position={"x": 400, "y": 4})
    assert page.state()["run"] == 1 and page.state()["t"] > 0
    page.move_slider(1.5)
    page.page.screenshot(path=str(artifacts() / "overlay.png"), full_page=True)
    assert page.console == []


def test_thirty_synthetic_trials_play_in_a_10_mb_page(tmp_path: Path, open_page: Any) -> None:
    runs = [(f"t{i:02d}", synthetic_trace(15_000, seed=i, fail_at=20.0 + i if i % 6 == 1 else None))
            for i in range(30)]
    path = _page(tmp_path, runs, "thirty")
    assert path.stat().st_size <= 10_000_000
    page = open_page(path)
    assert page.console == [] and page.requests == []
    page.page.evaluate("window.__frames = 0; const f = () => { window.__frames++; requestAnimationFrame(f); }; f();")
    t0 = page.state()["t"]
    page.page.keyboard.press(" ")
    page.page.wait_for_timeout(1000)
    page.page.keyboard.press(" ")
    frames = page.page.evaluate("window.__frames")
    assert page.state()["t"] > t0 + 0.5
    assert frames >= 5, f"{frames} frames in a second of playing 30 runs"
    page.page.screenshot(path=str(artifacts() / "thirty.png"), full_page=True)


def test_two_runs_show_their_diff(tmp_path: Path, open_page: Any, sim_traces: dict[str, Path]) -> None:
    a, b = load_trace(sim_traces["good"]), load_trace(sim_traces["failed"])
    d = diff_traces(a, b, names=("good", "failed"), course=course_of(a))
    page = open_page(_page(tmp_path, [("good", a), ("failed", b)], "diff", diff=d))
    assert page.console == []
    text = page.page.locator("#diff").inner_text()
    assert "apart in time" in text and "paths part" in text and "first different event" in text
    page.page.locator("#diff .jump").first.click()
    assert page.state()["t"] == pytest.approx(d["apart_in_time"]["a"]["t_s"], abs=1e-6)
    assert page.state()["run"] == 0
    assert page.page.locator("#marks .diff-mark").count() >= 2
    page.page.screenshot(path=str(artifacts() / "diff.png"), full_page=True)


def test_an_empty_and_a_damaged_trace_load_without_an_error(tmp_path: Path, open_page: Any) -> None:
    from etrobo_dsl.tracefile import TraceRecorder

    rec = TraceRecorder({"course": "L", "period_s": 0.004})
    empty = rec.to_trace()
    rec.mark(float("nan"), "odd", "no time")
    rec.row(0.0, 1.0, 2.0, float("nan"), float("nan"), float("inf"), 0, 0, float("nan"), 0)
    page = open_page(_page(tmp_path, [("empty", empty), ("damaged", rec.to_trace())], "edge"))
    page.page.keyboard.press("j")
    page.move_slider(0.0)
    assert page.state()["run"] == 1
    assert page.console == [] and page.requests == []
