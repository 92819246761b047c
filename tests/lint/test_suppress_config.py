"""Inline suppressions, select/ignore/severity, and the pyproject configuration."""

from __future__ import annotations

from pathlib import Path

import pytest

from .cases import SYNTAXES, section
from etrobo_dsl.lint import LintConfig, lint_text, load_config
from etrobo_dsl.lint.config import matches, severity_for

pytest.importorskip("etrobo_dsl.lang")

BARE = "course_distance >= 1000"  # E303 missing-unit


def _codes(text: str, syntax: str, config: LintConfig | None = None) -> list[str]:
    return [d.code for d in lint_text(text, f"t.{syntax}", config=config).diagnostics]


def _with_comment(text: str, comment: str) -> str:
    line = next(l for l in text.splitlines() if "1000" in l)
    return text.replace(line, f"{line}  # {comment}")


@pytest.mark.parametrize("syntax", SYNTAXES)
def test_line_suppression_by_code_and_name(syntax: str) -> None:
    text = section(syntax, "line_trace(edge=left)", BARE)
    assert "E303" in _codes(text, syntax)
    assert _codes(_with_comment(text, "etrobo: ignore[E303]"), syntax) == []
    assert _codes(_with_comment(text, "etrobo: ignore[missing-unit]"), syntax) == []


@pytest.mark.parametrize("syntax", SYNTAXES)
def test_file_suppression(syntax: str) -> None:
    text = "# etrobo: ignore-file[E303]\n" + section(syntax, "line_trace(edge=left)", BARE)
    assert _codes(text, syntax) == []


@pytest.mark.parametrize("syntax", SYNTAXES)
def test_unused_and_unknown_suppressions_are_reported(syntax: str) -> None:
    text = section(syntax, "line_trace(edge=left)")
    out = lint_text(_with_comment(text, "etrobo: ignore[E303, X123]"), f"t.{syntax}")
    messages = {d.message for d in out.diagnostics if d.code == "W901"}
    assert messages == {"suppression of 'E303' suppresses nothing here",
                        "suppression of 'X123' matches no rule"}


@pytest.mark.parametrize("syntax", SYNTAXES)
def test_suppression_of_a_rule_not_selected_is_not_judged(syntax: str) -> None:
    text = _with_comment(section(syntax, "line_trace(edge=left)"), "etrobo: ignore[E303]")
    assert _codes(text, syntax, LintConfig(ignore=("E3",))) == []


@pytest.mark.parametrize("syntax", SYNTAXES)
def test_select_ignore_prefixes_and_severity(syntax: str) -> None:
    text = section(syntax, "drive(steer=95 deg, left=30 %, right=30 %)", BARE)
    assert sorted(_codes(text, syntax)) == ["E303", "E305"]
    assert _codes(text, syntax, LintConfig(select=("E30",), ignore=("out-of-range",))) == \
        ["E303"]
    report = lint_text(text, f"t.{syntax}", config=LintConfig(severity={"E3": "warning",
                                                                        "E305": "info"}))
    assert {d.code: d.severity.value for d in report.diagnostics} == \
        {"E303": "warning", "E305": "info"}
    assert not report.has_errors


def test_matching_rules() -> None:
    assert matches("E201", "initial-state", ["E2"]) and matches("E201", "x", ["ALL"])
    assert matches("W210", "unreachable-state", ["unreachable-state"])
    assert not matches("W210", "unreachable-state", ["E2"])
    assert severity_for("E305", "out-of-range", {"E3": "warning", "E305": "info"}) == "info"
    assert severity_for("E305", "out-of-range", {"out-of-range": "warning", "E": "info"}) == \
        "warning"


def test_load_config_from_nearest_pyproject(tmp_path: Path) -> None:
    (tmp_path / "pyproject.toml").write_text(
        '[tool.etrobo-dsl]\nselect = ["E"]\nignore = ["W110"]\n'
        'severity = { W211 = "error" }\nrequirements = "reqs.yaml"\n')
    sub = tmp_path / "strategies"
    sub.mkdir()
    cfg = load_config(sub)
    assert cfg.select == ("E",) and cfg.ignore == ("W110",)
    assert cfg.severity == {"W211": "error"}
    assert cfg.requirements == str(tmp_path / "reqs.yaml")
    assert cfg.path == str((tmp_path / "pyproject.toml").resolve())
    assert not cfg.problems
    merged = cfg.merged(select=["W2"], ignore=["W211"])
    assert merged.select == ("W2",) and merged.ignore == ("W110", "W211")


def test_pyproject_without_table_is_skipped(tmp_path: Path) -> None:
    (tmp_path / "pyproject.toml").write_text("[project]\nname = 'x'\n")
    assert load_config(tmp_path).path is None
