"""The YAML syntax: the same IR as the text syntax, and every E0xx finding it makes."""

from __future__ import annotations

import textwrap

import pytest

from etrobo_dsl import ir
from etrobo_dsl.lang import LoadResult, load_text


def y(text: str) -> LoadResult:
    return load_text(textwrap.dedent(text), "t.yaml")


def codes(r: LoadResult) -> list[str]:
    return [d.code for d in r.diagnostics]


GOOD = """\
strategy: t
machines:
  m:
    initial: a
    states:
      a:
        do: line_trace(edge=left)
        transitions:
          - when: sonar < 30 cm
            goto: b
      b: final
"""

FINDINGS = [
    # code, failing YAML, passing YAML, a word of the message
    ("E002", "strategy: t\nplan: [\n", "strategy: t\nplan: []\n", "YAML syntax error"),
    ("E002", "strategy: t\n---\nstrategy: u\n", "strategy: t\n", "one YAML document"),
    ("E002", "strategy: t\nrobot: *nope\n", "strategy: t\nrobot: &r nxtrike\ncourse: *r\n", "alias"),
    ("E003", "strategy: t\nrobot: a\nrobot: b\n", "strategy: t\nrobot: a\n", "twice"),
    ("E003", GOOD.replace("      b: final", "      b: final\n      b: final"), GOOD, "twice"),
    ("E004", GOOD.replace("when:", "on:"), GOOD, "boolean"),
    ("E004", "strategy: t\nyes: 1\n", "strategy: t\n", "boolean"),
    ("E005", "strategy: t\nrobto: nxtrike\n", "strategy: t\nrobot: nxtrike\n", "no key 'robto'"),
    ("E005", GOOD.replace("goto:", "go_to:"), GOOD, "no key 'go_to'"),
    ("E006", "strategy: t\nplan: {a: 1}\n", "strategy: t\nplan: []\n", "must be a list"),
    ("E006", "strategy: t\nmachines: [a]\n", "strategy: t\nmachines: {}\n", "must be a mapping"),
    ("E006", "strategy: figure-l\n", "strategy: figure_l\n", "must be a name"),
    ("E006", "strategy: t\n1: x\n", "strategy: t\n", "must be a word"),
    ("E006", "strategy: t\ntarget:\n", "strategy: t\ntarget: 45 s\n", "found nothing"),
    ("E006", "strategy: t\nprofiles: {p: kp}\n", "strategy: t\nprofiles: {p: 'pid(kp=1)'}\n", "must be a call"),
    ("E006", GOOD.replace("b: final", "b: finale"), GOOD, "or 'final'"),
    ("E006", "strategy: t\nreq: [REQ 1]\n", "strategy: t\nreq: [REQ-1]\n", "requirement id"),
    ("E007", "strategy: !!python/object:os.system t\n", "strategy: !!str t\n", "tag"),
    ("E007", "strategy: t\nrobot: !custom x\n", "strategy: t\nrobot: x\n", "tag"),
    ("E009", "robot: nxtrike\n", "strategy: t\nrobot: nxtrike\n", "needs 'strategy:'"),
    ("E009", GOOD.replace("            goto: b\n", ""), GOOD, "needs 'goto:'"),
    ("E009", "strategy: t\nplan:\n  - do: stop()\n", "strategy: t\nplan:\n  - section: s\n    do: stop()\n",
     "section"),
    ("E009", "strategy: t\ncalibration: {black: sample}\n",
     "strategy: t\ncalibration: {black: sample, white: sample, threshold: 50 %}\n", "needs 'white:'"),
    ("E009", "", "strategy: t\n", "empty"),
    ("E001", GOOD.replace("sonar < 30 cm", "sonar < 30 xm"), GOOD, "not a unit"),
    ("E001", GOOD.replace("line_trace(edge=left)", "line_trace(edge=left"), GOOD, "expected"),
]


@pytest.mark.parametrize("code, bad, good, word", FINDINGS, ids=[f"{f[0]}-{i}" for i, f in enumerate(FINDINGS)])
def test_finding_fails_and_passes(code: str, bad: str, good: str, word: str) -> None:
    failing = load_text(bad, "t.yaml")
    assert code in codes(failing), failing.diagnostics
    d = next(d for d in failing.diagnostics if d.code == code)
    assert word in d.message, d.message
    assert d.span is not None and 1 <= d.span.line <= max(bad.count("\n") + 1, 1)
    passing = load_text(good, "t.yaml")
    assert passing.diagnostics == () and passing.strategy is not None


def test_boolean_key_hint_suggests_when() -> None:
    d = next(d for d in y(GOOD.replace("when:", "on:")).diagnostics if d.code == "E004")
    assert "when:" in (d.hint or "") and "quote" in (d.hint or "")
    assert (d.span.line, d.span.column) == (9, 13)


def test_unknown_key_suggests_the_close_one_with_a_fix() -> None:
    d = y("strategy: t\nrobto: nxtrike\n").diagnostics[0]
    assert d.hint == "did you mean 'robot'?"
    assert d.fixes[0].replacement == "robot" and (d.fixes[0].span.line, d.fixes[0].span.column) == (2, 1)


def test_expression_findings_point_inside_the_scalar() -> None:
    text = GOOD.replace("sonar < 30 cm", "sonar < 30 xm")
    d = next(d for d in y(text).diagnostics if d.code == "E001")
    line = text.split("\n")[d.span.line - 1]
    assert line[d.span.column - 1:d.span.end_column - 1] == "xm"
    assert d.message == "in 'when' of transition 1 of state 'a': 'xm' is not a unit"


@pytest.mark.parametrize("scalar", ["sonar < 30 cm", "'sonar < 30 cm'", '"sonar < 30 cm"'])
def test_spans_of_expressions_in_plain_and_quoted_scalars(scalar: str) -> None:
    text = GOOD.replace("sonar < 30 cm", scalar)
    t = y(text).strategy.machine("m").state("a").transitions[0]
    line = text.split("\n")[t.event.span.line - 1]
    assert line[t.event.span.column - 1:t.event.span.end_column - 1] == "sonar < 30 cm"
    assert line[t.event.right.span.column - 1:t.event.right.span.end_column - 1] == "30 cm"


def test_node_spans(full_yaml) -> None:  # type: ignore[no-untyped-def]
    s = full_yaml.strategy
    lines = full_yaml.source.split("\n")
    state = s.machine("figure_l").state("approach")
    assert lines[state.span.line - 1].strip() == "approach:"
    assert lines[state.transitions[1].span.line - 1].strip() == "- when: t_junction"
    guard = state.transitions[1].guard.span
    assert lines[guard.line - 1][guard.column - 1:guard.end_column - 1] == "distance > 100 mm"
    assert lines[s.param("speed").span.line - 1].strip() == "speed: 50 %"
    initial = s.machine("figure_l").initial_span
    assert lines[initial.line - 1][initial.column - 1:initial.end_column - 1] == "approach"


def test_plain_numbers_are_bare_numbers() -> None:
    s = y("strategy: t\nparams: {k: 3, g: 0.8, n: -2, h: 1e3}\ncalibration: {black: 591, white: 0x10, threshold: 50 %}\n").strategy
    assert [p.default for p in s.params] == [ir.Number(3), ir.Number(0.8), ir.Number(-2), ir.Number(1000)]
    assert s.calibration.white == ir.Number(16)


def test_yaml_booleans_as_values_are_the_enum_words() -> None:
    s = y("strategy: t\nparams: {a: true, b: no}\n").strategy
    assert [p.default for p in s.params] == [ir.Name("true"), ir.Name("false")]


def test_python_object_tags_are_never_constructed(tmp_path) -> None:  # type: ignore[no-untyped-def]
    marker = tmp_path / "pwned"
    text = f"strategy: t\nrobot: !!python/object/apply:os.system ['touch {marker}']\n"
    r = load_text(text, "t.yaml")
    assert "E007" in codes(r) and not marker.exists()


def test_all_findings_at_once() -> None:
    r = y("""\
        strategy: t
        robto: x
        machines:
          m:
            states:
              a:
                transitions:
                  - on: done
                    goto: b
                  - when: done
                    goto: c
                    goto: d
        """)
    assert sorted(codes(r)) == ["E003", "E004", "E005"]
    assert r.strategy is not None  # the rest is still built for the later checks
    # `on:` is reported, then read as the `when:` it surely meant (no echo findings)
    assert [t.target for t in r.strategy.machine("m").state("a").transitions] == ["b", "c"]
