"""Why a run failed, in words: every run has a one-line ``reason`` (what, where, when,
in which item or state), every uncleared section says why, and the course's events
(gates, contacts, stalls, the end) are in the event log with their place, in time order."""

from __future__ import annotations

from pathlib import Path

import pytest

from etrobo_dsl.cli.main import main
from etrobo_dsl.simulate import simulate

DATA = Path(__file__).resolve().parents[2] / "etrobo_dsl" / "data" / "courses"
HEAD = """strategy why
robot nxtrike
course {course}
calibration {{ black = sample  white = sample  threshold = 50 % }}
profile steady = pid(kp=1.0, ki=0.0, kd=0.05, speed={speed})
param start_wait = 0 s
plan {{
{items}
}}
"""


def _write(tmp_path: Path, items: str, course: str = "oval", speed: str = "50 %") -> Path:
    path = tmp_path / "why.etr"
    path.write_text(HEAD.format(course=course, speed=speed, items=items), encoding="utf-8")
    return path


def _in_time_order(events: list[dict]) -> bool:
    return all(a["t_s"] <= b["t_s"] for a, b in zip(events, events[1:]))


def test_a_plan_that_ends_before_the_goal_gate_says_how_far_before(tmp_path: Path) -> None:
    path = _write(tmp_path, "  section lap { do line_trace(edge=left, profile=steady) "
                            "until course_distance >= 5000 mm }")
    run = simulate(path, events=True)
    assert run["completed"] is False and run["end_reason"] == "plan_complete"
    reason = run["reason"]
    assert reason.startswith("plan ended at ") and "at odometry 500" in reason
    course_s = float(reason.split("(course s ")[1].split(" mm)")[0])
    gap = float(reason.split("), ")[1].split(" mm before")[0])
    assert gap == pytest.approx(6000 - course_s, abs=1)  # the goal gate is at 6000 mm
    assert 600 < gap < 1100 and reason.endswith("mm before the goal gate")
    assert run["reason_key"] == "plan ended before the goal gate"


def test_touching_the_train_is_an_event_with_its_place_and_the_sections_reason(tmp_path: Path) -> None:
    # the test course's straight crosses the train's loop; going at once meets the train
    path = _write(tmp_path, "  section hold { do wait(time=start_wait) until done }\n"
                            "  section go { do line_trace(edge=left, profile=steady) "
                            "until course_distance >= 2500 mm }", course="train")
    run = simulate(path, overrides=["start_wait=1 s"], events=True)
    contact = [e for e in run["events"] if e["kind"] == "contact"]
    assert contact and contact[0]["name"] == "train" and contact[0]["in"] == "go"
    assert 900 < contact[0]["x_mm"] < 1600
    (sec,) = [s for s in run["sections"] if s["kind"] == "difficult"]
    assert sec["cleared"] is False
    assert sec["reason"] == (f"touched the train at {contact[0]['t_s']:.1f} s in go, "
                             f"x {round(contact[0]['x_mm'])} y {round(contact[0]['y_mm'])} mm")
    assert "touched the train at" in run["reason"] and run["reason_key"] == "touched the train"
    gates = [e for e in run["events"] if e["kind"] == "gate"]
    assert [g["name"] for g in gates][:1] == ["enter shinkansen"]
    assert _in_time_order(run["events"])


def test_standing_pinned_against_a_step_until_the_time_limit_is_a_stall(tmp_path: Path) -> None:
    # your own copy of the step course with a 20 s limit: too little power to climb
    text = (DATA / "step.yaml").read_text(encoding="utf-8").replace("time_limit_s: 120", "time_limit_s: 20")
    (tmp_path / "short_step.yaml").write_text(text, encoding="utf-8")
    path = _write(tmp_path, "  section go { do line_trace(edge=left, profile=steady) "
                            "until course_distance >= 2300 mm }", course='"short_step.yaml"',
                  speed="20 %")
    run = simulate(path, events=True)
    stalls = [e for e in run["events"] if e["kind"] == "stall"]
    assert len(stalls) == 1 and stalls[0]["in"] == "go"
    assert stalls[0]["name"].startswith("against the edge of step (front wheel) from ")
    assert stalls[0]["name"].endswith("to the time limit")
    assert run["reason"].startswith("stalled against the edge of step (front wheel) from ")
    assert "to the time limit in go, x " in run["reason"]
    assert run["reason_key"] == "stalled against the edge of step (front wheel) in go"
    assert _in_time_order(run["events"])


def test_leaving_the_mat_says_which_wheel_where_and_when(tmp_path: Path) -> None:
    path = _write(tmp_path, "  section off { do drive(steer=0 deg, left=50 %, right=50 %, time=30 s) "
                            "until done }", course="straight")
    run = simulate(path, events=True)
    assert run["failure"]["kind"] == "course_out"
    assert run["reason"].startswith("front wheel left the mat at ")
    assert " in off, x " in run["reason"] and "(course s " in run["reason"]
    assert run["reason_key"] == "front wheel left the mat in off"
    assert run["events"][-1]["kind"] in ("run_end", "course_out", "device_end")
    assert any(e["kind"] == "course_out" for e in run["events"])


def test_a_clean_run_says_so_and_sim_prints_the_reason(tmp_path: Path,
                                                     capsys: pytest.CaptureFixture[str]) -> None:
    path = _write(tmp_path, "  section lap { do line_trace(edge=left, profile=steady) "
                            "until course_distance >= 6100 mm }")
    assert main(["sim", str(path)]) == 0
    out = capsys.readouterr().out
    assert "  why: completed in " in out
    run = simulate(path)
    assert run["reason_key"] == "ok" and isinstance(run["events"], int)
