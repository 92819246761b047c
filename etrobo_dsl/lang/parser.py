"""The parser: lark's LALR(1) tables for ``grammar/etr.lark``, run by a small driver.

lark analyses the grammar once per process (tables, rule callbacks bound to the
:class:`~etrobo_dsl.lang.transformer.IRBuilder`); :func:`parse` then runs those
tables with :mod:`etrobo_dsl.lang.lexer` in a tight loop, because lark's own
interactive parser costs too much per token for a 2,000-state strategy. The result is
the same as lark's ``Lark.parse`` with the same transformer (a test checks this).

Syntax errors never raise: the driver reports the error, skips the offending token
and continues, so a file with several mistakes gets several findings. Only the first
error of each statement is reported; the ones after it are usually its echoes.
"""

from __future__ import annotations

import threading
from dataclasses import dataclass
from importlib import resources
from typing import Any

from lark import Lark
from lark.parse_tree_builder import ExpandSingleChild

from etrobo_dsl.diagnostics import Diagnostic
from etrobo_dsl.ir import Span
from etrobo_dsl.lang.codes import diag
from etrobo_dsl.lang.lexer import Lexer, LexError, terminal_tables
from etrobo_dsl.lang.limits import MAX_EXPR_DEPTH, MAX_SYNTAX_ERRORS
from etrobo_dsl.lang.syntax_errors import Problem, to_diagnostic
from etrobo_dsl.lang.transformer import ExprTooDeep, IRBuilder

START_SYMBOLS = ("start", "expr_start", "action_start")


def grammar_text() -> str:
    """The grammar file shipped inside the package (``etrobo_dsl/grammar/etr.lark``)."""
    return (resources.files("etrobo_dsl") / "grammar" / "etr.lark").read_text(encoding="utf-8")


@dataclass
class _Tables:
    lark: Lark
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
_tables: _Tables | None = None


def lark_parser() -> Lark:
    """lark's own parser for the grammar (same tables and callbacks); tests compare with it."""
    return _get_tables().lark


def _get_tables() -> _Tables:
    global _tables
    if _tables is None:
        builder = IRBuilder()
        # keep_all_tokens: each callback sees its keywords and brackets and so knows its
        # own extent; that is our propagate_positions, which lark does not offer to an
        # internal transformer.
        lk = Lark(grammar_text(), parser="lalr", lexer="contextual", start=list(START_SYMBOLS),
                  keep_all_tokens=True, maybe_placeholders=True, transformer=builder)
        inner = lk.parser.parser.parser  # lark's LALR _Parser: parse_table + callbacks
        table, callbacks = inner.parse_table, inner.callbacks
        rule_index: dict[Any, int] = {}
        rules: list[tuple[int, Any, str]] = []
        states: dict[int, dict[str, tuple[bool, int]]] = {}
        for state, actions in table.states.items():
            row: dict[str, tuple[bool, int]] = {}
            for symbol, (action, arg) in actions.items():
                # plain str keys: lark's Token keys compare slowly
                if action.name == "Shift":
                    row[str(symbol)] = (True, arg)
                else:
                    if arg not in rule_index:
                        cb = callbacks[arg]
                        size = len(arg.expansion)
                        passes = isinstance(cb, ExpandSingleChild) and size == 1
                        rule_index[arg] = len(rules)
                        rules.append((size, None if passes else cb, str(arg.origin.name)))
                    row[str(symbol)] = (False, rule_index[arg])
            states[state] = row
        keywords, punct, req_id = terminal_tables(lk.terminals)
        patterns = {t.name: (t.pattern.value if type(t.pattern).__name__ == "PatternStr" else None)
                    for t in lk.terminals}
        _tables = _Tables(lk, builder, states, rules, dict(table.start_states),
                          dict(table.end_states), keywords, punct, req_id, patterns, {})
    return _tables


def parse(text: str, start: str, path: str, line: int = 1, column: int = 1,
          context: str = "") -> tuple[Any, list[Diagnostic]]:
    """Parse ``text`` from ``start``; ``line``/``column`` place its first character.

    Returns ``(node, diagnostics)``; ``node`` is ``None`` when there were syntax errors.
    ``context`` prefixes each message (the YAML loader names the key being read).
    """
    with _lock:
        t = _get_tables()
        builder = t.builder
        builder.reset(path, line, column)
        errors: list[Diagnostic] = []
        try:
            node = _drive(t, text, start, errors, context)
        except ExprTooDeep as err:
            errors.append(diag("E008", f"{context}expression nested more than {MAX_EXPR_DEPTH} levels deep",
                               err.span, "split it into named params or simpler conditions"))
            node = None
        return (None if errors else node), errors + builder.diagnostics


def _drive(t: _Tables, text: str, start: str, errors: list[Diagnostic], context: str) -> Any:
    """The LALR(1) loop (lark's feed_token, flattened). One algorithm, so one function."""
    states, rules, builder, chains = t.states, t.rules, t.builder, t.chains
    end_state = t.end_states[start]
    state_stack = [t.start_states[start]]
    value_stack: list[Any] = []
    lexer = Lexer(text, t.keywords, t.punct, t.req_id)
    next_tok = lexer.next
    reported_at = -1  # builder.statements when the last error was reported
    prev: Any = None  # the token before the current one (for hints)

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
        while True:
            top = state_stack[-1]
            action = states[top].get(ttype)
            if action is None:
                expected = _acceptable(t, state_stack)
                if not report(Problem(tok, expected, value_stack, previous=prev)) or ttype == "$END":
                    return None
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


def _acceptable(t: _Tables, state_stack: list[int]) -> set[str]:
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


def _follow_chain(t: _Tables, below: int, origin: str, ttype: str, end_state: int) -> int:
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
