"""SARIF 2.1.0 output, with each rule's metadata taken from its documentation."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Sequence

from etrobo_dsl import __version__
from etrobo_dsl.lint.engine import all_rules
from etrobo_dsl.lint.ruledoc import rule_markdown

if TYPE_CHECKING:
    from etrobo_dsl.lint import LintReport
    from etrobo_dsl.lint.registry import Rule

SCHEMA = "https://json.schemastore.org/sarif-2.1.0.json"
LEVEL = {"error": "error", "warning": "warning", "info": "note"}


def to_sarif(reports: Sequence[LintReport]) -> dict[str, Any]:
    rules = list(all_rules())
    index = {r.code: i for i, r in enumerate(rules)}
    results: list[dict[str, Any]] = []
    for report in reports:
        for d in report.diagnostics:
            s = d.span
            region = {"startLine": s.line, "startColumn": s.column, "endLine": s.end_line,
                      "endColumn": s.end_column} if s is not None else {"startLine": 1}
            result: dict[str, Any] = {
                "ruleId": d.code,
                "level": LEVEL[d.severity.value],
                "message": {"text": d.message + (f" (hint: {d.hint})" if d.hint else "")},
                "locations": [{"physicalLocation": {
                    "artifactLocation": {"uri": _uri(s.file if s and s.file else report.path)},
                    "region": region}}],
            }
            if d.code in index:
                result["ruleIndex"] = index[d.code]
            if d.fixes:
                result["fixes"] = [{
                    "description": {"text": f"replace with '{f.replacement}'"},
                    "artifactChanges": [{
                        "artifactLocation": {"uri": _uri(f.span.file or report.path)},
                        "replacements": [{"deletedRegion": {
                            "startLine": f.span.line, "startColumn": f.span.column,
                            "endLine": f.span.end_line, "endColumn": f.span.end_column},
                            "insertedContent": {"text": f.replacement}}]}]}
                    for f in d.fixes]
            results.append(result)
    return {
        "$schema": SCHEMA,
        "version": "2.1.0",
        "runs": [{
            "tool": {"driver": {
                "name": "etrobo-dsl",
                "version": __version__,
                "rules": [_rule(r) for r in rules],
            }},
            "results": results,
        }],
    }


def _rule(rule: Rule) -> dict[str, Any]:
    return {
        "id": rule.code,
        "name": rule.name,
        "shortDescription": {"text": rule.summary},
        "fullDescription": {"text": rule.doc.split("\n\n")[0].replace("\n", " ")},
        "help": {"text": rule.doc, "markdown": rule_markdown(rule)},
        "defaultConfiguration": {"level": LEVEL[rule.severity.value]},
    }


def _uri(path: str) -> str:
    return path.replace("\\", "/")

