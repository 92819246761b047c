"""Output formats: one record feeds text, json, github and sarif."""

from __future__ import annotations

import json

import pytest

from .cases import section
from etrobo_dsl.diagnostics import Diagnostic, Fix, Severity
from etrobo_dsl.ir import Span
from etrobo_dsl.lint import LintReport, format_diagnostics, lint_text

SOURCE = "strategy demo\nplan {\n  section go { do line_trase(edge=left) }\n}\n"
D = Diagnostic("E101", "unknown-primitive", Severity.ERROR, "unknown action 'line_trase'",
               Span("s.etr", 3, 19, 3, 29), "did you mean 'line_trace'?",
               (Fix(Span("s.etr", 3, 19, 3, 29), "line_trace"),))
W = Diagnostic("W210", "unreachable-state", Severity.WARNING, "state 'b' is unreachable, 100%",
               Span("s.etr", 2, 1, 2, 7), None)
REPORTS = [LintReport("s.etr", SOURCE, (W, D))]


def test_text_has_location_snippet_caret_hint_and_summary() -> None:
    out = format_diagnostics(REPORTS, "text")
    lines = out.splitlines()
    assert lines[3] == "s.etr:3:19: E101 [unknown-primitive] unknown action 'line_trase'"
    assert lines[4] == "    section go { do line_trase(edge=left) }"
    assert lines[5] == "  " + " " * 18 + "^" + "~" * 9
    assert lines[6] == "  hint: did you mean 'line_trace'?"
    assert lines[-2] == "Found 1 error, 1 warning in 1 of 1 file."
    assert lines[-1] == "1 of them is fixable with `etrobo-dsl lint --fix` (`--diff` shows the edits)."


def test_text_clean_summary() -> None:
    assert format_diagnostics([LintReport("a.etr", "", ())], "text") == \
        "All clean: 1 file checked.\n"


def test_text_color_uses_ansi_only_when_asked() -> None:
    assert "\x1b[" not in format_diagnostics(REPORTS, "text")
    assert "\x1b[" in format_diagnostics(REPORTS, "text", color=True)


def test_json_fields_are_one_based() -> None:
    data = json.loads(format_diagnostics(REPORTS, "json"))
    assert [d["code"] for d in data] == ["W210", "E101"]
    e = data[1]
    assert {k: e[k] for k in ("path", "line", "column", "end_line", "end_column", "severity",
                              "name", "hint")} == {
        "path": "s.etr", "line": 3, "column": 19, "end_line": 3, "end_column": 29,
        "severity": "error", "name": "unknown-primitive", "hint": "did you mean 'line_trace'?"}
    assert e["fixes"] == [{"line": 3, "column": 19, "end_line": 3, "end_column": 29,
                           "replacement": "line_trace"}]


def test_github_workflow_commands_escape() -> None:
    out = format_diagnostics(REPORTS, "github").splitlines()
    assert out[0].startswith("::warning file=s.etr,line=2,col=1,endLine=2,endColumn=7,"
                             "title=W210 unreachable-state::")
    assert out[0].endswith("100%25")
    assert out[1].startswith("::error ") and "%0Ahint: did you mean" in out[1]


def test_sarif_is_2_1_0_with_rule_metadata() -> None:
    data = json.loads(format_diagnostics(REPORTS, "sarif"))
    assert data["version"] == "2.1.0"
    run = data["runs"][0]
    rules = run["tool"]["driver"]["rules"]
    ids = [r["id"] for r in rules]
    assert len(ids) == len(set(ids)) and "E101" in ids and "W901" in ids
    result = run["results"][1]
    assert rules[result["ruleIndex"]]["id"] == "E101"
    assert result["level"] == "error"
    region = result["locations"][0]["physicalLocation"]["region"]
    assert region == {"startLine": 3, "startColumn": 19, "endLine": 3, "endColumn": 29}
    assert run["results"][0]["level"] == "warning"
    assert result["fixes"][0]["artifactChanges"][0]["replacements"][0]["insertedContent"] == \
        {"text": "line_trace"}
    e101 = rules[result["ruleIndex"]]
    assert "Failing example (etr)" in e101["help"]["text"]


def test_sarif_validates_against_a_sarif_subset_schema() -> None:
    jsonschema = pytest.importorskip("jsonschema")
    schema = {"type": "object", "required": ["version", "runs"], "properties": {
        "version": {"const": "2.1.0"},
        "runs": {"type": "array", "items": {"type": "object", "required": ["tool", "results"],
                 "properties": {
                     "tool": {"type": "object", "required": ["driver"], "properties": {
                         "driver": {"type": "object", "required": ["name"], "properties": {
                             "rules": {"type": "array", "items": {
                                 "type": "object", "required": ["id"]}}}}}},
                     "results": {"type": "array", "items": {
                         "type": "object", "required": ["message"], "properties": {
                             "level": {"enum": ["none", "note", "warning", "error"]},
                             "message": {"type": "object", "required": ["text"]}}}}}}}}}
    jsonschema.validate(json.loads(format_diagnostics(REPORTS, "sarif")), schema)


def test_unknown_format_is_an_error() -> None:
    with pytest.raises(ValueError):
        format_diagnostics(REPORTS, "xml")


def test_real_report_renders_caret_under_span() -> None:
    pytest.importorskip("etrobo_dsl.lang")
    report = lint_text(section("etr", "line_trace(edge=left)", "course_distance >= 3 s"), "t.etr")
    out = format_diagnostics([report], "text").splitlines()
    head = next(i for i, l in enumerate(out) if "E304" in l)
    src, caret = out[head + 1], out[head + 2]
    start = caret.index("^")
    assert src[start:start + len(caret.strip())] == "course_distance >= 3 s"
