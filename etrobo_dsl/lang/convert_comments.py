"""Carry comments across ``etrobo-dsl convert`` (``.etr`` ⇄ YAML, either way).

The IR holds no comments, so they travel by position, as in ``fmt``
(:mod:`etrobo_dsl.lang.comments`): every output line of either writer knows the
source position of the IR node it came from (``writer_etr.lines``,
``writer_yaml.lines``), and each source comment is attached to a node:

* a comment after code on its line goes to the end of the output line of the node
  that starts last before it on that line (so ``# etrobo: ignore[...]`` stays on the
  line of the element it suppresses; ``cli/cmd_convert`` then checks that with the
  linter); when no node starts on that line (YAML's ``goto: x``, ``.etr``'s closing
  ``}``) it goes with the nearest node above (after a YAML header such as
  ``states:``, with what follows);
* a comment on its own line goes above the output line of the first node below it
  (header comments thus stay at the top); one that ends a block (``}`` or a dedent
  follows) stays at the end of that block; one above a YAML key that is only part of
  a statement in ``.etr`` (``budget:`` of a ``run``, ``goto:``) goes above that
  statement; one below every node goes at the end.

Unlike ``fmt``, the other syntax may order things differently from the source, so a
comment follows its node, not its place in the text. YAML comments are found as the
``#``s outside every token of the YAML scanner, so a ``#`` inside a scalar is never
taken for one.
"""

from __future__ import annotations

import re
from bisect import bisect_left, bisect_right
from typing import Iterable

import yaml

from etrobo_dsl import ir
from etrobo_dsl.lang.comments import Comment, scan
from etrobo_dsl.lang.writer_etr import Line

_BLOCK_HEADER = re.compile(r"[|>][-+0-9]*")
#: characters a YAML comment may not hold (the YAML reader's own rule)
_YAML_UNPRINTABLE = yaml.reader.Reader.NON_PRINTABLE
#: what YAML takes for a line break (its marks count lines by these)
_YAML_BREAKS = re.compile("\r\n|[\r\n\x85\u2028\u2029]")
#: libyaml's scanner when present (same tokens and marks as the Python one, tested)
_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


def scan_yaml(text: str) -> tuple[list[Comment], list[str]]:
    """All comments of YAML ``text`` (already known to load) and the code part of each line."""
    rows = _YAML_BREAKS.split(text)
    covered: list[list[tuple[int, int]]] = [[] for _ in rows]  # 0-based [start, end) columns
    if "#" in text:
        for token in yaml.scan(text, Loader=_LOADER):
            start, end = token.start_mark, token.end_mark
            if start.line >= len(rows):
                continue  # libyaml's closing tokens may sit on a line after the text's last
            if isinstance(token, yaml.ScalarToken) and token.style in ("|", ">"):
                # a block scalar's own header line may end in a comment: cover the
                # indicator only there, the content lines below in full
                header = _BLOCK_HEADER.match(rows[start.line], start.column)
                covered[start.line].append((start.column, header.end() if header else start.column + 1))
                for number in range(start.line + 1, min(end.line, len(rows) - 1) + 1):
                    covered[number].append((0, len(rows[number]) if number < end.line else end.column))
                continue
            if start.line == end.line:
                covered[start.line].append((start.column, end.column))
                continue
            covered[start.line].append((start.column, len(rows[start.line])))
            for number in range(start.line + 1, end.line):
                covered[number].append((0, len(rows[number])))
            if end.line < len(rows):
                covered[end.line].append((0, end.column))
    comments: list[Comment] = []
    code_lines: list[str] = []
    for number, row in enumerate(rows):
        at = _comment_column(row, covered[number])
        code_lines.append(row if at is None else row[:at])
        if at is not None:
            comments.append(Comment(number + 1, row[at:].rstrip(), not row[:at].strip(), at + 1))
    return comments, code_lines


def _comment_column(row: str, covered: list[tuple[int, int]]) -> int | None:
    """0-based column of the ``#`` that starts a comment on ``row``, if any."""
    at = row.find("#")
    while at >= 0:
        inside = any(a <= at < b for a, b in covered)
        if not inside and (at == 0 or row[at - 1] in " \t"):
            return at
        at = row.find("#", at + 1)
    return None


def _pattern(word: str, syntax: str) -> re.Pattern[str]:
    """A statement starting with ``word``: ``word ...`` in .etr, ``[- ]word:`` in YAML."""
    if syntax == "yaml":
        return re.compile(r"\s*(?:-\s+)?" + re.escape(word) + r"\s*:")
    return re.compile(r"\s*" + re.escape(word) + r"(\s|$)")


def _resolve(line: Line, code_lines: list[str], syntax: str, root: int) -> tuple[int | None, int]:
    """Source line and column of an output line (searching for statements without a node).

    ``root`` is the strategy's first source line. YAML keys of the strategy itself may
    come in any order, so those (``strategy:``, ``req:``, ...) are looked for among
    the unindented lines of the whole file.
    """
    if syntax == "yaml":
        word = _top_level_word(line, root)
        if word is not None:
            pattern = re.compile(re.escape(word) + r"\s*:")
            return next(((n, 1) for n, code in enumerate(code_lines, 1) if pattern.match(code)),
                        (None, 0))
    if line.source_line is not None or line.search is None:
        return line.source_line, line.source_column
    word, first, last = line.search
    pattern = _pattern(word, syntax)
    if syntax == "yaml":
        return _yaml_key(pattern, first, code_lines)
    for number in range(max(first, 1), min(last, len(code_lines)) + 1):
        code = code_lines[number - 1]
        if pattern.match(code):
            return number, len(code) - len(code.lstrip()) + 1
    return None, 0


def _yaml_key(pattern: re.Pattern[str], first: int, code_lines: list[str]) -> tuple[int | None, int]:
    """The owner's own key (``req:`` of a state, not of one of its transitions): the
    least indented match inside the owner's block, which starts at line ``first``."""
    if not 1 <= first <= len(code_lines):
        return None, 0
    base = _indent(code_lines[first - 1])
    best: tuple[int, int] | None = None
    for number in range(first + 1, len(code_lines) + 1):
        code = code_lines[number - 1]
        if not code.strip():
            continue
        if _indent(code) <= base:
            break  # the end of the owner's block
        if pattern.match(code) and (best is None or _indent(code) < best[1] - 1):
            best = (number, _indent(code) + 1)
    return best if best is not None else (None, 0)


def _top_level_word(line: Line, root: int) -> str | None:
    """The key of a line that stands for a key of the strategy mapping itself."""
    if line.search is not None and line.source_line is None and line.search[1] == root \
            and not line.text.startswith(" "):
        return line.search[0]
    if line.source_line == root and line.text.startswith("strategy"):
        return "strategy"
    return None


def _clean(text: str, target: str) -> str:
    """A comment's text safe in the target syntax: YAML refuses some raw characters and
    ends a line (so the comment) at CR, U+0085, U+2028 and U+2029."""
    return _YAML_BREAKS.sub("?", _YAML_UNPRINTABLE.sub("?", text)) if target == "yaml" else text


def _blocks(s: ir.Strategy) -> list[tuple[ir.Span, bool]]:
    """Spans of the nodes that hold statements of their own (a comment may end one),
    sorted, each with whether it is a YAML list item (a plan section)."""
    nodes: list[tuple[object, bool]] = [(s.calibration, False)]
    nodes += [(i, True) for i in s.plan if isinstance(i, ir.Section)]
    for m in s.machines:
        nodes.append((m, False))
        nodes += [(st, False) for st in m.states if not st.final]
    found = [(n.span, item) for n, item in nodes if getattr(n, "span", None) is not None]  # type: ignore[attr-defined]
    return sorted(found, key=lambda b: (b[0].line, b[0].column))


def _indent(text: str) -> int:
    return len(text) - len(text.lstrip(" "))


def _closing(c: Comment, blocks: list[tuple[ir.Span, bool]], code_lines: list[str],
             syntax: str) -> ir.Span | None:
    """The block an own-line comment ends (the code after it is ``}`` in .etr, or less
    indented in YAML): the comment stays at the end of that block, not above what follows."""
    nxt = next((code_lines[n] for n in range(c.line, len(code_lines)) if code_lines[n].strip()), None)
    indent = c.column - 1
    if nxt is None:  # the end of the file closes every YAML block
        if syntax == "etr" or indent == 0:
            return None
    elif not (nxt.lstrip().startswith("}") if syntax == "etr" else _indent(nxt) < indent):
        return None
    for span, item in reversed(blocks):  # the innermost block is the last to start
        if span.line >= c.line:
            continue
        if syntax == "etr":
            if c.line <= span.end_line:
                return span
            continue
        # YAML: inside while more indented than the key (a list item's keys line up
        # with its first key) and no code in between has closed the block
        limit = span.column - (2 if item else 1)
        if indent > limit and not any(code.strip() and _indent(code) <= limit
                                      for code in code_lines[span.line:c.line - 1]):
            return span
    return None


def _part_of(c: Comment, anchors: list[tuple[int, int, int]], lo: int, hi: int,
             code_lines: list[str]) -> int | None:
    """The output row of the statement a YAML own-line comment is inside of, when the key
    below it is part of that statement in the other syntax (``budget:`` of a ``run``,
    ``goto:``/``effect:`` of a transition, ``range:`` of a param): the row of the nearest
    node above, if that key is nested in it and holds no node of its own."""
    below = next((n for n in range(c.line + 1, len(code_lines) + 1) if code_lines[n - 1].strip()), None)
    if below is None or not lo or (hi < len(anchors) and anchors[hi][0] == below):
        return None  # a node starts right below: the comment is above it
    key = _indent(code_lines[below - 1])
    if key <= _indent(code_lines[anchors[lo - 1][0] - 1]):
        return None  # not nested in the node above
    if hi < len(anchors) and _indent(code_lines[anchors[hi][0] - 1]) > key:
        return None  # a header (`states:`) over the next node: above that node
    first = lo - 1
    while first and anchors[first - 1][0] == anchors[lo - 1][0]:
        first -= 1
    return min(anchors[first:lo], key=lambda a: (a[1], a[2]))[2]


def _block_end(rows: list[tuple[str, int | None, int]], start: int) -> int:
    """The row before which a block's last comment goes: after the rows of the block
    written at ``start`` (more indented than it), before trailing blank rows."""
    j = start + 1
    while j < len(rows) and (not rows[j][0].strip() or _indent(rows[j][0]) > _indent(rows[start][0])):
        j += 1
    while j - 1 > start and not rows[j - 1][0].strip():
        j -= 1
    return j


def place_comments(out: Iterable[Line], comments: list[Comment], code_lines: list[str],
                   source_syntax: str, target: str, root: int = 1,
                   blocks: list[tuple[ir.Span, bool]] | None = None) -> str:
    """The text of ``out`` (lines of the ``target`` writer) with ``comments`` attached to
    the nodes they belong to; ``code_lines`` are the source's lines without comments,
    ``root`` the strategy's first source line (own-line comments above it stay on top),
    ``blocks`` the spans of the nodes with a block (:func:`_blocks`)."""
    rows: list[tuple[str, int | None, int]] = []
    for line in out:
        src, col = _resolve(line, code_lines, source_syntax, root)
        if source_syntax == "yaml" and line.text.strip() == "}":
            src = None  # a .etr block's closing brace stands for no YAML node
        rows.append((line.text, src, col))
    anchors = sorted((src, col, i) for i, (_t, src, col) in enumerate(rows) if src is not None)
    above: dict[int, list[tuple[str, int | None]]] = {}  # (text, indent when not the row's)
    after: dict[int, list[str]] = {}
    row_of: dict[tuple[int, int], int] = {}
    for src, col, i in reversed(anchors):
        row_of[(src, col)] = i
    tail: list[str] = []
    head: list[str] = []
    keys = [a[0] for a in anchors]  # sorted source lines, for bisection
    for c in comments:
        text = _clean(c.text, target)
        if c.own_line and c.line < root:
            head.append(text)
            continue
        lo, hi = bisect_left(keys, c.line), bisect_right(keys, c.line)
        if not c.own_line:
            same = anchors[lo:hi]
            before = [a for a in same if a[1] < c.column] or same[:1]
            header = source_syntax == "yaml" and code_lines[c.line - 1].rstrip().endswith(":")
            if not before and lo and not header:  # nothing starts on this line: the node
                before = [anchors[lo - 1]]  # it is inside of (a header: what follows)
            if before:
                after.setdefault(max(before)[2], []).append(text)
                continue
        block = _closing(c, blocks or [], code_lines, source_syntax)
        start = row_of.get((block.line, block.column)) if block is not None else None
        part = _part_of(c, anchors, lo, hi, code_lines) if source_syntax == "yaml" else None
        if start is not None:
            indent = _indent(rows[start][0]) + 2
            above.setdefault(_block_end(rows, start), []).append((text, indent))
        elif part is not None:
            above.setdefault(part, []).append((text, None))
        elif hi < len(anchors):
            above.setdefault(anchors[hi][2], []).append((text, None))
        else:
            tail.append(text)
    result: list[str] = head
    for i, (text, _src, _col) in enumerate([*rows, ("", None, 0)]):
        result.extend(" " * (_indent(text) if at is None else at) + t for t, at in above.get(i, ()))
        if i < len(rows):
            result.append("  ".join([text, *after[i]]) if i in after else text)
    result.extend(tail)
    return "\n".join(result) + "\n"


def convert_with_comments(strategy: ir.Strategy, source: str, source_syntax: str, target: str) -> str:
    """``strategy`` written in ``target`` syntax with the comments of ``source`` carried over."""
    from etrobo_dsl.lang import writer_etr, writer_yaml

    if target == "yaml":
        writer_yaml.write_yaml(strategy)  # refuses (StrategyError) what YAML cannot hold
        out: Iterable[Line] = writer_yaml.lines(strategy)
    else:
        out = writer_etr.lines(strategy)
    comments, code_lines = scan_yaml(source) if source_syntax == "yaml" else scan(source)
    root = strategy.span.line if strategy.span is not None else 1
    return place_comments(out, comments, code_lines, source_syntax, target, root, _blocks(strategy))
