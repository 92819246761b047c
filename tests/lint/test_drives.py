"""The linter knows the robot's drive (E109 wrong-drive): a trike's steering on a
differential robot and a circle tighter than the trike can steer are errors at the
argument, with a hint; the catalog shows each primitive's drives."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from etrobo_dsl.cli.main import main
from etrobo_dsl.errors import CourseError
from etrobo_dsl.lint import lint_text
from etrobo_dsl.robot import load_robot


def _lint(robot: str, do: str, until: str = "done", head: str = "") -> list:  # type: ignore[type-arg]
    text = f"strategy demo\nrobot {robot}\n{head}plan {{\n  section a {{ do {do} until {until} }}\n}}\n"
    return [d for d in lint_text(text).diagnostics if d.is_error]


def test_steer_on_a_differential_robot_is_refused_at_the_argument() -> None:
    found = _lint("spike", "drive(steer=20 deg, left=50 %, right=30 %, distance=100 mm)")
    assert [d.code for d in found] == ["E109"]
    d = found[0]
    assert d.span is not None and (d.span.line, d.span.column) == (4, 24)  # at `steer`
    assert "steer=" in d.message and "spike" in d.message
    assert d.hint is not None and "spike turns by wheel speeds: remove steer=" in d.hint
    # the same call without steer= is clean, and a trike may steer
    assert _lint("spike", "drive(left=50 %, right=30 %, distance=100 mm)") == []
    assert _lint("nxtrike", "drive(steer=20 deg, left=50 %, right=30 %, distance=100 mm)") == []


def test_turn_with_steer_on_a_differential_robot() -> None:
    found = _lint("hackev", "turn(angle=90 deg, steer=40 deg)")
    assert [d.code for d in found] == ["E109"]
    assert "pivots on the spot" in (found[0].hint or "")
    assert _lint("hackev", "turn(angle=90 deg)") == []
    # a positional argument is the same argument
    assert [d.code for d in _lint("spike", "turn(90 deg, 40 %, 30 deg)")] == ["E109"]


def test_a_trike_only_reading_on_a_differential_robot() -> None:
    found = _lint("spike", "drive(left=40 %, right=20 %)", until="steering > 5 deg")
    assert [d.code for d in found] == ["E109"]  # not also E108 missing-sensor
    assert "steering is for a steered trike" in found[0].message
    assert _lint("nxtrike", "drive(steer=5 deg, left=40 %, right=20 %)", until="steering > 5 deg") == []


def test_a_circle_tighter_than_the_trike_can_steer() -> None:
    # nxtrike: wheelbase 170 mm, steering +-80 deg -> 170 / tan 80 deg = 30 mm
    found = _lint("nxtrike", "circle_turn(angle=90 deg, radius=20 mm)")
    assert [d.code for d in found] == ["E109"]
    assert "at least 30 mm" in found[0].message and found[0].span.column == 44  # type: ignore[union-attr]
    assert _lint("nxtrike", "circle_turn(angle=90 deg, radius=31 mm)") == []
    # a param is folded; an override is seen
    head = "param r = 2 cm\n"
    assert [d.code for d in _lint("nxtrike", "circle_turn(angle=90 deg, radius=r)", head=head)] == ["E109"]
    # a differential robot turns on any radius (the inner wheel reverses below tread/2)
    assert _lint("spike", "circle_turn(angle=90 deg, radius=20 mm)") == []


def test_primitives_and_schema_show_the_drives(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["primitives", "--json"]) == 0
    data = {p["name"]: p for p in json.loads(capsys.readouterr().out)}
    assert data["steering"]["drives"] == ["steered_trike"]
    assert data["line_trace"]["drives"] == ["steered_trike", "differential"]
    steer = next(a for a in data["drive"]["params"] if a["name"] == "steer")
    assert steer["drives"] == ["steered_trike"]
    assert main(["primitives", "turn"]) == 0
    out = capsys.readouterr().out
    assert "drives: steered_trike, differential" in out and "only steered_trike" in out
    assert main(["schema"]) == 0
    assert "(drives: steer=: steered_trike)" in capsys.readouterr().out


def test_profile_drive_key_is_validated(tmp_path: Path) -> None:
    good = tmp_path / "mine.yaml"
    good.write_text("name: mine\ndrive: differential\ngeometry: {wheel_diameter_mm: 56, "
                    "tread_mm: 110, caster_mm: -80}\n", encoding="utf-8")
    assert load_robot(str(good)).differential
    for body, words in (("drive: tank\n", "is not a drive"),
                        ("drive: differential\ngeometry: {wheel_diameter_mm: 56, tread_mm: 110}\n",
                         "geometry.caster_mm must be a number"),
                        ("drive: differential\ngeometry: {wheel_diameter_mm: 56, tread_mm: 0, "
                         "caster_mm: -80}\n", "geometry.tread_mm must be positive")):
        bad = tmp_path / f"bad{len(words)}.yaml"
        bad.write_text("name: bad\n" + body, encoding="utf-8")
        with pytest.raises(CourseError, match=words):
            load_robot(str(bad))
    assert load_robot("nxtrike").drive == "steered_trike" and load_robot("spike").drive == "differential"
