"""The linter: every problem of a strategy at once, as :class:`Diagnostic` values.

Public API (the binder calls :func:`check_strategy`, so it refuses exactly what the
linter refuses)::

    lint_file(path, overrides=("back_up=20mm",), robot="my_robot.yaml") -> LintReport
    lint_paths([paths...]) -> list[LintReport]       # directories, cross-file rules
    check_strategy(strategy, overrides={...}) -> tuple[Diagnostic, ...]
    format_diagnostics(reports, "text" | "json" | "github" | "sarif")
    load_config(start_dir) -> LintConfig              # [tool.etrobo-dsl]

Rules live one per module in :mod:`etrobo_dsl.lint.rules`; ``etrobo-dsl rule CODE``
prints a rule's documentation.
"""

from __future__ import annotations

import os
import re
from pathlib import Path
from typing import TYPE_CHECKING, Iterable, Mapping, Sequence

from etrobo_dsl.diagnostics import Diagnostic, LintReport
from etrobo_dsl.fileio import input_problem
from etrobo_dsl.ir import Expr, Strategy
from etrobo_dsl.lint.config import LintConfig, load_config
from etrobo_dsl.lint.engine import (all_rules, config_findings, finish, get_rule, make_context,
                                    run_project_rules, run_rules)
from etrobo_dsl.lint.output import FORMATS, format_diagnostics
from etrobo_dsl.requirements import Requirements, is_requirements_file, load_requirements

if TYPE_CHECKING:
    from typing import Callable

    from etrobo_dsl.lang import LoadResult
    from etrobo_dsl.lint.context import LintContext

__all__ = ["FORMATS", "LintConfig", "LintReport", "all_rules", "check_strategy",
           "discover", "format_diagnostics", "get_rule", "lint_file", "lint_paths",
           "lint_text", "load_config"]

def _requirements(config: LintConfig, cache: dict[str, Requirements]) -> Requirements | None:
    if not config.requirements:
        return None
    key = os.path.abspath(config.requirements)
    if key not in cache:
        cache[key] = load_requirements(config.requirements)  # RequirementsError: exit 2
    return cache[key]


def _overrides(overrides: Sequence[str] | Mapping[str, Expr]
               ) -> tuple[dict[str, Expr], list[Diagnostic]]:
    if isinstance(overrides, Mapping):
        return dict(overrides), []
    if not overrides:
        return {}, []
    from etrobo_dsl.lang import parse_overrides

    parsed, diags = parse_overrides(list(overrides))
    return dict(parsed), list(diags)


class _Run:
    """One lint run over several files: shared config, requirements and project rules."""

    def __init__(self, overrides: Sequence[str] | Mapping[str, Expr],
                 config: LintConfig | None, robot: str | None = None,
                 course: str | None = None) -> None:
        self.overrides, self.override_diags = _overrides(overrides)
        self.robot, self.course = robot, course
        self.config = config
        self.configs: dict[str, LintConfig] = {}
        self.req_cache: dict[str, Requirements] = {}
        self.contexts: list[tuple[int, LintContext]] = []
        self.reports: list[LintReport] = []

    def config_for(self, path: str) -> LintConfig:
        """The configuration for ``path``: the run's, or the folder's (read once a run)."""
        if self.config is not None:
            return self.config
        folder = str(Path(path).parent)
        if folder not in self.configs:
            self.configs[folder] = load_config(folder)
        return self.configs[folder]

    def add(self, result: object, path: str) -> None:
        config = self.config_for(path)
        strategy = getattr(result, "strategy", None)
        source = getattr(result, "source", "") or ""
        diags = list(getattr(result, "diagnostics", ())) + self.override_diags
        diags += config_findings(config)
        if strategy is not None:
            ctx = make_context(strategy, overrides=self.overrides, source=source, path=path,
                               requirements=_requirements(config, self.req_cache),
                               robot=self.robot, course=self.course)
            diags += _after_loader(run_rules(ctx, config), diags)
            self.contexts.append((len(self.reports), ctx))
        loaded = strategy is not None and not any(
            d.is_error and d.code.startswith("E0") for d in getattr(result, "diagnostics", ()))
        self.reports.append(LintReport(path, source,
                                       tuple(finish(diags, config, source, rules_ran=loaded)),
                                       strategy))

    def done(self) -> list[LintReport]:
        if self.contexts:
            config = self.config_for(self.reports[self.contexts[0][0]].path)
            contexts = [ctx for _i, ctx in self.contexts]
            extra = run_project_rules(contexts, config)
            by_file: dict[str, list[Diagnostic]] = {}
            for d in extra:
                by_file.setdefault(d.span.file if d.span else "", []).append(d)
            for file, diags in by_file.items():
                source = _read(file)
                self.reports.append(LintReport(file, source,
                                               tuple(finish(diags, config, ""))))
            for ctx in contexts:
                ctx.release()
        return self.reports


def _after_loader(found: list[Diagnostic], loader: list[Diagnostic]) -> list[Diagnostic]:
    """Drop rule findings around a loader error: the part the loader left out of the
    IR (an unparsable `until`) would otherwise be reported again as missing."""
    broken = [d.span for d in loader if d.is_error and d.span is not None]
    if not broken:
        return found

    def near(d: Diagnostic) -> bool:
        s = d.span
        return s is not None and any(
            b.file == s.file and (s.line, s.column) <= (b.line, b.column)
            and (b.end_line, b.end_column) <= (s.end_line, s.end_column) or b.line == s.line
            for b in broken)

    return [d for d in found if not near(d)]


def _read(path: str) -> str:
    try:
        return Path(path).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError):
        return ""


_STRATEGY_KEY = re.compile(r"^strategy\s*:", re.M)


def _is_strategy_yaml(path: str) -> bool:
    """A YAML file under a linted directory is a strategy if it has a top-level
    `strategy:` key: requirements, course and robot files sit next to strategies."""
    if is_requirements_file(path):
        return False
    if input_problem(path) is not None:
        return True  # not a regular file (a FIFO would hang the read): the linter refuses it
    try:
        with open(path, encoding="utf-8", errors="replace") as fh:
            return _STRATEGY_KEY.search(fh.read(1 << 20)) is not None
    except OSError:
        return True  # let the linter report the unreadable file


def discover(paths: Iterable[str]) -> list[str]:
    """Files to lint: given files as they are (requirements files skipped); under a
    directory every .etr file and every .yaml/.yml file with a top-level `strategy:`
    key, sorted."""
    out: list[str] = []
    for p in paths:
        if os.path.isdir(p):
            found: list[str] = []
            for root, dirs, files in os.walk(p):
                dirs[:] = sorted(d for d in dirs if not d.startswith("."))
                for f in files:
                    full = os.path.join(root, f)
                    if f.endswith(".etr") or (f.endswith((".yaml", ".yml"))
                                              and _is_strategy_yaml(full)):
                        found.append(full)
            out.extend(sorted(found))
        elif not (p.endswith((".yaml", ".yml")) and is_requirements_file(p)):
            out.append(p)  # a named file is linted whatever its suffix; not requirements
    return out


def lint_paths(paths: Iterable[str], *, overrides: Sequence[str] | Mapping[str, Expr] = (),
               config: LintConfig | None = None, robot: str | None = None,
               course: str | None = None) -> list[LintReport]:
    """Lint files and directories in one run (cross-file rules see all of them).

    ``robot``/``course`` replace every strategy's own (``lint --robot/--course``): a
    shipped name or a path (relative to the working directory)."""
    from etrobo_dsl.lang import load_file

    run = _Run(overrides, config, robot, course)
    for path in discover(paths):
        run.add(load_file(path), path)
    return run.done()


def lint_file(path: str, *, overrides: Sequence[str] | Mapping[str, Expr] = (),
              config: LintConfig | None = None, robot: str | None = None,
              course: str | None = None) -> LintReport:
    """Load and lint one strategy file (findings about other files are dropped);
    ``robot``/``course`` as for :func:`lint_paths`."""
    from etrobo_dsl.lang import load_file

    run = _Run(overrides, config, robot, course)
    run.add(load_file(path), str(path))
    return run.done()[0]


def lint_text(text: str, path: str = "strategy.etr", *,
              overrides: Sequence[str] | Mapping[str, Expr] = (),
              config: LintConfig | None = None, robot: str | None = None,
              course: str | None = None,
              loader: "Callable[[str, str], LoadResult] | None" = None) -> LintReport:
    """Lint strategy text (syntax from the path's suffix); ``robot``/``course`` as for
    :func:`lint_paths`. ``loader(text, path)`` replaces ``load_text`` (the language
    server's :class:`~etrobo_dsl.lang.incremental.IncrementalLoader`, same answer)."""
    from etrobo_dsl.lang import load_text

    run = _Run(overrides, config if config is not None else LintConfig(), robot, course)
    run.add((loader or load_text)(text, path), path)
    return run.done()[0]


def check_strategy(strategy: Strategy, *, overrides: Mapping[str, Expr] | None = None,
                   source: str = "", path: str = "", config: LintConfig | None = None,
                   robot: str | None = None, course: str | None = None
                   ) -> tuple[Diagnostic, ...]:
    """Every finding of the rules on an already loaded strategy (no loader findings).

    The binder calls this and refuses a strategy with any error-level finding.
    """
    cfg = config if config is not None else LintConfig()
    reqs = load_requirements(cfg.requirements) if cfg.requirements else None
    ctx = make_context(strategy, overrides=dict(overrides or {}), source=source, path=path,
                       requirements=reqs, robot=robot, course=course)
    diags = run_rules(ctx, cfg) + run_project_rules([ctx], cfg)
    ctx.release()
    return tuple(finish(diags, cfg, source))
