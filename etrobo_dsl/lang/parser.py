"""The parser: lark's LALR(1) tables for ``grammar/etr.lark``, run by a small driver.

lark analyses the grammar once (:mod:`etrobo_dsl.lang.tables`, cached between runs,
so a later run does not even import lark); :func:`parse` runs those tables with
:mod:`etrobo_dsl.lang.lexer` in a tight loop, because lark's own interactive parser
costs too much per token for a 2,000-state strategy. The result is the same as
lark's ``Lark.parse`` with the same transformer (a test checks this).

Syntax errors never raise: the driver reports the error, skips the offending token
and continues, so a file with several mistakes gets several findings. Only the first
error of each statement is reported; the ones after it are usually its echoes.
"""

from __future__ import annotations

import re
import threading
from dataclasses import dataclass
from importlib import resources
from typing import Any

from etrobo_dsl import ir
from etrobo_dsl.diagnostics import Diagnostic
from etrobo_dsl.ir import Span
from etrobo_dsl.lang.codes import diag
from etrobo_dsl.lang import fastnew, tables
from etrobo_dsl.lang.lexer import Lexer, LexError
from etrobo_dsl.lang.limits import MAX_EXPR_DEPTH, MAX_SYNTAX_ERRORS
from etrobo_dsl.lang.syntax_errors import Problem, to_diagnostic
from etrobo_dsl.lang.items import ExprTooDeep
from etrobo_dsl.lang.transformer import IRBuilder
from etrobo_dsl.units import UNITS, number_problem

START_SYMBOLS = ("start", "expr_start", "action_start", "items_start")


def grammar_text() -> str:
    """The grammar file shipped inside the package (``etrobo_dsl/grammar/etr.lark``)."""
    return (resources.files("etrobo_dsl") / "grammar" / "etr.lark").read_text(encoding="utf-8")


@dataclass
class _Runtime:
    builder: IRBuilder
    #: state -> terminal or rule name -> (shift?, next state | rule index)
    states: dict[int, dict[str, tuple[bool, int]]]
    #: rule index -> (number of symbols, callback or None when it passes its child on, origin)
    rules: list[tuple[int, Any, str]]
    start_states: dict[str, int]
    end_states: dict[str, int]
    keywords: dict[str, str]
    punct: dict[str, tuple[str, ...]]
    req_id: Any
    patterns: dict[str, str | None]
    #: memo of pass-through reduction chains, see _drive
    chains: dict[tuple[int, int, str], int]


_lock = threading.Lock()
_runtime: _Runtime | None = None
_lark: Any = None


def lark_parser() -> Any:
    """lark's own parser for the grammar, with the same callbacks (tests compare with it)."""
    global _lark
    from lark import Token

    from etrobo_dsl.lang.transformer import TOKEN_CLASSES

    TOKEN_CLASSES.add(Token)
    if _lark is None:
        _get_tables()
        if _lark is None:
            _lark = tables.build_with_lark(grammar_text(), list(START_SYMBOLS), _runtime.builder)[1]  # type: ignore[union-attr]
    return _lark


def _get_tables() -> _Runtime:
    global _runtime, _lark
    if _runtime is None:
        builder = IRBuilder()
        # the cache key covers the grammar and the callbacks' names
        grammar = grammar_text()
        key = grammar + "\n" + " ".join(sorted(n for n in dir(builder) if not n.startswith("_")))
        data = tables.load_cached(key)
        if data is None:
            data, _lark = tables.build_with_lark(grammar, list(START_SYMBOLS), builder)
            tables.save_cached(key, data)
        rules = [(spec[0], tables.callback(spec, builder), spec[5]) for spec in data.rules]
        _runtime = _Runtime(builder, data.states, rules, data.start_states, data.end_states,
                            data.keywords, data.punct, re.compile(data.req_id), data.patterns, {})
    return _runtime


_NAME = r"[A-Za-z_][A-Za-z0-9_]*"
_SIMPLE_NAME = re.compile(_NAME + r"\Z")
_SIMPLE_CALL = re.compile(f"({_NAME})\\(\\)\\Z")
_SIMPLE_NUMBER = re.compile(r"(-?)([0-9]+(?:\.[0-9]+)?)(?: ?(" +
                            "|".join(re.escape(u) for u in sorted(UNITS, key=len, reverse=True)) + r"))?\Z")


def _simple(text: str, start: str, path: str, line: int, column: int) -> Any:
    """The IR of the most common tiny texts (``done``, ``stop()``, ``8 s``) without
    running the parser; exactly what the parser would build (a test compares them).
    ``None`` when the text is not one of them."""
    if start == "start" or "\n" in text:
        return None
    end = fastnew.span(path, line, column, line, column + len(text))
    if start == "expr_start":
        if _SIMPLE_NAME.match(text):
            return None if text == "not" else fastnew.name(text, end)
        m = _SIMPLE_NUMBER.match(text)
        if m is None:
            return None
        value = float(m.group(2))
        if number_problem(m.group(2), value, m.group(3)) is not None:
            return None  # the parser reports it
        return fastnew.number(-value if m.group(1) else value, m.group(3), end)
    m = _SIMPLE_NAME.match(text) or _SIMPLE_CALL.match(text)
    if m is None:
        return None
    name = m.group(1) if m.re is _SIMPLE_CALL else text
    return fastnew.action_ref(fastnew.call(name, (), end), None, end)


def parse(text: str, start: str, path: str, line: int = 1, column: int = 1,
          context: str = "") -> tuple[Any, list[Diagnostic]]:
    """Parse ``text`` from ``start``; ``line``/``column`` place its first character.

    Returns ``(node, diagnostics)``; ``node`` is ``None`` when there were syntax errors.
    ``context`` prefixes each message (the YAML loader names the key being read).
    """
    node = _simple(text, start, path, line, column)
    if node is not None:
        return node, []
    if start == "start" or "\n" in text:
        return parse_full(text, start, path, line, column, context)
    # One-line expressions repeat a lot in YAML (`line_trace(edge=left, profile=board)`):
    # parse each text once, then copy the IR with its spans moved to the new place.
    key = (start, text)
    template = _memo.get(key)
    if template is None:
        template, diags = parse_full(text, start, "", 1, 1, context)
        if template is None or diags:
            return parse_full(text, start, path, line, column, context)
        if len(_memo) >= _MEMO_SIZE:
            _memo.clear()
        _memo[key] = template
    return shift(template, path, line - 1, column - 1), []


_MEMO_SIZE = 4096
_memo: dict[tuple[str, str], Any] = {}


def shift(node: Any, path: str, lines: int, columns: int) -> Any:
    """A copy of a one-line IR node parsed at (1, 1), placed ``lines``/``columns`` later."""
    sp = node.span
    # a one-line template: every span is on line 1, so all move by the same amount
    span = _span(path, sp.line + lines, sp.column + columns, sp.end_line + lines, sp.end_column + columns)
    cls = node.__class__
    if cls is ir.Name:
        return fastnew.name(node.id, span)
    if cls is ir.Number:
        return fastnew.number(node.value, node.unit, span)
    if cls is ir.Call:
        return fastnew.call(node.func, tuple([
            fastnew.arg(a.name, shift(a.value, path, lines, columns),
                        _span(path, a.span.line + lines, a.span.column + columns,
                              a.span.end_line + lines, a.span.end_column + columns))
            for a in node.args]), span)
    if cls is ir.ActionRef:
        return fastnew.action_ref(shift(node.call, path, lines, columns), node.bind, span)
    if cls is ir.Binary:
        return fastnew.binary(node.op, shift(node.left, path, lines, columns),
                              shift(node.right, path, lines, columns), span)
    if cls is ir.Unary:
        return fastnew.unary(node.op, shift(node.operand, path, lines, columns), span)
    if cls is ir.String:
        return fastnew.string(node.value, span)
    raise TypeError(f"cannot move {cls.__name__}")


_span = fastnew.span


def parse_full(text: str, start: str, path: str, line: int = 1, column: int = 1,
               context: str = "", spans: list[ir.Span] | None = None
               ) -> tuple[Any, list[Diagnostic]]:
    """:func:`parse` without the shortcut for tiny texts; every span the parse makes
    is appended to ``spans`` (the incremental loader moves them)."""
    with _lock:
        t = _get_tables()
        builder = t.builder
        builder.reset(path, line, column, spans)
        errors: list[Diagnostic] = []
        try:
            node = _drive(t, text, start, errors, context)
        except ExprTooDeep as err:
            errors.append(diag("E008", f"{context}expression more than {MAX_EXPR_DEPTH} levels deep: each "
                               "operator adds a level (a + b + c has two), as do parentheses, calls, "
                               "'not' and '-'", err.span, "split it into named params or simpler conditions"))
            node = None
        return (None if errors else node), errors + builder.diagnostics


def build_strategy(items: list[Any], path: str) -> tuple[ir.Strategy, list[Diagnostic]]:
    """The strategy from a whole file's top-level statements (the ``start`` callback),
    with the findings that look across statements (a second ``plan``, ``robot`` ...)."""
    with _lock:
        builder = _get_tables().builder
        builder.reset(path)
        strategy = builder.start(items)
        return strategy, builder.diagnostics


def _drive(t: _Runtime, text: str, start: str, errors: list[Diagnostic], context: str) -> Any:
    """The LALR(1) loop (lark's feed_token, flattened). One algorithm, so one function."""
    states, rules, builder, chains = t.states, t.rules, t.builder, t.chains
    end_state = t.end_states[start]
    state_stack = [t.start_states[start]]
    value_stack: list[Any] = []
    lexer = Lexer(text, t.keywords, t.punct, t.req_id)
    next_tok = lexer.next
    reported_at = -1  # builder.statements when the last error was reported
    prev: Any = None  # the token before the current one (for hints)
    skipping = 0  # depth of a '{' block being skipped after an error

    def report(problem: Problem) -> bool:
        """Record one error (unless it echoes the previous); False = stop parsing."""
        nonlocal reported_at
        if builder.statements != reported_at:
            errors.append(to_diagnostic(problem, text, builder.span_at, t.patterns, context))
            reported_at = builder.statements
        return len(errors) < MAX_SYNTAX_ERRORS

    while True:
        try:
            tok = next_tok(states[state_stack[-1]])
        except LexError as err:
            expected = _acceptable(t, state_stack)
            if not report(Problem(None, expected, value_stack, err.char, err.line, err.column)):
                return None
            lexer.skip_char()
            continue
        ttype = tok.type
        if skipping and ttype != "$END":
            # a block opened inside a statement we could not parse is skipped whole, so
            # its '}' does not close the enclosing block and cause a second, false error
            skipping += 1 if ttype == "LBRACE" else -1 if ttype == "RBRACE" else 0
            continue
        while True:
            top = state_stack[-1]
            action = states[top].get(ttype)
            if action is None:
                expected = _acceptable(t, state_stack)
                if not report(Problem(tok, expected, value_stack, previous=prev)) or ttype == "$END":
                    return None
                if ttype == "LBRACE":
                    skipping = 1
                break  # skip the token and carry on from the same state
            shift, arg = action
            if shift:
                state_stack.append(arg)
                value_stack.append(tok)
                prev = tok
                break
            size, callback, origin = rules[arg]
            if callback is None:
                # chain rules (`?sum: term`, `?term: unary` ...) pass the value on; the
                # state they end in depends only on (state below, top, lookahead)
                key = (state_stack[-2], top, ttype)
                new_state = chains.get(key)
                if new_state is None:
                    new_state = chains[key] = _follow_chain(t, state_stack[-2], origin, ttype, end_state)
                state_stack[-1] = new_state
            else:
                if size:
                    children = value_stack[-size:]
                    del state_stack[-size:]
                    del value_stack[-size:]
                else:
                    children = []
                new_state = states[state_stack[-1]][origin][1]
                state_stack.append(new_state)
                value_stack.append(callback(children))
            if new_state == end_state and ttype == "$END":
                return value_stack[-1]


def _acceptable(t: _Runtime, state_stack: list[int]) -> set[str]:
    """Terminals the parser would really shift next (an LALR row also lists lookaheads
    merged in from other contexts; simulate the reductions to weed those out)."""
    out: set[str] = set()
    for terminal in (s for s in t.states[state_stack[-1]] if s.isupper()):
        stack = list(state_stack)
        while True:
            action = t.states[stack[-1]].get(terminal)
            if action is None:
                break
            if action[0]:
                out.add(terminal)
                break
            size, _callback, origin = t.rules[action[1]]
            if size:
                del stack[-size:]
            goto = t.states[stack[-1]].get(origin)
            if goto is None:
                break
            stack.append(goto[1])
            if terminal == "$END" and stack[-1] in t.end_states.values():
                out.add(terminal)
                break
    return out


def _follow_chain(t: _Runtime, below: int, origin: str, ttype: str, end_state: int) -> int:
    """Apply pass-through reductions from ``below`` until another action is due."""
    state = t.states[below][origin][1]
    while not (state == end_state and ttype == "$END"):
        action = t.states[state].get(ttype)
        if action is None or action[0]:
            break
        size, callback, origin = t.rules[action[1]]
        if callback is not None:
            break
        state = t.states[below][origin][1]
    return state


__all__ = ["START_SYMBOLS", "grammar_text", "lark_parser", "parse", "Span"]
