"""Explained narrow windows: ``# etrobo: narrow[NAME] REASON`` on a literal's line."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from etrobo_dsl.cli.main import main
from etrobo_dsl.lang import convert_source, format_source, load_text
from etrobo_dsl.lang.narrow import explain, find_explanations, literal_names
from etrobo_dsl.trials.robustness import Item, Probe, collect_items, find_window, format_report, window_json

from tests.trials.test_robustness import STRATEGY

WHY = "the goal gate is 50 mm past it"
# the lap ends 50 mm after the param: 5658 mm + 50 mm is just past the goal gate's
# edge (tests/trials/test_robustness.py), so the 50 mm literal is knife-edge
LAP = (STRATEGY.replace("LIMIT", "50").replace("lap_end = 6050 mm", "lap_end = 5658 mm")
       .replace("lap_end + 50 mm\n", f"lap_end + 50 mm  # etrobo: narrow[course_distance] {WHY}\n"))


def _fake(low: float, high: float):
    def probe(item: Item, value: float) -> Probe:
        ok = low <= value <= high
        return Probe(value, ok, 1.0 if ok else 0.0, "" if ok else "fell")
    return probe


def test_the_comment_names_the_literal_it_explains() -> None:
    text = ("strategy s\nplan {\n  section a {\n"
            "    do drive(steer=5 deg, left=30 %, right=30 %, distance=40 mm)  # etrobo: narrow[distance] why\n"
            "    until distance >= 40 mm  # etrobo: narrow[distance, nope] - two\n  }\n}\n")
    strategy = load_text(text, "s.etr").strategy
    names = literal_names(strategy)
    assert sorted(n for (line, _), n in names.items() if line == 4) == ["distance", "left", "right", "steer"]
    items = collect_items(strategy, "s.etr")
    explained, warnings = explain(strategy, text, items)
    assert sorted(explained.values()) == ["two", "why"]  # the leading dash is not the reason
    marked = {it.span.column for it in items if it.name in explained and it.span.line == 4}
    assert marked == {text.splitlines()[3].index("40 mm") + 1}  # distance=40 mm, not steer's 5 deg
    assert warnings == ["line 5: '# etrobo: narrow[nope]' names no literal or param on its line "
                        "(names here: distance)"]
    assert explain(strategy, text, items, "s.etr")[1][0].startswith("s.etr:5: '# etrobo: narrow[nope]'")


def test_a_comment_without_a_name_or_a_reason_is_a_warning() -> None:
    found, bad = find_explanations("a  # etrobo: narrow\nb  # etrobo: narrow[x]\nc  # etrobo: narrow[x] ok\n")
    assert [(e.line, e.names, e.reason) for e in found] == [(3, ("x",), "ok")]
    assert len(bad) == 2 and "line 1" in bad[0] and "NAME" in bad[0] and "a reason" in bad[1]


def test_an_explained_narrow_window_is_not_knife_edge_and_a_stale_one_warns() -> None:
    item = Item("t.etr:3:5", "literal", 100.0, "mm")
    narrow = find_window(item, _fake(60.0, 104.0))
    row = window_json(narrow, explained="bounded by the bar")
    assert row["narrow"] and not row["knife_edge"] and row["explained"] == "bounded by the bar"
    assert not row["stale_explanation"]
    assert window_json(narrow)["knife_edge"]  # the same window without the comment
    wide = window_json(find_window(item, _fake(60.0, 140.0)), explained="bounded by the bar")
    assert wide["stale_explanation"] and not wide["knife_edge"] and not wide["narrow"]
    dead = window_json(find_window(item, _fake(0.0, 50.0)), explained="bounded by the bar")
    assert dead["knife_edge"]  # a comment never excuses failing where it stands
    text = format_report([row, wide], "title", ["line 9: something"])
    assert "  narrow (explained: bounded by the bar) t.etr:3:5 = 100 mm: window" in text
    assert "KNIFE-EDGE" not in text
    assert "warning: stale explanation" in text and "  warning: line 9: something" in text
    assert text.endswith("2 items, 0 knife-edge, 1 narrow (explained), 1 stale explanation")
    shown = format_report([window_json(narrow, explained="bar\x1b[2J")], "t", ["line 1: \x1b[2J"])
    assert "\x1b" not in shown  # the user's text reaches the terminal escaped


def check_explained(argv: list[str], capsys: pytest.CaptureFixture[str], why: str) -> str:
    """Run the one-item report ``argv`` (with --strict and --out) as JSON, check that its
    item is narrow and explained by ``why``, and return the text of the same report
    resumed from its trials."""
    assert main([*argv, "--format", "json"]) == 0
    report = json.loads(capsys.readouterr().out)
    row = report["items"][0]
    assert row["narrow"] and row["explained"] == why and not row["knife_edge"]
    assert row["margin"] < row["threshold"] and report["warnings"] == []
    assert main([*argv, "--resume"]) == 0
    return capsys.readouterr().out


def _where(text: str) -> str:
    line = next(i for i, ln in enumerate(text.splitlines(), 1) if "lap_end + 50" in ln)
    return f"{line}:{text.splitlines()[line - 1].index('50 mm') + 1}"


@pytest.mark.parametrize("syntax", ["etr", "yaml"])
def test_the_report_shows_an_explained_window_and_strict_passes(
        tmp_path: Path, capsys: pytest.CaptureFixture[str], syntax: str) -> None:
    text = LAP
    if syntax == "yaml":
        text = convert_source(load_text(LAP, "lap.etr").strategy, LAP, "etr", "yaml", "lap.yaml")
        # the converter keeps the comment on the literal's line
        assert f"lap_end + 50 mm  # etrobo: narrow[course_distance] {WHY}" in text
    path = tmp_path / f"lap.{syntax}"
    path.write_text(text, encoding="utf-8")
    out = tmp_path / "r.jsonl"
    argv = ["robustness", str(path), "-n", "2", "--workers", "2", "--items", _where(text), "--strict",
            "--out", str(out)]
    shown = check_explained(argv, capsys, WHY)
    assert f"narrow (explained: {WHY}) {path}:{_where(text)} = 50 mm: window" in shown
    assert shown.rstrip().endswith("1 items, 0 knife-edge, 1 narrow (explained)")
    if syntax == "etr":  # the same window without the explanation fails --strict
        path.write_text(text.replace("etrobo: narrow[", "etrobo: wide["), encoding="utf-8")
        assert main([*argv, "--resume"]) == 1
        assert f"KNIFE-EDGE {path}:{_where(text)} = 50 mm" in capsys.readouterr().out


MACHINE = """strategy s
robot nxtrike
plan {
  run m() as m
}
machine m() {
  initial a
  state a {
    do line_trace(edge=left)
    on t_junction(length=10 mm) if distance >= 150 mm -> b / stop()  # etrobo: narrow[length] bar
  }
  final b
}
"""


def test_convert_keeps_the_explanation_on_its_literals_line_both_ways() -> None:
    strategy = load_text(MACHINE, "m.etr").strategy
    yaml_text = convert_source(strategy, MACHINE, "etr", "yaml", "m.yaml")
    # the transition is four YAML lines; the comment is on the one with the literal
    assert "- when: t_junction(length=10 mm)  # etrobo: narrow[length] bar\n" in yaml_text
    assert yaml_text.count("etrobo: narrow") == 1
    assert "stop()  # etrobo: narrow[length] bar\n" in format_source(MACHINE, "m.etr")  # fmt keeps it
    back = convert_source(load_text(yaml_text, "m.yaml").strategy, yaml_text, "yaml", "etr", "m.etr")
    assert "-> b / stop()  # etrobo: narrow[length] bar\n" in back
    for text, name in ((MACHINE, "m.etr"), (yaml_text, "m.yaml")):
        loaded = load_text(text, name).strategy
        explained, warnings = explain(loaded, text, collect_items(loaded, name))
        assert list(explained.values()) == ["bar"] and warnings == []
