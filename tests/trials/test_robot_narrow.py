"""A robot profile explains a narrow assumption as a strategy explains a literal:
``# etrobo: narrow[KEY] REASON`` on the assumption's line of the profile YAML."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from etrobo_dsl.cli.main import main
from etrobo_dsl.trials.robot_items import explain_robot, profile_text, robot_items
from etrobo_dsl.trials.robustness import Item, Probe, find_window, format_report, window_json

from tests.trials.test_robustness_narrow import check_explained
from tests.trials.test_robustness_search import _oval

WHY = "the odometry counts the wheel: measure yours"
WHEEL = "wheel_diameter_mm: 81.6    # docs/facts.md: rear wheel 81.6 mm"


def _profile(tmp_path: Path, comment: str) -> Path:
    text = profile_text("nxtrike").replace(WHEEL, f"wheel_diameter_mm: 81.6    # assumption{comment}")
    assert text != profile_text("nxtrike")
    path = tmp_path / "mine.yaml"
    path.write_text(text, encoding="utf-8")
    return path


def test_the_comment_names_an_assumption_on_its_line() -> None:
    text = ("geometry:\n"
            "  tread_mm: 150   # assumption  # etrobo: narrow[tread_mm] turns scale with it\n"
            "  wheelbase_mm: 170  # assumption  # etrobo: narrow[geometry.wheelbase_mm] - radii too\n"
            "  sensor_offset_mm: 60  # assumption  # etrobo: narrow[tread_mm] wrong line\n"
            "  mass_kg: 0.9  # assumption  # etrobo: narrow\n"
            "  wheel_diameter_mm: 81.6  # etrobo: narrow[wheel_diameter_mm] published\n")
    items = robot_items(None, "x.etr", "nxtrike")
    explained, warnings = explain_robot(text, items, "mine.yaml")
    assert explained == {"robot:geometry.tread_mm": "turns scale with it",
                         "robot:geometry.wheelbase_mm": "radii too"}
    assert warnings[0].startswith("mine.yaml:5: '# etrobo: narrow' without the literal's NAME")
    assert warnings[1:] == [
        "mine.yaml:4: '# etrobo: narrow[tread_mm]' names no assumption on its line "
        "(assumptions here: geometry.sensor_offset_mm)",
        "mine.yaml:6: '# etrobo: narrow[wheel_diameter_mm]' names no assumption on its line "
        "(assumptions here: none)"]
    # only the items the report probes are explained
    only = [it for it in items if it.name == "robot:geometry.wheelbase_mm"]
    assert explain_robot(text, only, "mine.yaml")[0] == {"robot:geometry.wheelbase_mm": "radii too"}


def test_an_explained_robot_window_shows_as_narrow() -> None:
    item = Item("robot:geometry.tread_mm", "robot", 150.0, None, 75.0, 225.0, range_is_limit=True)

    def probe(it: Item, value: float) -> Probe:
        ok = 142.0 <= value <= 166.0
        return Probe(value, ok, 1.0 if ok else 0.0, "" if ok else "fell")

    row = window_json(find_window(item, probe), explained="turns scale with it")
    assert row["narrow"] and not row["knife_edge"]
    text = format_report([row], "t")
    assert "  narrow (explained: turns scale with it) robot:geometry.tread_mm = 150: window" in text
    assert text.endswith("1 items, 0 knife-edge, 1 narrow (explained)")

    def wide(it: Item, value: float) -> Probe:
        return Probe(value, 120.0 <= value <= 180.0, 1.0, "")

    stale = window_json(find_window(item, wide), explained="turns scale with it")
    assert stale["stale_explanation"] and not stale["knife_edge"]
    assert "warning: stale explanation" in format_report([stale], "t")


def test_the_report_reads_the_profiles_comment(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    # a smaller real wheel covers less ground than the odometry counts: the lap ends
    # before the goal gate, so the wheel's window is narrow (as in test_robustness_search)
    profile = _profile(tmp_path, f"  # etrobo: narrow[wheel_diameter_mm] {WHY}")
    path = _oval(tmp_path, "mine.yaml")
    out = tmp_path / "r.jsonl"
    argv = ["robustness", str(path), "-n", "2", "--workers", "2", "--items",
            "robot:geometry.wheel_diameter_mm", "--robot-span", "0.2", "--strict", "--out", str(out)]
    shown = check_explained(argv, capsys, WHY)
    assert f"narrow (explained: {WHY}) robot:geometry.wheel_diameter_mm = 81.6: window" in shown
    # without the comment the same window is knife-edge and fails --strict
    _profile(tmp_path, "")
    assert main([*argv, "--resume"]) == 1
    assert "KNIFE-EDGE robot:geometry.wheel_diameter_mm = 81.6" in capsys.readouterr().out
    # a malformed comment is a warning located in the profile; the item stays knife-edge
    _profile(tmp_path, "  # etrobo: narrow[wheel_diameter_mm]")
    assert main([*argv, "--resume", "--format", "json"]) == 1
    report = json.loads(capsys.readouterr().out)
    assert report["items"][0]["knife_edge"]
    assert [w.split(": ", 1)[0] for w in report["warnings"]] == [f"{profile}:8"]
    assert "without a reason" in report["warnings"][0]
