"""The checks of issue 2 that the rule docs do not already exercise, in both syntaxes."""

from __future__ import annotations

import pytest

from .cases import SYNTAXES, machine, section
from etrobo_dsl.lint import lint_text

pytest.importorskip("etrobo_dsl.lang")

DRIVE = "drive(left=30 %, right=30 %, distance=100 mm)"

#: (id, builder kwargs for a failing case, code, builder kwargs for the fixed case)
SECTION_CASES = [
    ("profile-as-power", dict(do="line_trace(edge=left, speed=curve)",
                              profiles={"curve": "pid(kp=1.0)"}), "E302",
     dict(do="line_trace(edge=left, profile=curve)", profiles={"curve": "pid(kp=1.0)"})),
    ("detector-vs-number", dict(do="line_trace(edge=left)", until="t_junction >= 3"), "E302",
     dict(do="line_trace(edge=left)", until="t_junction or course_distance >= 3 m")),
    ("reading-as-condition", dict(do="line_trace(edge=left)", until="course_distance"), "E302",
     dict(do="line_trace(edge=left)", until="course_distance >= 1 m")),
    ("arith-mismatch", dict(do="line_trace(edge=left)", until="course_distance >= 3 mm + 2 s"),
     "E304", dict(do="line_trace(edge=left)", until="course_distance >= 3 mm + 2 cm")),
    ("negative-duration", dict(do="wait(time=-1 s)", until="done"), "E305",
     dict(do="wait(time=1 s)", until="done")),
    ("power-over", dict(do="drive(left=120 %, right=30 %, distance=10 mm)", until="done"),
     "E305", dict(do="drive(left=100 %, right=30 %, distance=10 mm)", until="done")),
    ("steer-wrong-dim", dict(do="drive(steer=10 mm, left=30 %, right=30 %, time=1 s)",
                             until="done"),
     "E304", dict(do="drive(steer=10 deg, left=30 %, right=30 %, time=1 s)", until="done")),
    ("bare-param", dict(do="drive(left=30 %, right=30 %, distance=d)", until="done",
                        params={"d": "15"}), "E303",
     dict(do="drive(left=30 %, right=30 %, distance=d)", until="done", params={"d": "15 mm"})),
    ("param-range", dict(do="drive(left=30 %, right=30 %, distance=d)", until="done",
                         params={"d": "-15 mm"}), "E305",
     dict(do="drive(left=30 %, right=30 %, distance=d)", until="done", params={"d": "15 mm"})),
    ("section-until-done", dict(do="line_trace(edge=left)", until="done"), "E205",
     dict(do="line_trace(edge=left)", until="t_junction")),
    ("condition-as-action", dict(do="t_junction()"), "E101", dict(do="line_trace(edge=left)")),
    ("action-as-condition", dict(do="line_trace(edge=left)", until="stop()"), "E101",
     dict(do="line_trace(edge=left)", until="line_lost")),
    ("value-not-produced-kind", dict(do="plan_route(layout=30 mm)", until="done"), "E302",
     dict(do="stop()", until="done")),
    ("bind-without-value", dict(do="stop() -> x", until="done"), "E302",
     dict(do="read_barcode() -> x", until="done")),
    ("division-by-zero", dict(do="drive(left=30 %, right=30 %, distance=p)", until="done",
                              params={"p": "10 mm / 0"}), "E305",
     dict(do="drive(left=30 %, right=30 %, distance=p)", until="done", params={"p": "10 mm / 2"})),
    ("no-until", dict(do="line_trace(edge=left)", until=None), "E502",
     dict(do="line_trace(edge=left)")),
    # without `until` a section ends when its action completes (docs/runtime.md)
    ("no-until-completing", dict(do="line_trace(edge=left)", until=None), "E502",
     dict(do="straight(distance=100 mm)", until=None)),
]


@pytest.mark.parametrize("syntax", SYNTAXES)
@pytest.mark.parametrize("case", SECTION_CASES, ids=lambda c: c[0])
def test_section_checks(case: tuple, syntax: str) -> None:  # type: ignore[type-arg]
    _id, bad, code, good = case
    report = lint_text(section(syntax, **bad), f"t.{syntax}")
    assert not [d for d in report.diagnostics if d.code.startswith("E0")], report.diagnostics
    assert code in [d.code for d in report.diagnostics], report.diagnostics
    fixed = lint_text(section(syntax, **good), f"t.{syntax}")
    assert not [d for d in fixed.diagnostics if d.is_error], fixed.diagnostics


MACHINE_CASES = [
    ("submachine-unknown-param", dict(run="m(bak=1 mm)", mparams={"back": "15 mm"}), "E106",
     dict(run="m(back=1 mm)", mparams={"back": "15 mm"})),
    ("submachine-wrong-dim", dict(run="m(back=1 s)", mparams={"back": "15 mm"}), "E304",
     dict(run="m(back=1 cm)", mparams={"back": "15 mm"})),
    ("guard-wrong-dim", dict(states=[("a", "line_trace(edge=left)",
                                      [("distance >= 3 s", "finish")])]), "E304",
     dict(states=[("a", "line_trace(edge=left)", [("distance >= 3 cm", "finish")])])),
]


@pytest.mark.parametrize("syntax", SYNTAXES)
@pytest.mark.parametrize("case", MACHINE_CASES, ids=lambda c: c[0])
def test_machine_checks(case: tuple, syntax: str) -> None:  # type: ignore[type-arg]
    _id, bad, code, good = case
    base = dict(states=[("a", "drive(left=30 %, right=30 %, distance=back)", [("done", "finish")])])
    report = lint_text(machine(syntax, **{**base, **bad}), f"t.{syntax}")
    assert not [d for d in report.diagnostics if d.code.startswith("E0")], report.diagnostics
    assert code in [d.code for d in report.diagnostics], report.diagnostics
    fixed = lint_text(machine(syntax, **{**base, **good}), f"t.{syntax}")
    errors = [d for d in fixed.diagnostics if d.is_error and d.code != "E103"]
    assert not errors, fixed.diagnostics


@pytest.mark.parametrize("syntax", SYNTAXES)
def test_did_you_mean_carries_a_fix(syntax: str) -> None:
    report = lint_text(section(syntax, "line_trase(edge=left)"), f"t.{syntax}")
    (d,) = [d for d in report.diagnostics if d.code == "E101"]
    assert d.hint == "did you mean 'line_trace'?"
    assert d.fixes and d.fixes[0].replacement == "line_trace"
    line = report.source.splitlines()[d.fixes[0].span.line - 1]
    fix = d.fixes[0].span
    assert line[fix.column - 1:fix.end_column - 1] == "line_trase"


@pytest.mark.parametrize("syntax", SYNTAXES)
def test_unknown_state_fix_points_at_the_target(syntax: str) -> None:
    text = machine(syntax, [("a", "stop()", [("done", "fnish")])])
    (d,) = [d for d in lint_text(text, f"t.{syntax}").diagnostics if d.code == "E104"]
    assert d.fixes[0].replacement == "finish"
    span = d.fixes[0].span
    assert text.splitlines()[span.line - 1][span.column - 1:span.end_column - 1] == "fnish"


@pytest.mark.parametrize("syntax", SYNTAXES)
def test_machine_level_escape_bounds_a_wait(syntax: str) -> None:
    text = machine(syntax, [("a", "line_trace(edge=left)", [("t_junction or elapsed >= 5 s",
                                                             "finish")])])
    codes = [d.code for d in lint_text(text, f"t.{syntax}").diagnostics]
    assert "W211" not in codes


def test_all_problems_in_one_run() -> None:
    text = section("etr", "drive(steer=95 deg, left=30, sped=3 %)", "course_distance >= 3 s")
    codes = sorted({d.code for d in lint_text(text, "t.etr").diagnostics})
    assert codes == ["E106", "E301", "E303", "E304", "E305"]


@pytest.mark.parametrize("syntax", SYNTAXES)
def test_no_follow_on_findings_where_the_loader_failed(syntax: str) -> None:
    report = lint_text(section(syntax, "line_trace(edge=left)", "course_distance >= 3 mmm"),
                       f"t.{syntax}")
    assert [d.code for d in report.diagnostics] == ["E001"]


OUTSIDE = {
    "machine-as-entry": (
        "strategy demo\nplan { run m() }\nmachine m {\n  initial a\n"
        "  state a { entry n() do stop() on done -> f }\n  final f\n}\n"
        "machine n {\n  initial x\n  state x { do stop() on done -> y }\n  final y\n}\n",
        "strategy: demo\nplan:\n  - run: m()\nmachines:\n  m:\n    initial: a\n    states:\n"
        "      a: {entry: [n()], do: stop(), transitions: [{when: done, goto: f}]}\n"
        "      f: final\n  n:\n    initial: x\n    states:\n"
        "      x: {do: stop(), transitions: [{when: done, goto: y}]}\n      y: final\n",
        "E101"),
    "condition-as-param-default": (
        "strategy demo\nparam p = done\nplan {\n  section s { do wait(time=p) until done }\n}\n",
        "strategy: demo\nparams:\n  p: done\nplan:\n  - {section: s, do: wait(time=p), until: done}\n",
        "E302"),
    "machine-named-like-a-primitive": (
        "strategy demo\nplan { run stop() }\nmachine stop {\n  initial a\n"
        "  state a { do drive(left=1 %, right=1 %, distance=1 mm) on done -> f }\n  final f\n}\n",
        "strategy: demo\nplan:\n  - run: stop()\nmachines:\n  stop:\n    initial: a\n"
        "    states:\n      a: {do: 'drive(left=1 %, right=1 %, distance=1 mm)', "
        "transitions: [{when: done, goto: f}]}\n      f: final\n",
        "E107"),
    "reading-as-argument": (
        "strategy demo\nplan {\n  section s { do wait(time=elapsed) until done }\n}\n",
        "strategy: demo\nplan:\n  - {section: s, do: wait(time=elapsed), until: done}\n",
        "E302"),
}


@pytest.mark.parametrize("syntax", SYNTAXES)
@pytest.mark.parametrize("name", list(OUTSIDE))
def test_things_only_the_runtime_can_evaluate(name: str, syntax: str) -> None:
    etr, yaml, code = OUTSIDE[name]
    report = lint_text(etr if syntax == "etr" else yaml, f"t.{syntax}")
    assert not [d for d in report.diagnostics if d.code.startswith("E0")], report.diagnostics
    assert code in [d.code for d in report.diagnostics], report.diagnostics
