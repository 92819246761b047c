"""Explained narrow windows: ``# etrobo: narrow[NAME] REASON`` on a literal's line.

Some items cannot have the knife-edge margin, whatever the strategy does (a detector
length bounded by what the course puts under the sensor). The comment on the line of
such a literal says so, in the form of the linter's ``# etrobo: ignore[CODES]``::

    on t_junction(length=10 mm) if distance >= 150 mm -> back  # etrobo: narrow[length] the crossbar is 15-20 mm of black

``NAME`` picks the literal on that line: the argument it is given to (``length``), the
reading it is compared with (``distance`` in ``distance >= 150 mm``), ``timeout`` for a
state's timeout, or a param's name on its declaration line. The report still measures
the item and prints its window, but shows it as narrow (explained) instead of
knife-edge, and ``--strict`` passes it; an explanation on an item whose margin reaches
the threshold is stale (a warning in the report), and so is one that names nothing on
its line. Both syntaxes use ``#`` comments: :func:`etrobo_dsl.lang.directives.directives`
finds them, as it finds the linter's ``# etrobo: ignore[...]``.
"""

from __future__ import annotations

import dataclasses
import re
from dataclasses import dataclass
from typing import Any, Iterator, Sequence

from etrobo_dsl.ir import Arg, Binary, Call, Name, Number, Strategy, Timeout, Unary
from etrobo_dsl.lang.directives import directives

#: the comment; the reason is the rest of the comment (a leading dash or colon is dropped)
_COMMENT = re.compile(r"#\s*etrobo:\s*narrow\b(?:\[([^\]]*)\])?(.*)$")
_LEAD = " \t:-\u2013\u2014"
FORM = "# etrobo: narrow[NAME] REASON"
_COMPARE = ("<", "<=", ">", ">=", "==", "!=")


@dataclass(frozen=True)
class Explanation:
    line: int
    names: tuple[str, ...]
    reason: str


def find_explanations(source: str, path: str = "") -> tuple[list[Explanation], list[str]]:
    """Every well-formed explanation of ``source`` and a warning for each malformed one
    (located ``PATH:LINE``, or ``line LINE`` without a path)."""
    found: list[Explanation] = []
    bad: list[str] = []
    for number, m in directives(source, _COMMENT):  # at most one a line: the reason runs to its end
        names = tuple(n.strip() for n in (m.group(1) or "").split(",") if n.strip())
        reason = m.group(2).strip().lstrip(_LEAD).strip()
        if not names or not reason:
            missing = "the literal's NAME" if not names else "a reason"
            bad.append(f"{_at(path, number)}: '# etrobo: narrow' without {missing} (expected '{FORM}')")
            continue
        found.append(Explanation(number, names, reason))
    return found, bad


def _named(node: Any, name: str | None) -> Iterator[tuple[Number, str | None]]:
    """(literal, the name it is known by) of every literal under ``node``."""
    if isinstance(node, Number):
        yield node, name
    elif isinstance(node, Unary):
        yield from _named(node.operand, name)
    elif isinstance(node, Arg):
        yield from _named(node.value, node.name or name)
    elif isinstance(node, Binary) and node.op in _COMPARE:
        for side, other in ((node.left, node.right), (node.right, node.left)):
            reading = other.id if isinstance(other, Name) else other.func if isinstance(other, Call) else name
            yield from _named(side, reading)
    elif isinstance(node, Timeout):
        yield from _named(node.after, "timeout")
    elif isinstance(node, (tuple, list)):
        for x in node:
            yield from _named(x, name)
    elif dataclasses.is_dataclass(node) and not isinstance(node, type):
        for f in dataclasses.fields(node):
            if f.name not in ("span", "initial_span"):
                yield from _named(getattr(node, f.name), name)


def literal_names(strategy: Strategy) -> dict[tuple[int, int], str]:
    """(line, column) of each literal of the plan and the machines -> its name."""
    out: dict[tuple[int, int], str] = {}
    for number, name in _named((strategy.plan, strategy.machines), None):
        if number.span is not None and name:
            out[(number.span.line, number.span.column)] = name
    return out


def _at(path: str, line: int) -> str:
    return f"{path}:{line}" if path else f"line {line}"


def explain(strategy: Strategy, source: str, items: Sequence[Any],
            path: str = "") -> tuple[dict[str, str], list[str]]:
    """(item name -> reason, warnings): the explained items among ``items`` (params and
    literals; see :func:`etrobo_dsl.trials.robustness.collect_items`) and a warning for
    every malformed explanation or one that names no literal or param on its line."""
    found, warnings = find_explanations(source, path)
    names = literal_names(strategy)
    by_line: dict[int, list[tuple[str, str]]] = {}  # line -> (its name, item name)
    for line_col, name in names.items():
        by_line.setdefault(line_col[0], []).append((name, ""))
    for p in strategy.params:
        # the param's line or its value's (in YAML, the key and the value: lines)
        lines = {s.line for s in (p.span, getattr(p.default, "span", None)) if s is not None}
        for line in lines:
            by_line.setdefault(line, []).append((p.name, p.name))
    item_of = {(it.span.line, it.span.column): it.name for it in items
               if it.kind == "literal" and it.span is not None}
    params = {it.name for it in items if it.kind == "param"}
    explained: dict[str, str] = {}
    for ex in found:
        here = by_line.get(ex.line, [])
        for wanted in ex.names:
            if not any(name == wanted for name, _ in here):
                known = ", ".join(sorted({n for n, _ in here})) or "none"
                warnings.append(f"{_at(path, ex.line)}: '# etrobo: narrow[{wanted}]' names no literal or param "
                                f"on its line (names here: {known})")
        for (line, col), name in names.items():
            if line == ex.line and name in ex.names and (line, col) in item_of:
                explained[item_of[(line, col)]] = ex.reason
        for name, param in here:
            if param and name in ex.names and param in params:
                explained[param] = ex.reason
    return explained, warnings


def _marked(strategy: Strategy, source: str) -> list[tuple[str, list[int], list[str]]]:
    """(comment text, indexes of the literals it marks, params it marks) of each
    explanation of ``source``; a literal's index is its place in walk order."""
    lines = source.splitlines()
    spans = [n.span for n, name in _named((strategy.plan, strategy.machines), None)]
    names = [name for _, name in _named((strategy.plan, strategy.machines), None)]
    found, _ = find_explanations(source)
    out = []
    for ex in found:
        m = _COMMENT.search(lines[ex.line - 1])
        assert m is not None
        marks = [i for i, (s, name) in enumerate(zip(spans, names))
                 if s is not None and s.line == ex.line and name in ex.names]
        params = [p.name for p in strategy.params if p.name in ex.names and ex.line in
                  {s.line for s in (p.span, getattr(p.default, "span", None)) if s is not None}]
        out.append((m.group(0), marks, params))
    return out


def keep_explanations(strategy: Strategy, source: str, text: str, out: Strategy) -> str:
    """``text`` (``strategy`` converted to the other syntax, loaded as ``out``) with each
    ``# etrobo: narrow[...]`` comment of ``source`` moved onto the line of the literal
    (or param) it marks: the converter places a trailing comment by node, which in YAML
    may be another line of the node than the literal's."""
    rows = text.split("\n")
    out_spans = [n.span for n, _ in _named((out.plan, out.machines), None)]
    out_params = {p.name: p.span.line for p in out.params if p.span is not None}
    for comment, marks, params in _marked(strategy, source):
        lines = {out_spans[i].line for i in marks if i < len(out_spans) and out_spans[i] is not None}
        lines |= {out_params[p] for p in params if p in out_params}
        at = next((i for i, row in enumerate(rows, 1) if comment in row), None)
        if at is None or not lines or at in lines:
            continue
        row = rows[at - 1]
        rows[at - 1] = row[:row.index(comment)].rstrip()
        target = min(lines)
        rows[target - 1] = f"{rows[target - 1].rstrip()}  {comment}"
        if not rows[at - 1].strip():
            del rows[at - 1]
    return "\n".join(rows)
