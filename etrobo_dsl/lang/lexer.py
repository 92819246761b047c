"""A contextual lexer for ``grammar/etr.lark``, driven by the parser's state.

lark's own lexer is correct but costs several microseconds per token, and a 2,000-state
strategy has ~90,000 tokens. This one scans with one compiled regex and light tokens,
and asks the LALR state what it can accept, exactly like lark's contextual lexer:

* a word is a keyword (``state``, ``until``, the unit ``s``) only where the parser can
  accept that keyword, and a ``NAME`` elsewhere, so ``for=``, ``exit=`` still work;
* a requirement id (``REQ01-11``) is scanned only where the parser accepts one;
* ``-``, ``/`` and the comparison signs get the terminal the state accepts
  (``NEG`` or ``ADD_OP``, ``SLASH`` or ``MUL_OP``).

Which terminal a word or sign may be is read from the grammar's terminal
definitions (:func:`terminal_tables`), so the grammar file stays the one source.
"""

from __future__ import annotations

import re
from typing import Any, Iterable

# Each run of blanks and each comment must be taken whole (the lookaheads): a regex
# engine then has one way to split them, so a failed match cannot backtrack
# exponentially, nor find a token inside a comment.
_SKIP_RE = r"(?:[ \t\r\f\n]+(?![ \t\r\f\n])|#[^\n]*(?![^\n]))*"
_SKIP = re.compile(_SKIP_RE)
# whitespace and comments are skipped by the same match that finds the token
_TOKEN = re.compile(
    _SKIP_RE +
    r"(?:(?P<NUMBER>[0-9]+(?:\.[0-9]+)?(?:[eE][+-]?[0-9]+)?)"
    r"|(?P<RATE>(?:mm|cm|m|deg|rad)/s)"
    r"|(?P<WORD>[A-Za-z_][A-Za-z0-9_]*)"
    r'|(?P<STRING>"(?:[^"\\\n]|\\.)*")'
    r"|(?P<PUNCT>->|\.\.|<=|>=|==|!=|[<>+\-*/=,(){}%]))"
)
_WORD = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")
PUNCTUATION = ("->", "..", "<=", ">=", "==", "!=", "<", ">", "+", "-", "*", "/", "=", ",",
               "(", ")", "{", "}", "%")


class Tok:
    """A token: terminal ``type``, text ``value`` and 1-based position (end exclusive)."""

    __slots__ = ("type", "value", "line", "column", "end_line", "end_column")

    def __init__(self, type_: str, value: str, line: int, column: int, end_column: int) -> None:
        self.type = type_
        self.value = value
        self.line = line
        self.column = column
        self.end_line = line
        self.end_column = end_column

    def __repr__(self) -> str:  # pragma: no cover - debugging aid
        return f"Tok({self.type}, {self.value!r}, {self.line}:{self.column})"


class LexError(Exception):
    """A character no terminal can start with."""

    def __init__(self, char: str, line: int, column: int) -> None:
        super().__init__(char)
        self.char, self.line, self.column = char, line, column


def terminal_tables(terminals: Iterable[Any]) -> tuple[dict[str, str], dict[str, tuple[str, ...]], str]:
    """From lark's terminal definitions: word -> keyword terminal, sign -> candidate
    terminals, and the regex (blanks skipped first) that scans a ``REQ_ID``."""
    keywords: dict[str, str] = {}
    punct: dict[str, list[str]] = {p: [] for p in PUNCTUATION}
    req_id = ""
    for term in terminals:
        regexp = term.pattern.to_regexp()
        if term.name == "REQ_ID":
            req_id = _SKIP_RE + "(?P<REQ_ID>" + regexp + ")"
        if type(term.pattern).__name__ == "PatternStr" and _WORD.fullmatch(term.pattern.value):
            keywords[term.pattern.value] = term.name
        for p in PUNCTUATION:
            if re.fullmatch(regexp, p):
                punct[p].append(term.name)
    return keywords, {p: tuple(v) for p, v in punct.items()}, req_id


class Lexer:
    """Pull tokens one at a time; ``next(accepts)`` gets the parser state's actions."""

    def __init__(self, text: str, keywords: dict[str, str], punct: dict[str, tuple[str, ...]],
                 req_id: Any) -> None:
        self.text = text
        self.pos = 0
        self.line = 1
        self.line_start = 0
        self._keywords = keywords
        self._punct = punct
        self._single = {p: c[0] for p, c in punct.items() if len(c) == 1}
        self._req_id = req_id

    def _choose(self, sign: str, accepts: dict[str, Any]) -> str:
        """The terminal for a sign several terminals share (``-``: NEG or ADD_OP)."""
        candidates = self._punct[sign]
        for c in candidates:
            if c in accepts:
                return c
        return candidates[0] if candidates else sign

    def _skip(self) -> None:
        m = _SKIP.match(self.text, self.pos)
        if m:
            self._newlines(self.pos, m.end())
            self.pos = m.end()

    def _newlines(self, start: int, end: int) -> None:
        if self.text.count("\n", start, end):
            self.line += self.text.count("\n", start, end)
            self.line_start = self.text.rfind("\n", start, end) + 1

    def next(self, accepts: dict[str, Any]) -> Tok:
        text, pos = self.text, self.pos
        m = None
        if "REQ_ID" in accepts:
            m = self._req_id.match(text, pos)
        if m is None:
            m = _TOKEN.match(text, pos)
        if m is None:  # only blanks left, or a character no token starts with
            self._skip()
            col = self.pos - self.line_start + 1
            if self.pos >= len(text):
                return Tok("$END", "", self.line, col, col)
            raise LexError(text[self.pos], self.line, col)
        kind: str = m.lastgroup  # type: ignore[assignment]
        begin = m.start(kind)
        if begin != pos and text.find("\n", pos, begin) >= 0:
            self._newlines(pos, begin)
        value = m.group(kind)
        col = begin - self.line_start + 1
        if kind == "WORD" or (kind == "RATE" and "RATE_UNIT" not in accepts):
            if kind == "RATE":
                value = _WORD.match(text, begin).group()  # type: ignore[union-attr]
            kw = self._keywords.get(value)
            kind = "NAME" if kw is None or (kw not in accepts and "NAME" in accepts) else kw
        elif kind == "PUNCT":
            kind = self._single.get(value) or self._choose(value, accepts)
        elif kind == "RATE":
            kind = "RATE_UNIT"
        self.pos = begin + len(value)
        return Tok(kind, value, self.line, col, col + len(value))

    def skip_char(self) -> None:
        """Error recovery: step over one character."""
        self._skip()
        if self.pos >= len(self.text):
            return
        if self.text[self.pos] == "\n":
            self.line += 1
            self.line_start = self.pos + 1
        self.pos += 1
