"""Every rule's documented examples: the failing one has the finding, the passing one is clean.

The examples are the ones `etrobo-dsl rule CODE` prints, so the documentation cannot
drift from the behaviour. Each rule with examples has them in both syntaxes.
"""

from __future__ import annotations

import pytest

from etrobo_dsl.lint import lint_text
from etrobo_dsl.lint.engine import all_rules

pytest.importorskip("etrobo_dsl.lang")

#: rules whose examples need files or options (tested in test_rules_context.py)
NO_FILE_EXAMPLES = {"E108", "E306", "E601", "W602", "E902"}

CASES = [(r.code, kind, syntax) for r in all_rules() if r.origin != "loader"
         and r.code not in NO_FILE_EXAMPLES for kind in ("fail", "pass")
         for syntax in ("etr", "yaml")]


def _rule(code: str):  # type: ignore[no-untyped-def]
    return next(r for r in all_rules() if r.code == code)


def test_every_rule_documents_both_syntaxes() -> None:
    for rule in all_rules():
        if rule.origin == "loader" or rule.code in NO_FILE_EXAMPLES:
            continue
        assert set(rule.examples()) == {("fail", "etr"), ("pass", "etr"), ("fail", "yaml"),
                                        ("pass", "yaml")}, rule.code


@pytest.mark.parametrize("code,kind,syntax", CASES, ids=lambda v: str(v))
def test_rule_example(code: str, kind: str, syntax: str) -> None:
    rule = _rule(code)
    if code == "E501":
        from etrobo_dsl.lint.context import shipped_course_names

        if "R" not in shipped_course_names():
            pytest.skip("course R is not shipped yet")
    text = rule.examples()[(kind, syntax)]
    report = lint_text(text, f"example.{syntax}")
    codes = [d.code for d in report.diagnostics]
    loader = [d for d in report.diagnostics if d.code.startswith("E0")]
    assert not loader, f"example does not load: {loader}"
    if kind == "fail":
        assert code in codes, f"{code} not reported; got {report.diagnostics}"
    else:
        errors = [d for d in report.diagnostics if d.is_error]
        assert code not in codes, report.diagnostics
        assert not errors, f"passing example has errors: {errors}"
