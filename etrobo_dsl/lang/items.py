"""Small values the transformer passes between rules, and string literals."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from etrobo_dsl import ir


class ExprTooDeep(Exception):
    """Raised from a callback when an expression nests deeper than the limit."""

    def __init__(self, span: ir.Span) -> None:
        super().__init__("expression nested too deeply")
        self.span = span


@dataclass(slots=True)
class Item:
    """The result of a helper rule: a kind, its value and where it was written."""

    kind: str
    value: Any
    span: ir.Span


def unescape(literal: str) -> str:
    """The value of a double-quoted string literal (``\\"``, ``\\\\``, ``\\n``, ``\\t``)."""
    body = literal[1:-1]
    if "\\" not in body:
        return body
    out: list[str] = []
    i = 0
    while i < len(body):
        ch = body[i]
        if ch == "\\" and i + 1 < len(body):
            nxt = body[i + 1]
            out.append({"n": "\n", "t": "\t"}.get(nxt, nxt))
            i += 2
        else:
            out.append(ch)
            i += 1
    return "".join(out)
