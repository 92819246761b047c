"""One mistake, one finding, at the culprit's own token (both syntaxes where both apply)."""

from __future__ import annotations

from pathlib import Path

import pytest

from etrobo_dsl.lint import discover, lint_file, lint_text
from tests.lint.cases import SYNTAXES, machine

pytest.importorskip("etrobo_dsl.lang")
ROOT = Path(__file__).resolve().parents[2]

DRIVE = "drive(left=30 %, right=30 %, distance=100 mm)"


def _three(syntax: str, turn_to: str | None = "back", first: str = DRIVE) -> str:
    """go -> turn -> back -> finish; ``turn_to=None`` deletes turn's transition."""
    text = machine(syntax, [("go", first, [("done", "turn")]),
                            ("turn", DRIVE, [("done", turn_to)] if turn_to else []),
                            ("back", DRIVE, [("done", "finish")])])
    return text.replace("        transitions:\n      back:", "      back:")


def _only(text: str, syntax: str) -> tuple[str, str]:
    """The one finding of ``text``: (code, the text its span covers)."""
    report = lint_text(text, f"t.{syntax}")
    assert len(report.diagnostics) == 1, report.diagnostics
    (d,) = report.diagnostics
    s = d.span
    assert s is not None and s.line == s.end_line
    return d.code, text.splitlines()[s.line - 1][s.column - 1:s.end_column - 1]


@pytest.mark.parametrize("syntax", SYNTAXES)
def test_misspelt_target_is_one_finding_at_the_target(syntax: str) -> None:
    assert _only(_three(syntax, "bakc"), syntax) == ("E104", "bakc")


@pytest.mark.parametrize("syntax", SYNTAXES)
def test_deleted_transition_is_one_dead_end(syntax: str) -> None:
    assert _only(_three(syntax, None), syntax) == ("E204", "turn")


@pytest.mark.parametrize("syntax", SYNTAXES)
def test_unknown_argument_does_not_also_make_done_impossible(syntax: str) -> None:
    text = _three(syntax, first="drive(left=30 %, right=30 %, distnce=100 mm)")
    assert _only(text, syntax) == ("E106", "distnce")


def test_yaml_key_without_colon_is_reported_on_its_line() -> None:
    text = ("strategy: demo\nplan:\n  - run: m\nmachines:\n  m:\n    initial go\n"
            "    states:\n      go:\n        do: stop()\n"
            "        transitions: [{when: done, goto: finish}]\n      finish: final\n")
    report = lint_text(text, "t.yaml")
    (d,) = report.diagnostics
    assert (d.code, d.span.line, d.span.column) == ("E002", 6, 5)
    assert "':'" in d.message and d.hint == "a key needs ':' after it: write `initial: go`"


@pytest.mark.parametrize("syntax", SYNTAXES)
def test_param_default_of_the_wrong_dimension_is_blamed_alone(syntax: str) -> None:
    param = {"etr": "param back = 15 s range 0 mm .. 30 mm",
             "yaml": "params:\n  back: {value: 15 s, range: [0 mm, 30 mm]}"}[syntax]
    plan = {"etr": "plan {\n  section go { do drive(left=30 %, right=30 %, distance=back) "
                   "until done }\n}",
            "yaml": "plan:\n  - section: go\n    do: drive(left=30 %, right=30 %, "
                    "distance=back)\n    until: done"}[syntax]
    head = "strategy demo" if syntax == "etr" else "strategy: demo"
    text = f"{head}\n{param}\n{plan}\n"
    assert _only(text, syntax) == ("E304", "15 s")
    (d,) = lint_text(text, f"t.{syntax}").diagnostics
    assert "15 mm" in (d.hint or "")


@pytest.mark.parametrize("syntax", SYNTAXES)
def test_unbounded_wait_points_at_the_transition(syntax: str) -> None:
    text = machine(syntax, [("a", "line_trace(edge=left)", [("t_junction", "finish")])])
    code, where = _only(text, syntax)
    assert code == "W211"
    assert where == {"etr": "on t_junction -> finish",
                     "yaml": '{when: "t_junction", goto: finish}'}[syntax]


def test_duplicate_name_reads_as_a_sentence() -> None:
    text = machine("etr", [("go", "stop()", [("done", "finish")]),
                           ("go", "stop()", [("done", "finish")])])
    (d,) = lint_text(text, "t.etr").diagnostics
    assert d.message == "state 'go' is defined twice in machine 'm'"


@pytest.mark.parametrize("syntax", SYNTAXES)
def test_a_state_left_by_a_machine_level_transition_is_no_dead_end(syntax: str) -> None:
    text = {"etr": "strategy demo\nplan { run m() }\nmachine m {\n  initial go\n"
                   "  on elapsed >= 5 s -> finish\n  state go { do line_trace(edge=left) }\n"
                   "  final finish\n}\n",
            "yaml": "strategy: demo\nplan:\n  - run: m\nmachines:\n  m:\n    initial: go\n"
                    "    transitions: [{when: elapsed >= 5 s, goto: finish}]\n    states:\n"
                    "      go: {do: line_trace(edge=left)}\n      finish: final\n"}[syntax]
    assert lint_text(text, f"t.{syntax}").diagnostics == ()


@pytest.mark.parametrize("syntax", SYNTAXES)
def test_section_waiting_on_a_sensor_alone_warns(syntax: str) -> None:
    text = {"etr": "strategy demo\nplan {\n  section s { do line_trace(edge=left) "
                   "until sonar < 10 cm }\n}\n",
            "yaml": "strategy: demo\nplan:\n  - section: s\n    do: line_trace(edge=left)\n"
                    "    until: sonar < 10 cm\n"}[syntax]
    assert _only(text, syntax) == ("W211", "sonar < 10 cm")
    bounded = text.replace("sonar < 10 cm", "sonar < 10 cm or distance >= 2 m")
    assert lint_text(bounded, f"t.{syntax}").diagnostics == ()


@pytest.mark.parametrize("cond,never", [
    ("course_distance >= 300 mm and course_distance < 100 mm", True),
    ("course_distance >= 30 cm and course_distance < 100 mm", True),   # units converted
    ("course_distance > 10 cm and course_distance <= 100 mm", True),   # open end
    ("course_distance >= 10 cm and course_distance <= 100 mm", False),  # one point
    ("course_distance >= 300 mm or course_distance < 100 mm", False),
    ("100 mm > course_distance and course_distance >= far", True),     # param folded
    ("(course_distance > 3 m and course_distance < 1 m) or elapsed > 5 s", False),
    ("course_distance > 3 m and elapsed < 1 s", False),                 # two readings
])
def test_impossible_condition_by_intervals(cond: str, never: bool) -> None:
    text = (f"strategy demo\nparam far = 30 cm\nplan {{\n  section s {{ do "
            f"line_trace(edge=left) until {cond} }}\n}}\n")
    codes = [d.code for d in lint_text(text, "t.etr").diagnostics]
    assert ("W213" in codes) is never, codes


@pytest.mark.parametrize("syntax", SYNTAXES)
def test_a_transition_after_the_same_event_is_shadowed(syntax: str) -> None:
    text = machine(syntax, [("go", DRIVE, [("done", "a"), ("done", "finish")]),
                            ("a", "stop()", [("done", "finish")])])
    code, where = _only(text, syntax)
    assert code == "W214" and "finish" in where


def test_new_rules_are_silent_on_shipped_files() -> None:
    files = discover([str(ROOT / "strategies"), str(ROOT / "examples")])
    assert files
    found = [(f, d.code) for f in files for d in lint_file(f).diagnostics
             if d.code in ("W211", "W213", "W214", "E204")]
    assert found == []


def test_missing_sensor_fires_for_a_users_robot_profile(tmp_path: Path) -> None:
    profile = tmp_path / "my_bot.yaml"
    profile.write_text("name: my_bot\nsensors: [light, encoders]\n", encoding="utf-8")
    strategy = tmp_path / "s.etr"
    text = ("strategy demo\nplan {\n  section wait_train { do stop() "
            "until train_passed or elapsed >= 10 s }\n}\n")
    strategy.write_text(text, encoding="utf-8")
    assert lint_file(str(strategy)).diagnostics == ()  # the default robot has a sonar
    (d,) = lint_file(str(strategy), robot=str(profile)).diagnostics
    assert d.code == "E108" and "my_bot" in d.message and "sonar" in d.message
    line = text.splitlines()[d.span.line - 1]
    assert line[d.span.column - 1:d.span.end_column - 1] == "train_passed"
    assert lint_file(str(strategy), robot="nxtrike").diagnostics == ()


@pytest.mark.parametrize("syntax", SYNTAXES)
def test_misspelt_profile_does_not_also_leave_the_profile_unused(syntax: str) -> None:
    from tests.lint.cases import section

    text = section(syntax, "line_trace(edge=left, profile=curv)",
                   profiles={"curve": "pid(kp=1.0, ki=0, kd=0, speed=30 %)"})
    assert _only(text, syntax) == ("E102", "curv")


@pytest.mark.parametrize("cond,code", [
    ("course_distance >= 300 and course_distance < 100 mm", "E303"),
    ("course_distance >= 3 s and course_distance < 100 mm", "E304"),
])
def test_a_unit_mistake_is_not_also_an_impossible_condition(cond: str, code: str) -> None:
    text = f"strategy demo\nplan {{\n  section s {{ do line_trace(edge=left) until {cond} }}\n}}\n"
    assert [d.code for d in lint_text(text, "t.etr").diagnostics] == [code]


def test_a_state_transition_under_the_same_machine_level_one_is_shadowed() -> None:
    text = ("strategy demo\nplan { run m() }\nmachine m {\n  initial go\n"
            "  on elapsed >= 5 s -> finish\n"
            "  state go { do line_trace(edge=left) on elapsed >= 5 s -> go2 }\n"
            "  state go2 { do stop() on done -> finish }\n  final finish\n}\n")
    (d,) = lint_text(text, "t.etr").diagnostics
    assert d.code == "W214" and d.span.line == 6 and "(line 5)" in d.message


@pytest.mark.parametrize("syntax", SYNTAXES)
def test_misspelt_calibration_key_is_one_finding(syntax: str) -> None:
    body = {"etr": "calibration {\n  blak = sample\n  white = sample\n  threshold = 50 %\n}\n",
            "yaml": "calibration:\n  blak: sample\n  white: sample\n  threshold: 50 %\n"}[syntax]
    from tests.lint.cases import section

    text = section(syntax, "line_trace(edge=left)").replace("\n", "\n" + body, 1)
    assert _only(text, syntax) == ("E005", "blak")
    (d,) = lint_text(text, f"t.{syntax}").diagnostics
    assert d.fixes and d.fixes[0].replacement == "black"


def test_a_file_that_does_not_parse_reports_no_unused_suppressions() -> None:
    """No rule runs on a file that does not load, so its suppressions of rule codes
    cannot be judged unused: only the syntax error is reported."""
    from pathlib import Path

    from etrobo_dsl.lint import lint_text

    text = (Path(__file__).resolve().parents[2] / "strategies" / "r_course.etr").read_text()
    assert "ignore[W211]" in text
    broken = text.replace("state square {", "state square {{", 1)
    assert [d.code for d in lint_text(broken, "r.etr").diagnostics] == ["E001"]
