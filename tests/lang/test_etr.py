"""The text syntax: statements, spans, the E0xx findings the parser makes."""

from __future__ import annotations

import pytest

from etrobo_dsl import ir
from etrobo_dsl.lang import load_text
from etrobo_dsl.lang.parser import lark_parser

from .conftest import DATA, codes, etr


def test_full_fixture_loads_clean(full_etr) -> None:  # type: ignore[no-untyped-def]
    assert full_etr.diagnostics == ()
    s = full_etr.strategy
    assert (s.name, s.robot, s.course, s.reqs) == ("full_demo", "nxtrike", "R", ("REQ02", "REQ05-1"))
    assert s.target == ir.Number(45, "s")
    back_up = s.param("back_up")
    assert back_up == ir.Param("back_up", ir.Number(15, "mm"), ir.Number(0, "mm"), ir.Number(40, "mm"),
                               "REQ01-11: 15 mm best of 0/15/30", ("REQ01-11",))
    assert s.calibration.black == ir.Number(591)
    assert s.profile("curve").controller.args[0] == ir.Arg(None, ir.Number(0.6))
    read = s.plan[1]
    assert isinstance(read, ir.Section) and read.do.bind == "layout" and read.budget is None
    assert s.plan[4] == ir.RunMachine(ir.Call("route_run"), None, None, ())
    m = s.machine("figure_l")
    assert [p.name for p in m.params] == ["back", "swing"]
    assert len(m.transitions) == 2 and m.transitions[1].effects[1].call.func == "beep"
    approach = m.state("approach")
    assert [a.call.func for a in approach.entry] == ["stop", "reanchor"]
    assert approach.timeout == ir.Timeout(ir.Number(8, "s"), "escape")
    assert approach.reqs == ("REQ01-09",)
    assert approach.transitions[1].reqs == ("REQ01-10",)
    assert m.state("finish") == ir.State("finish", final=True, reqs=("REQ01-12",))
    assert m.state("idle") == ir.State("idle")


def test_our_driver_gives_what_lark_gives(full_etr) -> None:  # type: ignore[no-untyped-def]
    """The fast driver runs lark's own tables: its IR (and spans) equal lark's parse."""
    text = (DATA / "full.etr").read_text(encoding="utf-8")
    from etrobo_dsl.lang import parser

    parser._get_tables().builder.reset(full_etr.path)
    reference = lark_parser().parse(text, start="start")
    assert reference == full_etr.strategy
    ours = full_etr.strategy.machine("figure_l").state("approach").transitions[3]
    theirs = reference.machine("figure_l").state("approach").transitions[3]
    assert ours.span == theirs.span and ours.event.span == theirs.event.span


SPANS = [
    # (what, how to find the node, line, column, the source text the span covers)
    ("param", lambda s: s.param("back_up"), 8, 1,
     'param back_up = 15mm range 0 mm .. 40 mm "REQ01-11: 15 mm best of 0/15/30" req REQ01-11'),
    ("param default 15mm", lambda s: s.param("back_up").default, 8, 17, "15mm"),
    ("profile", lambda s: s.profile("curve"), 23, 1, "profile curve = pid(0.6, 0.0, 0.1)"),
    ("section until", lambda s: s.plan[0].until, 28, 11, "course_distance >= 3.9 m or elapsed > 20 s"),
    ("run", lambda s: s.plan[3], 39, 3, "run figure_l(back=back_up, 2) as figure_l budget 30 s req REQ02-04"),
    ("machine initial", lambda s: s.machine("figure_l").initial_span, 46, 11, "approach"),
    ("transition guard", lambda s: s.machine("figure_l").state("approach").transitions[1].guard, 55, 22,
     "distance > 100 mm"),
    ("one-line state", lambda s: s.machine("figure_l").state("climb"), 62, 3,
     "state climb { do climb_step() on done -> back }"),
    ("final", lambda s: s.machine("figure_l").state("finish"), 80, 3, "final finish req REQ01-12"),
    ("effect", lambda s: s.machine("figure_l").transitions[1].effects[1], 48, 58,
     "beep(freq=440, duration=100 ms)"),
]


@pytest.mark.parametrize("what, find, line, col, text", SPANS, ids=[s[0] for s in SPANS])
def test_spans_point_at_the_source(full_etr, what, find, line, col, text) -> None:  # type: ignore[no-untyped-def]
    node = find(full_etr.strategy)
    span = node if isinstance(node, ir.Span) else node.span
    assert (span.line, span.column) == (line, col)
    assert span.end_line == span.line
    source_line = full_etr.source.split("\n")[line - 1]
    assert source_line[span.column - 1:span.end_column - 1] == text
    assert span.file.endswith("full.etr")


@pytest.mark.parametrize("find, first, last", [
    (lambda s: s.calibration, "calibration {", 20),
    (lambda s: s.plan[0], "section first_straight {", 31),
    (lambda s: s.machine("figure_l"), "machine figure_l(", 82),
    (lambda s: s.machine("figure_l").state("approach"), "state approach {", 61),
])
def test_block_spans_run_to_the_closing_brace(full_etr, find, first, last) -> None:  # type: ignore[no-untyped-def]
    span = find(full_etr.strategy).span
    lines = full_etr.source.split("\n")
    assert lines[span.line - 1][span.column - 1:].startswith(first)
    assert span.end_line == last and lines[last - 1][span.end_column - 2] == "}"


def test_span_text_matches_the_node() -> None:
    text = "strategy t\nmachine m {\n  state a {\n    on distance > 100 mm -> a\n  }\n}\n"
    t = load_text(text, "t.etr").strategy.machine("m").state("a").transitions[0]
    line = text.split("\n")[t.span.line - 1]
    assert line[t.span.column - 1:t.span.end_column - 1] == "on distance > 100 mm -> a"
    ev = t.event.span
    assert line[ev.column - 1:ev.end_column - 1] == "distance > 100 mm"


def test_keywords_are_names_where_a_name_is_expected() -> None:
    r = etr("machine state {\n initial on\n state on { do drive(exit=1) on done -> final }\n final final\n}\n")
    assert r.diagnostics == ()
    m = r.strategy.machine("state")
    assert m.initial == "on" and m.states[0].transitions[0].target == "final"
    assert m.states[0].do.call.args[0].name == "exit"


def test_req_after_a_statement_belongs_to_it() -> None:
    r = etr("param a = 1\nreq R1, R2\nparam b = 2 req R3\nreq R4\n", header="strategy t\nreq R0\n")
    assert r.strategy.reqs == ("R0", "R4")
    assert r.strategy.param("a").reqs == ("R1", "R2")
    assert r.strategy.param("b").reqs == ("R3",)


# --------------------------------------------------------------------------- findings
FINDINGS = [
    # code, failing text, passing text, a word of the message
    ("E001", "machine m { state a { on done b } }", "machine m { state a { on done -> b } }", "expected"),
    ("E001", "param x = 3 'doc'", 'param x = 3 "doc"', "unexpected character"),
    ("E005", "calibration { black = sample white = sample threshold = 50 % blak = 3 }",
     "calibration { black = sample white = sample threshold = 50 % }", "no setting 'blak'"),
    ("E009", "calibration { black = sample white = sample }",
     "calibration { black = sample white = sample threshold = 40 % }", "threshold"),
    ("E009", "plan { section s { until done } }", "plan { section s { do stop() until done } }", "no 'do'"),
    ("E011", "machine m { state a { do x() do y() } }", "machine m { state a { do x() } }", "second 'do'"),
    ("E011", "machine m { initial a initial b final a }", "machine m { initial a final a }", "second 'initial'"),
    ("E011", "robot a\nrobot b", "robot a", "second 'robot'"),
    ("E011", "plan { section s { do x() budget 2 s budget 3 s } }", "plan { section s { do x() budget 2 s } }",
     "second 'budget'"),
    ("E011", "calibration { black = 1 white = 2 threshold = 50 % black = 3 }",
     "calibration { black = 1 white = 2 threshold = 50 % }", "twice"),
    ("E008", "target " + "(" * 150 + "1" + ")" * 150, "target " + "(" * 20 + "1" + ")" * 20, "levels deep"),
    ("E008", "target " + "not " * 300 + "x", "target not not x", "levels deep"),
    ("E008", "target " + " + ".join(["1"] * 300), "target 1 + 2 + 3", "levels deep"),
]


@pytest.mark.parametrize("code, bad, good, word", FINDINGS, ids=[f"{f[0]}-{i}" for i, f in enumerate(FINDINGS)])
def test_finding_fails_and_passes(code: str, bad: str, good: str, word: str) -> None:
    failing = etr(bad)
    assert code in codes(failing), failing.diagnostics
    d = next(d for d in failing.diagnostics if d.code == code)
    assert word in d.message
    assert d.span is not None and 1 <= d.span.line <= bad.count("\n") + 2
    assert etr(good).diagnostics == ()


def test_two_syntax_errors_are_both_reported() -> None:
    r = etr("machine m {\n  state a { do x(a b) }\n  state b { on done c }\n}\n")
    errors = [d for d in r.diagnostics if d.code == "E001"]
    assert [d.span.line for d in errors] == [3, 4]
    assert r.strategy is None


def test_a_skipped_block_does_not_close_its_parent() -> None:
    r = etr("machine m {\n  stat b { do x() }\n  state c {}\n}\n")
    assert [(d.code, d.span.line) for d in r.diagnostics] == [("E001", 3)]


def test_first_error_is_exact() -> None:
    d = etr("machine m {\n  state a {\n    on done -> \n  }\n}\n").diagnostics[0]
    assert (d.span.line, d.span.column) == (5, 3)
    assert d.message == "expected a name, found '}'"
    assert d.hint == "name the state to go to after '->'"


def test_unclosed_block_names_the_block() -> None:
    d = etr("machine m {\n  state a {\n    do x()\n").diagnostics[0]
    assert "found the end of the text" in d.message
    assert d.hint == "the state 'a' opened on line 3 is never closed: add '}'"


def test_statement_outside_its_block_says_where_it_belongs() -> None:
    d = etr("state a {}\n").diagnostics[0]
    assert d.hint == "'state' belongs inside a 'machine NAME { ... }' block"


def test_yaml_habits_get_a_hint() -> None:
    d = etr("robot: nxtrike\n").diagnostics[0]
    assert "':'" in (d.hint or "") and d.span.column == 6


def test_missing_strategy_line() -> None:
    d = load_text("robot nxtrike\n", "t.etr").diagnostics[0]
    assert d.code == "E001" and "expected 'strategy'" in d.message


HINTS = [
    ("machine m {\n  state a { do line_trace(edge=left }\n}\n", "the '(' on line 3, column 26 is never closed"),
    ("machine m {\n  state a { do x()\n  state b {}\n}\n", "the state 'a' opened on line 3 is still open"),
    ("machine m {\n}\n}\n", "this '}' closes no block"),
    ("machine m {\n  stat a {}\n}\n", "did you mean 'state'?"),
    ("machin m {}\n", "did you mean 'machine'?"),
    ("param x =\nparam y = 3\n", "'param' on line 3 was read as a name"),
    ("param x = 3 mm range 1 mm . 5 mm\n", "two dots"),
    ("param x = 3 µm\n", "ASCII"),
    ("target f(1,", "the '(' on line 2, column 9 is never closed"),
    ('param x = 1 "abc\n', 'a string must end with " on the same line'),
    ("machine m { state a { on distance = 3 mm -> a } }", "compare with '=='"),
    ("machine m { state a { on done b } }", "put '->' before the target state"),
    ("param x = 3 [1]", "comma-separated"),
]


@pytest.mark.parametrize("body, hint", HINTS, ids=[h[1][:30] for h in HINTS])
def test_common_mistakes_get_a_helpful_hint(body: str, hint: str) -> None:
    d = etr(body).diagnostics[0]
    assert d.code == "E001" and hint in (d.hint or ""), d
