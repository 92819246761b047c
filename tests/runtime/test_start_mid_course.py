"""Start where you are working: `--start s=DISTANCE` or `--start X,Y,HEADING` puts the
robot mid-course, `--from-item NAME` starts the plan at that item."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from etrobo_dsl.cli.main import main
from etrobo_dsl.errors import UsageError
from etrobo_dsl.sim import Simulator
from etrobo_dsl.sim.geometry import Pose
from etrobo_dsl.simulate import simulate
from etrobo_dsl.startpoint import parse_start

R = str(Path(__file__).resolve().parents[2] / "strategies" / "r_course.etr")


@pytest.fixture(scope="module")
def shinkansen_on() -> dict:
    # the R course's Shinkansen and parking, from the left curve after Figure L
    return simulate(R, start="s=13850mm", from_item="shinkansen", events=True)


def test_the_plan_starts_at_the_item_and_the_robot_where_it_was_put(shinkansen_on: dict) -> None:
    run = shinkansen_on
    plan = [s["name"] for s in run["sections"] if s["kind"] == "plan"]
    assert plan == ["shinkansen", "parallel_parking"]
    first = [e for e in run["events"] if e["kind"] == "item_start"]
    assert first[0]["name"] == "shinkansen" and first[0]["t_s"] == 0.0
    difficult = {s["name"]: s for s in run["sections"] if s["kind"] == "difficult"}
    assert difficult["shinkansen"]["cleared"] and difficult["parallel_parking"]["cleared"]
    assert difficult["figure_l"]["why"] == "behind the start"
    assert run["start"] == "s=13850mm" and run["from_item"] == "shinkansen"
    # the odometry's course distance began at 13850 mm: approach ended at its 14368 mm
    approach = [e for e in run["events"] if e["kind"] == "transition" and "approach ->" in e["name"]]
    assert approach and "course_distance >= 14368 mm" in approach[0]["detail"]
    assert approach[0]["t_s"] < 5.0
    assert "having started past the goal gate" in run["reason"]


def test_without_from_item_the_whole_plan_runs_from_the_start_point() -> None:
    sim = Simulator("R", start=13850.0)
    assert sim.course_distance_mm() == pytest.approx(13850, abs=10)
    assert sim.scorer.next_gate == len(sim.course.gates)  # both gates lie behind


def test_a_pose_start() -> None:
    sim = Simulator("oval", start=Pose(1500.0, 300.0, 0.0))
    assert (sim.x, sim.y) == (1500.0, 300.0)
    assert sim.start_s_mm == pytest.approx(600, abs=10)  # the oval's line starts at x 900


def test_trials_and_the_replay_keep_the_start(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "r.jsonl"
    assert main(["trials", R, "-n", "1", "--workers", "1", "--randomize", "none", "--start", "s=13850mm",
                 "--from-item", "shinkansen", "--out", str(out), "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    rates = {s["name"]: s["successes"] for s in summary["sections"]}
    assert rates == {"figure_l": 0, "shinkansen": 1, "parallel_parking": 1}
    record = json.loads(out.read_text().splitlines()[0])
    assert record["start"] == "s=13850mm" and record["from_item"] == "shinkansen"
    assert main(["sim", "--trial", f"{out}:0", "--json"]) == 0
    again = json.loads(capsys.readouterr().out)
    assert again["result_time_s"] == record["result_time_s"] and again["sim_time_s"] == record["sim_time_s"]


@pytest.mark.parametrize("text, words", [
    ("s=14250", "has no unit"), ("s=3deg", "not a unit of length"), ("1,2", "expected s=DISTANCE"),
    ("1200mm,800mm,90", "has no unit"), ("s=-5mm", "0 or more")])
def test_bad_starts_are_usage_errors(text: str, words: str) -> None:
    with pytest.raises(UsageError, match=words):
        parse_start(text)


def test_parsed_starts() -> None:
    assert parse_start("s=14.25m") == 14250.0
    assert parse_start("1200mm, 80cm, 90deg") == (1200.0, 800.0, 90.0)


def test_an_unknown_item_names_the_plans_items(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["sim", R, "--start", "s=1m", "--from-item", "figure_ll"]) == 2
    err = capsys.readouterr().err
    assert "no item 'figure_ll'" in err and "figure_l, shinkansen" in err
