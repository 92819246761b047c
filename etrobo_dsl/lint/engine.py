"""Runs the rules over one or more strategies and applies configuration and suppressions."""

from __future__ import annotations

import dataclasses
from functools import lru_cache
from typing import Iterable, Mapping, Sequence

from etrobo_dsl.diagnostics import Diagnostic, Severity
from etrobo_dsl.ir import Expr, Span, Strategy
from etrobo_dsl.lint.config import LintConfig, matches, pattern_is_known, severity_for
from etrobo_dsl.lint.context import LintContext
from etrobo_dsl.lint.registry import Rule, rule_from_module, syntax_rules
from etrobo_dsl.lint.suppress import apply_suppressions, find_suppressions
from etrobo_dsl.lint.util import suggestion_budget
from etrobo_dsl.requirements import Requirements


@lru_cache(maxsize=1)
def all_rules() -> tuple[Rule, ...]:
    """Every rule: the loader's E0xx codes, then the rule modules, in code order."""
    from etrobo_dsl.lint.rules import RULE_MODULES

    rules = syntax_rules() + [rule_from_module(m) for m in RULE_MODULES]
    return tuple(sorted(rules, key=lambda r: (r.code[1:], r.code)))


def get_rule(code_or_name: str) -> Rule | None:
    key = code_or_name.strip()
    for rule in all_rules():
        if rule.code.upper() == key.upper() or rule.name == key:
            return rule
    return None


def _rule(code: str) -> Rule:
    found = get_rule(code)
    if found is None:  # the meta rules are in RULE_MODULES; this is a packaging bug
        raise RuntimeError(f"lint rule {code} is not registered")
    return found


def _enabled(rule_code: str, rule_name: str, config: LintConfig) -> bool:
    if config.select and not matches(rule_code, rule_name, config.select):
        return False
    return not matches(rule_code, rule_name, config.ignore)


def config_findings(config: LintConfig) -> list[Diagnostic]:
    """E902 for unreadable settings and for patterns that match no rule."""
    rule = _rule("E902")
    known = [(r.code, r.name) for r in all_rules()]
    messages = list(config.problems)
    for key in ("select", "ignore"):
        for pat in getattr(config, key):
            if not pattern_is_known(pat, known):
                messages.append(f"'{pat}' in {key} matches no rule code or name")
    for pat in config.severity:
        if not pattern_is_known(pat, known):
            messages.append(f"'{pat}' in severity matches no rule code or name")
    where = Span(config.path, 1, 1, 1, 1) if config.path else None
    return [Diagnostic(rule.code, rule.name, rule.severity, m, where,
                       "see `etrobo-dsl rule --list`") for m in messages]


def finish(diags: Iterable[Diagnostic], config: LintConfig, source: str, *,
           rules_ran: bool = True) -> list[Diagnostic]:
    """Filter by select/ignore, apply severities and suppressions, sort, de-duplicate.

    ``rules_ran=False`` (the file did not load) leaves suppressions of rule codes
    unjudged: a rule that did not run cannot show that its suppression is unused."""
    kept = [d for d in diags if _enabled(d.code, d.name, config)]
    kept, unused = apply_suppressions(kept, find_suppressions(source) if source else [])
    meta = _rule("W901")
    if _enabled(meta.code, meta.name, config):
        known = [(r.code, r.name) for r in all_rules()]
        for sup, code in unused:
            rule = get_rule(code)
            if rule is not None and not _enabled(rule.code, rule.name, config):
                continue  # not checked in this run, so it cannot be judged unused
            if not rules_ran and not code.upper().startswith("E0"):
                continue  # the file did not load: only the loader's own codes were checked
            what = "matches no rule" if not pattern_is_known(code, known) or rule is None \
                else "suppresses nothing here"
            path = next((d.span.file for d in kept if d.span is not None), "")
            kept.append(Diagnostic(meta.code, meta.name, meta.severity,
                                   f"suppression of '{code}' {what}",
                                   Span(path, sup.line, sup.column, sup.line, sup.end_column),
                                   "remove it"))
    out: list[Diagnostic] = []
    seen: set[tuple[object, ...]] = set()
    for d in kept:
        level = severity_for(d.code, d.name, config.severity)
        if level is not None and level != d.severity.value:
            d = dataclasses.replace(d, severity=Severity(level))
        key = (d.code, d.message, d.span)
        if key not in seen:
            seen.add(key)
            out.append(d)
    out.sort(key=_order)
    return out


def _order(d: Diagnostic) -> tuple[object, ...]:
    s = d.span
    return (s.file, s.line, s.column, d.code) if s else ("", 0, 0, d.code)


def run_rules(ctx: LintContext, config: LintConfig) -> list[Diagnostic]:
    """Raw findings of every enabled per-file rule (no suppression yet)."""
    out: list[Diagnostic] = []
    with suggestion_budget():  # keeps many wrong names in a big file linear
        for rule in all_rules():
            if rule.check is not None and _enabled(rule.code, rule.name, config):
                out.extend(rule.check(ctx))
    return out


def run_project_rules(contexts: Sequence[LintContext], config: LintConfig) -> list[Diagnostic]:
    out: list[Diagnostic] = []
    for rule in all_rules():
        if rule.check_project is not None and _enabled(rule.code, rule.name, config):
            out.extend(rule.check_project(contexts))
    return out


def make_context(strategy: Strategy, *, overrides: Mapping[str, Expr], source: str, path: str,
                 requirements: Requirements | None, robot: str | None = None,
                 course: str | None = None) -> LintContext:
    return LintContext(strategy, overrides=overrides, requirements=requirements, source=source,
                       path=path, robot=robot, course=course)
