"""When `done` can fire (catalog `completes_when`) and which readings wait on the world."""

from __future__ import annotations

import pytest

from etrobo_dsl.catalog import default_catalog
from etrobo_dsl.lint import lint_text


def _machine(body: str) -> str:
    return ("strategy t\nplan { run m() }\nmachine m {\n  initial a\n"
            f"  state a {{ {body} }}\n  final finish\n}}\n")


def _codes(text: str, path: str = "t.etr") -> list[str]:
    return [d.code for d in lint_text(text, path).diagnostics]


@pytest.mark.parametrize("call, fires", [
    ("drive(left=30 %, right=30 %)", False),
    ("drive(left=30 %, right=30 %, distance=50 mm)", True),
    ("drive(left=30 %, right=30 %, time=1 s)", True),
    ("drive(0 deg, 30 %, 30 %, 50 mm)", True),  # positional distance
    ("drive(0 deg, 30 %, 30 %)", False),
])
def test_drive_done_needs_distance_or_time(call: str, fires: bool) -> None:
    codes = _codes(_machine(f"do {call} on done -> finish"))
    assert ("E205" not in codes) is fires, codes


def test_drive_done_message_names_the_missing_arguments() -> None:
    d = [d for d in lint_text(_machine("do drive(left=30 %, right=30 %) on done -> finish"),
                              "t.etr").diagnostics if d.code == "E205"]
    assert len(d) == 1 and "without `distance` or `time`" in d[0].message
    assert d[0].hint and "distance" in d[0].hint


def test_catalog_completes_when() -> None:
    drive = default_catalog().get("drive")
    assert drive is not None and drive.completes_when == ("distance", "time")
    assert not drive.completes_with(["steer", "left", "right"])
    assert drive.completes_with(["left", "time"])
    straight = default_catalog().get("straight")
    assert straight is not None and straight.completes_with([])  # empty: always completes
    line_trace = default_catalog().get("line_trace")
    assert line_trace is not None and not line_trace.completes_with(["edge"])


def test_a_section_with_an_unbounded_drive_never_ends() -> None:
    text = "strategy t\nplan {\n  section s { do drive(left=30 %, right=30 %) }\n}\n"
    assert "E502" in _codes(text)
    bounded = text.replace("right=30 %)", "right=30 %, distance=50 mm)")
    assert "E502" not in _codes(bounded)


@pytest.mark.parametrize("event, warns", [
    ("sonar < 10 cm", True),
    ("light < 20 %", True),
    ("sonar < 10 cm and light < 20 %", True),
    ("sonar < 10 cm or elapsed >= 3 s", False),
    ("sonar < 10 cm or distance >= 300 mm", False),
    ("distance >= 300 mm", False),
    ("heading >= 90 deg", False),
    ("left_encoder >= 360 deg", False),
    ("elapsed >= 3 s", False),
])
def test_a_sensor_reading_can_wait_for_ever(event: str, warns: bool) -> None:
    codes = _codes(_machine(f"do line_trace(edge=left) on {event} -> finish"))
    assert ("W211" in codes) is warns, codes


def test_a_sensor_reading_with_a_timeout_is_bounded() -> None:
    text = _machine("do line_trace(edge=left) on sonar < 10 cm -> finish timeout 5 s -> finish")
    assert "W211" not in _codes(text)


def test_a_sensor_reading_in_yaml() -> None:
    text = ("strategy: t\nplan:\n  - run: m\nmachines:\n  m:\n    initial: a\n    states:\n"
            "      a:\n        do: line_trace(edge=left)\n"
            "        transitions: [{when: light < 20 %, goto: finish}]\n      finish: final\n")
    assert "W211" in _codes(text, "t.yaml")
    bounded = text.replace("light < 20 %", "light < 20 % or elapsed >= 2 s")
    assert "W211" not in _codes(bounded, "t.yaml")


def test_unbounded_drive_done_does_not_bound_a_sensor_wait() -> None:
    text = _machine("do drive(left=30 %, right=30 %) on done or sonar < 10 cm -> finish")
    assert "W211" in _codes(text)
    bounded = text.replace("right=30 %)", "right=30 %, time=2 s)")
    assert "W211" not in _codes(bounded)
