"""Small helpers shared by the linter: "did you mean", expression walking."""

from __future__ import annotations

import difflib
from typing import Iterable, Iterator

from etrobo_dsl.diagnostics import Fix
from etrobo_dsl.ir import Binary, Call, Expr, Name, Span, Unary


def suggest(word: str, candidates: Iterable[str]) -> str | None:
    """The closest candidate to ``word`` (difflib), or ``None``."""
    pool = [c for c in dict.fromkeys(candidates) if c != word]
    close = difflib.get_close_matches(word, pool, n=1, cutoff=0.6)
    return close[0] if close else None


def did_you_mean(word: str, candidates: Iterable[str]) -> tuple[str | None, str | None]:
    """``(hint text, replacement)`` for an unknown ``word``."""
    best = suggest(word, candidates)
    if best is None:
        return None, None
    return f"did you mean '{best}'?", best


def suggestion(word: str, candidates: Iterable[str], where: Span | None,
               listing: str | None = None) -> tuple[str | None, tuple[Fix, ...]]:
    """``(hint, fixes)`` for an unknown ``word`` written at ``where``.

    The hint is "did you mean 'x'?", with a fix writing x over ``where`` when the span is
    known; without a close match it is ``"<listing>: a, b"`` naming every candidate, when
    a ``listing`` word is given and there are candidates, else ``None`` (the caller's own
    fallback then applies)."""
    names = list(candidates)
    hint, best = did_you_mean(word, names)
    fixes = (Fix(where, best),) if best and where else ()
    if hint is None and listing is not None and names:
        hint = f"{listing}: " + ", ".join(names)
    return hint, fixes


def walk_expr(expr: Expr | None) -> Iterator[Expr]:
    """Every node of an expression, depth first, the node itself included."""
    if expr is None:
        return
    stack: list[Expr] = [expr]
    while stack:
        node = stack.pop()
        yield node
        if isinstance(node, Binary):
            stack.append(node.right)
            stack.append(node.left)
        elif isinstance(node, Unary):
            stack.append(node.operand)
        elif isinstance(node, Call):
            stack.extend(reversed([a.value for a in node.args]))


def names_in(expr: Expr | None) -> Iterator[Name]:
    for node in walk_expr(expr):
        if isinstance(node, Name):
            yield node


def calls_in(expr: Expr | None) -> Iterator[Call]:
    for node in walk_expr(expr):
        if isinstance(node, Call):
            yield node
