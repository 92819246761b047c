"""``etrobo-dsl robustness``: the window search, the literal rewrite, the command."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from etrobo_dsl.cli.main import main
from etrobo_dsl.lang import load_text
from etrobo_dsl.trials.robustness import (Item, Probe, check_rewrite, collect_items, find_window,
                                          knife_edge, literals, rewrite_literal, window_json)

# one lap of the oval: the goal gate is at s = 6000 mm, odometry reads a little less
STRATEGY = """strategy probe_lap
robot nxtrike
course oval

param lap_end = 6050 mm range 5000 mm .. 6150 mm "where the lap ends"

calibration {
  black = sample
  white = sample
  threshold = 50 %
}

profile steady = pid(kp=1, ki=0, kd=0.05, speed=50 %)

plan {
  section lap {
    do line_trace(edge=left, profile=steady)
    until course_distance >= lap_end + LIMIT mm
  }
}
"""


def _fake(low: float, high: float):
    def probe(item: Item, value: float) -> Probe:
        ok = low <= value <= high
        return Probe(value, ok, 1.0 if ok else 0.0, "" if ok else ("short" if value < low else "long"))
    return probe


def test_the_search_finds_both_edges_within_half_a_threshold() -> None:
    item = Item("x", "literal", 100.0, "mm")
    w = find_window(item, _fake(63.0, 131.0))
    assert 63.0 <= w.low < 63.0 + 5.0 and 131.0 - 5.0 < w.high <= 131.0
    assert (w.low_reason, w.high_reason) == ("short", "long")
    assert w.margin == pytest.approx(w.high - 100.0) and not knife_edge(w)
    assert len(w.probes) < 20  # adaptive, not a 1 mm grid over 70 mm


def test_a_tight_side_is_knife_edge_and_a_range_end_is_not() -> None:
    w = find_window(Item("x", "literal", 100.0, "mm"), _fake(60.0, 104.0))
    assert knife_edge(w) and window_json(w)["knife_edge"]
    ranged = find_window(Item("p", "param", 100.0, "mm", low=0.0, high=104.0), _fake(60.0, 1000.0))
    assert ranged.high == 104.0 and ranged.high_bound and not knife_edge(ranged)
    dead = find_window(Item("x", "literal", 100.0, "mm"), _fake(0.0, 50.0))
    assert dead.low is None and knife_edge(dead)


def test_angles_and_times_have_their_own_thresholds() -> None:
    w = find_window(Item("a", "literal", 90.0, "deg"), _fake(88.0, 200.0))  # 2 deg < 3 deg
    assert knife_edge(w)
    t = find_window(Item("t", "literal", 2.0, "s"), _fake(1.85, 9.0))  # 0.15 s < 10 % of 2 s
    assert knife_edge(t)


def test_a_literal_is_rewritten_in_place_and_checked() -> None:
    text = STRATEGY.replace("LIMIT", "50")
    strategy = load_text(text, "t.etr").strategy
    items = collect_items(strategy, "t.etr")
    lit = next(it for it in items if it.kind == "literal" and it.value == 50.0)
    assert [it.name for it in items if it.kind == "param"] == ["lap_end"]
    new = rewrite_literal(text, lit.span, "20.5 mm")
    assert new == text.replace("+ 50 mm", "+ 20.5 mm")  # every other byte the same
    assert check_rewrite(new, "t.etr", lit, 20.5) is None
    assert check_rewrite(new, "t.etr", lit, 50.0) is not None
    assert literals(load_text(new, "t.etr").strategy)[lit.index].value == 20.5


def _write(tmp_path: Path, limit: str) -> Path:
    path = tmp_path / "lap.etr"
    path.write_text(STRATEGY.replace("LIMIT", limit), encoding="utf-8")
    return path


def test_the_command_finds_the_goal_gate_edge_and_resumes(tmp_path: Path,
                                                         capsys: pytest.CaptureFixture[str]) -> None:
    path = _write(tmp_path, "50")
    out = tmp_path / "r.jsonl"
    argv = [str(path), "-n", "2", "--workers", "2", "--items", "lap_end", "--format", "json",
            "--out", str(out), "--search-limit", "64"]
    assert main(["robustness", *argv]) == 0
    row = json.loads(capsys.readouterr().out)["items"][0]
    # below ~5700 mm odometry the lap ends before the goal gate (s = 6000 mm)
    assert 5600 <= row["low"] <= 5800 and "goal gate" in row["beyond_low"]
    assert row["high"] == 6150 and row["high_is_range_end"] and not row["knife_edge"]
    lines = out.read_text().splitlines()
    judged = row["trials_now"] + sum(p["trials"] for p in row["probes"])
    assert judged <= len(lines) <= 2 * (len(row["probes"]) + 1)
    assert main(["robustness", *argv, "--resume"]) == 0
    assert json.loads(capsys.readouterr().out)["items"][0] == row
    assert out.read_text().splitlines() == lines  # nothing ran again


def test_a_literal_next_to_its_edge_is_flagged(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = _write(tmp_path, "50")
    text = path.read_text().replace("lap_end = 6050 mm", "lap_end = 5658 mm")
    path.write_text(text)
    line = next(i for i, ln in enumerate(text.splitlines(), 1) if "lap_end + 50 mm" in ln)
    where = f"{line}:{text.splitlines()[line - 1].index('50 mm') + 1}"
    argv = ["robustness", str(path), "-n", "2", "--workers", "2", "--items", where]
    assert main([*argv, "--strict"]) == 1
    report = capsys.readouterr().out
    assert f"KNIFE-EDGE {path}:{where} = 50 mm" in report and "1 knife-edge" in report
    assert "goal gate" in report
    assert path.read_text() == text  # the strategy itself is never rewritten


def test_unknown_item_is_a_usage_error(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = _write(tmp_path, "50")
    assert main(["robustness", str(path), "--items", "nope"]) == 2
    assert "no param or literal 'nope'" in capsys.readouterr().err
    assert main(["robustness", str(path), "--knife-edge", "speed=3"]) == 2
