"""The `goal` mark on plan items, in both syntaxes, through writers and fmt."""

from __future__ import annotations

import textwrap

from etrobo_dsl import ir
from etrobo_dsl.lang import format_source, load_text, to_etr, to_yaml

ETR = """\
strategy g
target 45 s
param goal = 20 s
plan {
  section to_goal { do line_trace(edge=left) until course_distance >= 3900 mm budget goal goal req REQ02-03 }
  section after { do line_trace(edge=left) until course_distance >= 4000 mm }
  run m() as x budget 30 s
}
machine m {
  initial goal
  state goal { do stop() on done -> f }
  final f
}
"""

YAML = """\
strategy: g
target: 45 s
params:
  goal: 20 s
plan:
  - section: to_goal
    do: line_trace(edge=left)
    until: course_distance >= 3900 mm
    budget: goal
    goal: true
    req: [REQ02-03]
  - section: after
    do: line_trace(edge=left)
    until: course_distance >= 4000 mm
  - run: m
    as: x
    budget: 30 s
machines:
  m:
    initial: goal
    states:
      goal:
        do: stop()
        transitions: [{when: done, goto: f}]
      f: final
"""


def _goals(s: ir.Strategy) -> list[bool]:
    return [item.goal for item in s.plan]


def test_goal_in_both_syntaxes_gives_equal_ir() -> None:
    a, b = load_text(ETR, "g.etr"), load_text(YAML, "g.yaml")
    assert a.diagnostics == () and b.diagnostics == ()
    assert a.strategy == b.strategy
    assert _goals(a.strategy) == [True, False, False]  # type: ignore[union-attr]
    # `goal` is a keyword only where a plan item can end: elsewhere it is a name
    assert a.strategy.param("goal") is not None  # type: ignore[union-attr]
    assert a.strategy.plan[0].budget == ir.Name("goal")  # type: ignore[union-attr]
    assert a.strategy.machines[0].initial == "goal"  # type: ignore[union-attr]


def test_goal_on_a_run_item_and_default_false() -> None:
    text = ("strategy g\nplan {\n  run m() as x budget 20 s goal req R1\n  run m goal\n  run m\n}\n"
            "machine m { initial a state a { do stop() on done -> f } final f }\n")
    r = load_text(text, "g.etr")
    assert r.diagnostics == ()
    assert _goals(r.strategy) == [True, True, False]  # type: ignore[arg-type]
    assert r.strategy.plan[0].reqs == ("R1",)  # type: ignore[union-attr]
    assert ir.RunMachine(ir.Call("m")).goal is False
    assert ir.Section("s", ir.ActionRef(ir.Call("stop")), None).goal is False


def test_writers_keep_goal_and_round_trip() -> None:
    s = load_text(ETR, "g.etr").strategy
    assert s is not None
    text, yml = to_etr(s), to_yaml(s)
    assert "    goal\n" in text and "goal: true" in yml
    assert load_text(text, "w.etr").strategy == s
    assert load_text(yml, "w.yaml").strategy == s
    run = load_text("strategy g\nplan { run m as x budget 20 s goal }\n", "r.etr").strategy
    assert run is not None and "run m as x budget 20 s goal" in to_etr(run)
    assert "    goal: true" in to_yaml(run)


def test_fmt_keeps_goal_and_its_comment() -> None:
    src = ("strategy g\nplan {\n  section a {\n    do stop()\n    goal  # the goal gate\n  }\n}\n")
    out = format_source(src, "g.etr")
    assert "    goal  # the goal gate\n" in out
    assert format_source(out, "g.etr") == out


def test_second_goal_in_one_section_is_reported() -> None:
    r = load_text("strategy g\nplan { section a { do stop() goal goal } }\n", "g.etr")
    assert [d.code for d in r.diagnostics] == ["E011"]
    assert "second 'goal'" in r.diagnostics[0].message


def test_yaml_goal_must_be_a_boolean() -> None:
    r = load_text(textwrap.dedent("""\
        strategy: g
        plan:
          - section: a
            do: stop()
            goal: yes please
        """), "g.yaml")
    (d,) = r.diagnostics
    assert d.code == "E006" and "'goal' of section 'a' must be true or false" in d.message
    assert (d.span.line, d.span.column) == (5, 11)  # type: ignore[union-attr]
    off = load_text("strategy: g\nplan:\n  - {run: m, goal: false}\n", "g.yaml")
    assert off.diagnostics == () and _goals(off.strategy) == [False]  # type: ignore[arg-type]


def test_lark_gives_the_same_goal_ir_and_spans() -> None:
    from etrobo_dsl.lang import parser

    ours = load_text(ETR, "g.etr").strategy
    parser._get_tables().builder.reset("g.etr")
    reference = parser.lark_parser().parse(ETR, start="start")
    assert reference == ours
    assert [i.span for i in reference.plan] == [i.span for i in ours.plan]  # type: ignore[union-attr]
