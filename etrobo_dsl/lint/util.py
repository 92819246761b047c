"""Small helpers shared by the linter: "did you mean", expression walking."""

from __future__ import annotations

import difflib
from contextlib import contextmanager
from contextvars import ContextVar
from itertools import islice
from typing import Any, Collection, Iterable, Iterator

from etrobo_dsl.catalog import Primitive
from etrobo_dsl.diagnostics import Fix
from etrobo_dsl.ir import Binary, Call, Expr, Name, Span, Unary


#: candidate comparisons one file's lint may spend on "did you mean" hints. Each unknown
#: name is compared with every name it could have meant, so a file with thousands of
#: wrong state names in a machine of thousands of states would cost findings x states
#: difflib runs (minutes at 1 MB). Past the budget the hints are left out; a real
#: strategy (tens of states, a few findings) spends a few hundred comparisons.
SUGGEST_BUDGET = 50_000

#: most names a hint lists when no candidate is close ("states: a, b, ...")
MAX_LISTED = 12

#: comparisons left in the current lint run; ``None`` outside one (no limit)
_budget: ContextVar[list[int] | None] = ContextVar("suggest_budget", default=None)

#: difflib's cutoff below; ratio = 2*matches/(len(a)+len(b)) <= 2*min/(len(a)+len(b))
_CUTOFF = 0.6


@contextmanager
def suggestion_budget(comparisons: int = SUGGEST_BUDGET) -> Iterator[None]:
    """Bound the "did you mean" work done inside the block (one file's rules)."""
    token = _budget.set([comparisons])
    try:
        yield
    finally:
        _budget.reset(token)


def suggest(word: str, candidates: Iterable[str]) -> str | None:
    """The closest candidate to ``word`` (difflib), or ``None``.

    Candidates whose length alone rules out the cutoff are skipped before difflib, and
    inside :func:`suggestion_budget` a search that would overspend it finds nothing."""
    pool_in = candidates if isinstance(candidates, Collection) else list(candidates)
    left = _budget.get()
    if left is not None:  # charged before touching the names, so even copying stays bounded
        if len(pool_in) > left[0]:
            left[0] = 0  # spent: later searches in this file find nothing either
            return None
        left[0] -= len(pool_in)
    unique = dict.fromkeys(pool_in)
    n = len(word)
    pool = [c for c in unique if c != word and 2 * min(n, len(c)) >= _CUTOFF * (n + len(c))]
    close = difflib.get_close_matches(word, pool, n=1, cutoff=_CUTOFF)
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
    names = candidates if isinstance(candidates, Collection) else list(candidates)
    hint, best = did_you_mean(word, names)
    fixes = (Fix(where, best),) if best and where else ()
    if hint is None and listing is not None and names:
        shown = ", ".join(islice(names, MAX_LISTED))
        more = len(names) - MAX_LISTED
        hint = f"{listing}: {shown}" + (f" ... ({more} more)" if more > 0 else "")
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


def given_args(prim: Primitive, call: Call) -> list[str]:
    """Parameter names ``call`` gives: named ones, and positional ones by position."""
    out: list[str] = []
    for i, arg in enumerate(call.args):
        if arg.name is not None:
            out.append(arg.name)
        elif i < len(prim.params):
            out.append(prim.params[i].name)
    return out
