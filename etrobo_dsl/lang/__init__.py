"""The strategy language: both syntaxes (``.etr`` text and YAML) into one IR, and back.

Pipeline (one module per stage, see docs/lang-internals.md)::

    .etr text --lexer--> tokens --parser (LALR tables of grammar/etr.lark)--> transformer --> IR
    YAML text --yaml_reader--> YNodes --yaml_loader (expressions via the same parser)-----> IR
    IR --writer_etr--> canonical text      IR --writer_yaml--> canonical YAML

Bad content never raises: it ends in :class:`~etrobo_dsl.diagnostics.Diagnostic`
values (the E0xx codes of :data:`SYNTAX_CODES`). Only an unreadable file raises
:class:`~etrobo_dsl.errors.UsageError`.
"""

from __future__ import annotations

import gc
import os
from dataclasses import dataclass
from pathlib import Path

from etrobo_dsl.diagnostics import Diagnostic, has_errors
from etrobo_dsl.errors import EtroboError, StrategyError, UsageError
from etrobo_dsl.fileio import input_problem, read_input_bytes
from etrobo_dsl.ir import Expr, Span, Strategy
from etrobo_dsl.lang.codes import SYNTAX_CODES, diag
from etrobo_dsl.lang.limits import MAX_INPUT_BYTES

__all__ = ["LoadResult", "LangSyntaxError", "SYNTAX_CODES", "load_file", "load_text", "parse_expr",
           "parse_overrides", "to_etr", "to_yaml", "format_source", "convert_source", "syntax_of",
           "check_same_meaning"]

SUFFIXES = {".etr": "etr", ".yaml": "yaml", ".yml": "yaml"}


@dataclass(frozen=True)
class LoadResult:
    strategy: Strategy | None  # None if it could not be built
    diagnostics: tuple[Diagnostic, ...]
    source: str  # the file text
    path: str
    syntax: str  # "etr" or "yaml"

    @property
    def ok(self) -> bool:
        """True when there is a strategy and no error-level diagnostic."""
        return self.strategy is not None and not has_errors(self.diagnostics)


class LangSyntaxError(EtroboError):
    """An expression that does not parse (raised by :func:`parse_expr`); exit code 1."""

    exit_code = 1

    def __init__(self, diagnostic: Diagnostic) -> None:
        super().__init__(diagnostic.message, diagnostic.span, diagnostic.hint)
        self.diagnostic = diagnostic


def syntax_of(path: str | os.PathLike[str]) -> str | None:
    """``"etr"`` or ``"yaml"`` from the file suffix, ``None`` for anything else."""
    return SUFFIXES.get(Path(path).suffix.lower())


def load_file(path: str | os.PathLike[str]) -> LoadResult:
    """Load a strategy file. A missing or unreadable file raises :class:`UsageError`."""
    p = Path(path)
    problem = input_problem(p)
    if problem is not None:  # a FIFO or device would hang or flood: refused by name
        raise UsageError(f"{p}: {problem}", hint="give a strategy file (.etr or .yaml)")
    syntax = syntax_of(p)
    if syntax is None:
        raise UsageError(f"{p}: not a strategy file", hint="strategy files end in .etr, .yaml or .yml")
    try:
        size = p.stat().st_size
    except OSError:
        size = 0  # gone since: read_input_bytes says why
    if size > MAX_INPUT_BYTES:  # refused before reading, so memory stays bounded
        return _too_large(str(path), syntax, size)
    data = read_input_bytes(p, MAX_INPUT_BYTES)  # capped: a growing file cannot flood memory
    if len(data) > MAX_INPUT_BYTES:
        return _too_large(str(path), syntax, None)
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        span = _offset_span(data, exc.start, str(path))
        d = diag("E001" if syntax == "etr" else "E002", "the file is not UTF-8 text", span,
                 "save the file as UTF-8")
        return LoadResult(None, (d,), "", str(path), syntax)
    return load_text(text, str(path), syntax)


def load_text(text: str, path: str = "<string>", syntax: str | None = None) -> LoadResult:
    """Load strategy text; ``syntax`` from the suffix of ``path`` when ``None``."""
    # Loading allocates ~100,000 small objects for a 2,000-state file and makes no
    # reference cycles, yet each allocation burst triggers the cyclic collector, which
    # then walks the whole growing heap: pausing it cuts the load by 10-25 %
    # (benchmarks/bench_lint.py). Refcounting still frees everything as usual.
    paused = gc.isenabled()
    if paused:
        gc.disable()
    try:
        return _load_text(text, path, syntax)
    finally:
        if paused:
            gc.enable()


def _load_text(text: str, path: str, syntax: str | None) -> LoadResult:
    syntax = syntax or syntax_of(path) or "etr"
    if len(text) > MAX_INPUT_BYTES:
        return _too_large(path, syntax, len(text))
    if syntax == "yaml":
        from etrobo_dsl.lang.yaml_loader import build_strategy
        from etrobo_dsl.lang.yaml_reader import read_yaml

        root, diags = read_yaml(text, path)
        strategy = None
        if not any(d.code in ("E002", "E008") for d in diags):
            strategy, more = build_strategy(root, path, text)
            diags += more
        return LoadResult(strategy, tuple(diags), text, path, "yaml")
    if syntax != "etr":
        raise UsageError(f"unknown syntax {syntax!r}", hint="use 'etr' or 'yaml'")
    from etrobo_dsl.lang.parser import parse

    strategy, diags = parse(text, "start", path)
    return LoadResult(strategy, tuple(diags), text, path, "etr")


def parse_expr(text: str, path: str = "<expr>", line: int = 1, column: int = 1) -> Expr:
    """One expression; raises :class:`LangSyntaxError` carrying the first diagnostic."""
    from etrobo_dsl.lang.parser import parse

    if len(text) > MAX_INPUT_BYTES:
        raise LangSyntaxError(diag("E008", "the expression is too long", Span(path, line, column, line, column)))
    node, diags = parse(text, "expr_start", path, line, column)
    if node is None or has_errors(diags):
        raise LangSyntaxError(diags[0])
    return node  # type: ignore[no-any-return]


def parse_overrides(items: "list[str] | tuple[str, ...]") -> tuple[dict[str, Expr], tuple[Diagnostic, ...]]:
    """``["back_up=20mm", ...]`` -> ``{"back_up": Number(20, "mm")}`` and E010 findings."""
    from etrobo_dsl.lang.overrides import parse_overrides as _parse

    return _parse(items)


def to_etr(strategy: Strategy) -> str:
    """The canonical text form of a strategy."""
    from etrobo_dsl.lang.writer_etr import write_etr

    return write_etr(strategy)


def to_yaml(strategy: Strategy) -> str:
    """The canonical YAML form of a strategy."""
    from etrobo_dsl.lang.writer_yaml import write_yaml

    return write_yaml(strategy)


def format_source(text: str, path: str) -> str:
    """Canonical text of ``.etr`` source with its comments kept.

    Raises :class:`StrategyError` (with the diagnostics) when the text has errors.
    """
    from etrobo_dsl.lang.comments import format_with_comments

    result = load_text(text, path, "etr")
    if not result.ok:
        raise StrategyError(f"{path}: cannot format a file with errors", result.diagnostics)
    formatted = format_with_comments(result.strategy, text)  # type: ignore[arg-type]
    check_same_meaning(result.strategy, formatted, "etr", path)  # type: ignore[arg-type]
    return formatted


def convert_source(strategy: Strategy, source: str, source_syntax: str, target: str, path: str) -> str:
    """``strategy`` (loaded from ``source``) in the ``target`` syntax, with the source's
    comments carried to the same nodes (:mod:`etrobo_dsl.lang.convert_comments`).

    Raises :class:`StrategyError` for what YAML cannot hold, :class:`EtroboError` if the
    output would not load back into the same IR.
    """
    from etrobo_dsl.lang.convert_comments import convert_with_comments

    text = convert_with_comments(strategy, source, source_syntax, target)
    if "narrow" in source:  # explained narrow windows stay on their literals' lines
        from etrobo_dsl.lang.narrow import keep_explanations

        back = load_text(text, path, target)
        if back.strategy is not None:
            text = keep_explanations(strategy, source, text, back.strategy)
    check_same_meaning(strategy, text, target, path)
    return text


def check_same_meaning(strategy: Strategy, text: str, syntax: str, path: str) -> None:
    """Refuse output that would not load back into the same IR (a writer bug must never
    silently change a user's strategy). Raises :class:`EtroboError`."""
    back = load_text(text, path, syntax)
    if not back.ok or back.strategy != strategy:
        raise EtroboError(f"{path}: the {syntax} writer produced text with a different meaning; "
                          "nothing was written",
                          hint="this is a bug in etrobo-dsl; please report it with the file")


def _too_large(path: str, syntax: str, size: int | None) -> LoadResult:
    """E008; ``size`` None when reading stopped at the limit (a device, a growing file)."""
    limit = f"{MAX_INPUT_BYTES / 1e6:g} MB ({MAX_INPUT_BYTES:,} bytes)"
    amount = f"{size:,} bytes" if size is not None else f"over {MAX_INPUT_BYTES / 1e6:g} MB"
    d = diag("E008", f"the file is {amount}; strategies are limited to {limit}",
             Span(path, 1, 1, 1, 1),
             "is this the right file? a strategy is a few hundred lines")
    return LoadResult(None, (d,), "", path, syntax)


def _offset_span(data: bytes, offset: int, path: str) -> Span:
    line = data.count(b"\n", 0, offset) + 1
    col = offset - (data.rfind(b"\n", 0, offset) + 1) + 1
    return Span(path, line, col, line, col + 1)
