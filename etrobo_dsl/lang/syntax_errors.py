"""Turn lark's parse errors into friendly diagnostics, in one place.

A message says what was expected, in words ("a name", "an expression", "'}'"), and
what was found; the span is the offending token; the hint explains the usual cause
(a missing comma, a ``:`` from YAML habits, an unknown unit, a block left open).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable

from etrobo_dsl.diagnostics import Diagnostic
from etrobo_dsl.ir import Span
from etrobo_dsl.lang.codes import diag
from etrobo_dsl.units import UNITS

#: words for the terminals that are not a fixed string
_WORDS = {
    "NAME": "a name",
    "NUMBER": "a number",
    "STRING": 'a "string"',
    "REQ_ID": "a requirement id (like REQ01-11)",
    "COMP_OP": "a comparison (<, <=, >, >=, ==, !=)",
    "ADD_OP": "'+' or '-'",
    "MUL_OP": "'*' or '/'",
    "NEG": "'-'",
    "$END": "the end of the text",
}
_UNIT_TERMINALS = {"MM", "CM", "M", "DEG", "RAD", "MS", "S", "PERCENT", "RATE_UNIT"}
_EXPR_START = {"NAME", "NUMBER", "STRING", "LPAR", "NEG", "NOT"}
_OPERATORS = {"COMP_OP", "ADD_OP", "MUL_OP", "AND", "OR"}
_MACHINE_ONLY = {"STATE", "INITIAL", "FINAL", "ON", "TIMEOUT", "ENTRY", "EXIT"}
_PLAN_ONLY = {"SECTION", "RUN", "UNTIL", "BUDGET"}
_BLOCK_KEYWORDS = {"STATE": "state", "MACHINE": "machine", "SECTION": "section",
                   "PLAN": "plan", "CALIBRATION": "calibration"}
UNIT_LIST = ", ".join(UNITS)


@dataclass
class Problem:
    """What the driver saw: an unexpected token, or (``token`` None) a bad character."""

    token: Any
    expected: set[str]
    stack: list[Any]
    char: str = ""
    line: int = 1
    column: int = 1
    previous: Any = None  # the token shifted before ``token``


def _terminal_words(name: str, patterns: dict[str, str | None]) -> str:
    if name in _WORDS:
        return _WORDS[name]
    text = patterns.get(name)
    return f"'{text}'" if text is not None else name.lower()


def expected_words(expected: set[str], patterns: dict[str, str | None]) -> str:
    """``{'COMMA', 'RPAR'}`` -> ``"',' or ')'"``; big families collapse into one word."""
    names = set(expected)
    words: list[str] = []
    if _EXPR_START <= names or {"NAME", "NUMBER"} <= names:
        words.append("an expression")
        names -= _EXPR_START
    if len(names & _UNIT_TERMINALS) > 2:
        words.append("a unit")
        names -= _UNIT_TERMINALS
    if len(names & _OPERATORS) > 2:
        words.append("an operator")
        names -= _OPERATORS
    rest = sorted(_terminal_words(n, patterns) for n in names)
    words += [w for w in rest if w.startswith("a")] + [w for w in rest if not w.startswith("a")]
    if len(words) > 9:
        words = words[:8] + ["..."]
    if not words:
        return "nothing more"
    return words[0] if len(words) == 1 else ", ".join(words[:-1]) + " or " + words[-1]


def found_words(tok: Any) -> str:
    if tok.type == "$END":
        return "the end of the text"
    return f"'{tok.value}'"


def open_block(value_stack: list[Any]) -> tuple[str, str, int] | None:
    """The innermost block still open at an error: (keyword, name, line) or None."""
    depth = 0
    for i in range(len(value_stack) - 1, -1, -1):
        v = value_stack[i]
        if not hasattr(v, "type"):
            continue
        if v.type == "RBRACE":
            depth += 1
        elif v.type == "LBRACE":
            if depth:
                depth -= 1
                continue
            for j in range(i - 1, -1, -1):
                w = value_stack[j]
                if getattr(w, "type", None) in _BLOCK_KEYWORDS:
                    name = value_stack[j + 1] if j + 1 < len(value_stack) else None
                    label = name.value if getattr(name, "type", None) == "NAME" else ""
                    return _BLOCK_KEYWORDS[w.type], label, w.line or 1
            return None
    return None


def open_paren(value_stack: list[Any]) -> Any:
    """The innermost ``(`` still open (completed calls are already reduced), or None."""
    for i in range(len(value_stack) - 1, -1, -1):
        v = value_stack[i]
        if getattr(v, "type", None) == "LPAR":
            return v
    return None


_STATEMENT_WORDS = {"param", "profile", "calibration", "plan", "machine", "state", "final", "initial",
                    "on", "do", "entry", "exit", "timeout", "section", "run", "until", "budget",
                    "robot", "course", "target", "req"}


def _hint(tok: Any, expected: set[str], stack: list[Any], after_number: bool,
          previous: Any = None, patterns: dict[str, str | None] | None = None) -> str | None:
    t = tok.type
    block = open_block(stack) if "RBRACE" in expected else None
    if block and (t == "$END" or (t in _BLOCK_KEYWORDS and "RBRACE" in expected and t not in expected)):
        kind, name, line = block
        what = f"the {kind} '{name}'" if name else f"the {kind} block"
        if t == "$END":
            return f"{what} opened on line {line} is never closed: add '}}'"
        return f"{what} opened on line {line} is still open: is a '}}' missing before this?"
    if t == "$END" and "RBRACE" in expected:
        return "a '}' is missing"
    if "RPAR" in expected and t in ("RBRACE", "$END") or (t in _BLOCK_KEYWORDS and "RPAR" in expected):
        paren = open_paren(stack)
        if paren is not None:
            return f"the '(' on line {paren.line}, column {paren.column} is never closed: add ')'"
    if previous is not None and previous.type == "NAME" and previous.value in _STATEMENT_WORDS:
        return (f"'{previous.value}' on line {previous.line} was read as a name: "
                "is the statement before it missing its value?")
    if t == "RBRACE" and "RBRACE" not in expected and open_block(stack) is None:
        return "this '}' closes no block; remove it"
    if after_number:
        return f"units are {UNIT_LIST}"
    if previous is not None and previous.type == "__ANON_1" and "NAME" in expected:
        return "name the state to go to after '->'"
    if t == "EQUAL" and "COMP_OP" in expected:
        return "compare with '==' ('=' names an argument or sets a value)"
    if {"COMMA", "RPAR"} <= expected and t in ("NAME", "NUMBER", "STRING"):
        return "separate arguments with ','"
    if "__ANON_1" in expected and t == "NAME":
        return "a transition is 'on EVENT -> TARGET'; put '->' before the target state"
    if t in _MACHINE_ONLY and "MACHINE" in expected:
        return f"'{tok.value}' belongs inside a 'machine NAME {{ ... }}' block"
    if t in _PLAN_ONLY and "PLAN" in expected:
        return f"'{tok.value}' belongs inside the 'plan {{ ... }}' block"
    if t == "STRATEGY":
        return "a file has one 'strategy NAME' line, at the top"
    if t == "NAME" and patterns:
        from etrobo_dsl.lang.codes import did_you_mean

        words = [w for w in (patterns.get(n) for n in expected) if w and w.isidentifier()]
        close = did_you_mean(tok.value, words)
        if close:
            return f"did you mean '{close}'?"
    return None


_CHAR_HINTS = {
    ".": "a range is 'range LOW .. HIGH' (two dots); decimals need a digit before the dot: 0.5",
    ":": "the text syntax uses '=' and '{ }', not ':' (YAML strategies end in .yaml)",
    "'": 'strings use double quotes: "like this"',
    ";": "statements need no separator; start the next one on a new line",
    "[": "lists are comma-separated without brackets, e.g. 'req REQ01, REQ02'",
}


def to_diagnostic(problem: Problem, text: str, span_of: Callable[[int, int, int, int], Span],
                  patterns: dict[str, str | None], context: str = "") -> Diagnostic:
    """One friendly E001 for what the driver saw. ``span_of(line, col, end_line, end_col)``."""
    expected = problem.expected
    tok = problem.token
    if tok is None:
        ch = problem.char
        span = span_of(problem.line, problem.column, problem.line, problem.column + 1)
        hint = _CHAR_HINTS.get(ch)
        if ch == '"':
            hint = 'a string must end with " on the same line'
        elif hint is None and not ch.isascii():
            hint = "names and units use ASCII letters, digits and _ (text in a \"string\" may use any)"
        return diag("E001", f"{context}unexpected character {ch!r}; expected "
                    f"{expected_words(expected, patterns)}", span, hint)
    if tok.type == "$END":
        lines = text.split("\n")
        line, col = len(lines), len(lines[-1]) + 1
        span = span_of(line, col, line, col)
    else:
        span = span_of(tok.line, tok.column, tok.end_line, tok.end_column)
    prev = problem.previous
    after_number = prev is not None and prev.type == "NUMBER" and tok.type == "NAME" and prev.line == tok.line
    if after_number:
        message = f"'{tok.value}' is not a unit"
    else:
        message = f"expected {expected_words(expected, patterns)}, found {found_words(tok)}"
    return diag("E001", context + message, span, _hint(tok, expected, problem.stack, after_number, prev, patterns))
