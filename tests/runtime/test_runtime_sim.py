"""End to end on the simulator: `simulate` on the oval test course, determinism,
the `sim --json` object, traces and plots through the CLI."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from etrobo_dsl.cli.main import main
from etrobo_dsl.errors import CourseError, StrategyError, UsageError
from etrobo_dsl.simulate import simulate
from etrobo_dsl.tracefile import load_trace

OVAL = """strategy oval_test
robot nxtrike
course oval
param lap = 6100 mm
calibration { black = sample  white = sample  threshold = 50 % }
profile steady = pid(kp=1.0, ki=0.0, kd=0.05, speed=50 %)
plan {
  section first { do line_trace(edge=left, profile=steady) until distance >= 1 m budget 5 s }
  section rest  { do line_trace(edge=left, profile=steady) until course_distance >= lap budget 1 s }
}
"""

REQUIRED = {"completed", "run_time_s", "bonus_s", "result_time_s", "sections", "failure",
            "sim_time_s", "wall_time_s", "strategy", "course", "seed", "overrides", "events"}


@pytest.fixture(scope="module")
def oval(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("sim") / "oval_test.etr"
    path.write_text(OVAL, encoding="utf-8")
    return path


@pytest.fixture(scope="module")
def lap(oval: Path) -> dict:
    return simulate(oval, seed=1)


def test_a_lap_of_the_oval(lap: dict) -> None:
    assert REQUIRED <= set(lap)
    assert lap["completed"] is True and lap["failure"] is None
    assert lap["end_reason"] == "plan_complete"
    assert 10.0 < lap["run_time_s"] < lap["sim_time_s"]  # the goal gate comes before 6100 mm
    assert lap["result_time_s"] == pytest.approx(lap["run_time_s"] - lap["bonus_s"])
    first, rest = [s for s in lap["sections"] if s["kind"] == "plan"]
    assert first["name"] == "first" and first["cleared"] and first["budget_met"] is True
    assert first["time_s"] == pytest.approx(1000 / 360, rel=0.3)  # ~0.36 m/s at 50 %
    assert rest["budget_met"] is False and rest["checkpoint_s"] == pytest.approx(rest["time_s"])
    assert lap["budgets"] == {"met": 1, "missed": 1}


def test_same_seed_same_result_and_trace(oval: Path, lap: dict, tmp_path: Path) -> None:
    a = simulate(oval, seed=1, trace_path=str(tmp_path / "a.npz"), events=True)
    b = simulate(oval, seed=1, trace_path=str(tmp_path / "b.npz"), events=True)
    wall = ("wall_time_s", "setup_s", "course_s", "run_wall_s", "raster", "trace")
    strip = lambda r: {k: v for k, v in r.items() if k not in wall}  # noqa: E731
    assert strip(a) == strip(b)
    assert strip(a)["events"] and len(strip(a)["events"]) == lap["events"]
    ta, tb = load_trace(a["trace"]), load_trace(b["trace"])
    assert len(ta) == a["ticks"]
    for name, column in ta.columns.items():
        assert (column == tb.columns[name]).all(), name
    assert ta.events == tb.events and ta.labels == tb.labels
    assert {"first", "rest"} <= set(ta.labels)  # rows labelled by the active section
    where = [e.source for e in ta.events if e.kind == "section"]
    assert where == [a["path"] + ":8:3", a["path"] + ":9:3"]


def test_overrides_change_the_run(oval: Path, lap: dict) -> None:
    short = simulate(oval, seed=1, overrides=["lap=3 m"])
    assert short["overrides"] == ["lap=3 m"]
    assert short["sim_time_s"] < lap["sim_time_s"] - 5
    assert short["completed"] is False  # stops before the goal gate


def test_errors_are_refused_before_running(oval: Path) -> None:
    with pytest.raises(StrategyError) as err:
        simulate(oval, overrides=["lap=3 s"])
    assert err.value.diagnostics
    with pytest.raises((UsageError, CourseError), match="nowhere"):
        simulate(oval, course="nowhere")


def test_cli_sim_json_trace_and_plot(oval: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    trace, png = tmp_path / "run.npz", tmp_path / "run.png"
    assert main(["sim", str(oval), "--seed", "1", "--json", "--trace", str(trace), "--plot", str(png)]) == 0
    obj = json.loads(capsys.readouterr().out)
    assert REQUIRED <= set(obj) and obj["completed"] is True
    assert trace.is_file() and png.is_file() and png.stat().st_size > 10_000


def test_cli_sim_human_summary_and_combined(oval: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["sim", str(oval), str(oval), "--seed", "1"]) == 0
    out = capsys.readouterr().out
    assert "oval_test" in out and "completed" in out and "missed" in out and "met" in out
    assert "combined result" in out and "total" in out
    assert main(["score", str(oval), str(oval), "--seed", "1", "--json"]) == 0
    obj = json.loads(capsys.readouterr().out)
    assert obj["combined"]["result_time_s"] == pytest.approx(2 * obj["runs"][0]["result_time_s"])


def test_cli_sim_lists_events_with_their_locations(oval: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["sim", str(oval), "--seed", "1", "--events"]) == 0
    out = capsys.readouterr().out
    assert "item_start" in out and f"{oval}:9:3" in out and "budget" in out


def test_wall_time_is_split_into_set_up_and_run(oval: Path, tmp_path: Path,
                                                monkeypatch: pytest.MonkeyPatch) -> None:
    from etrobo_dsl.sim import raster as R

    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))  # an empty disk cache ...
    monkeypatch.delenv("ETROBO_DSL_NO_CACHE", raising=False)
    monkeypatch.setattr(R, "_BASE", {})  # ... and a new process's empty memory
    monkeypatch.setattr(R, "_CACHE", {})
    first = simulate(oval, seed=1)
    assert first["raster"] == "drawn, cached"
    for r in (first, simulate(oval, seed=1)):
        assert 0 < r["course_s"] <= r["setup_s"]
        assert 0 < r["run_wall_s"]
        assert r["setup_s"] + r["run_wall_s"] <= r["wall_time_s"]
    monkeypatch.setattr(R, "_BASE", {})
    monkeypatch.setattr(R, "_CACHE", {})
    assert simulate(oval, seed=1)["raster"] == "disk cache"


def test_the_summary_gives_the_run_speed_apart_from_the_set_up() -> None:
    from etrobo_dsl.cli.cmd_sim import timing

    r = {"sim_time_s": 16.6, "run_wall_s": 0.06, "setup_s": 0.68, "wall_time_s": 0.75,
         "raster": "drawn, cached", "events": 5}
    assert timing(r) == ("simulated 16.60 s in 0.06 s (277x real time); set-up 0.68 s "
                         "(course drawn; cached for next time); 5 events")
    assert "(course from cache)" in timing({**r, "raster": "disk cache"})
    old = {"sim_time_s": 16.6, "wall_time_s": 0.74, "events": [1, 2]}  # an object without the split
    assert timing(old) == "simulated 16.60 s in 0.74 s wall (22x real time), 2 events"
