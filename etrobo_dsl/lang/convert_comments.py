"""Carry comments across ``etrobo-dsl convert`` (``.etr`` ⇄ YAML, either way).

The IR holds no comments, so they travel by position, as in ``fmt``
(:mod:`etrobo_dsl.lang.comments`): every output line of either writer knows the
source position of the IR node it came from (``writer_etr.lines``,
``writer_yaml.lines``), and each source comment is attached to a node:

* a comment after code on its line goes to the end of the output line of the node
  that starts last before it on that line (so ``# etrobo: ignore[...]`` stays on the
  line of the element it suppresses); when no node starts on that line (YAML's
  ``goto: x``, ``.etr``'s closing ``}``) it goes with the nearest node above;
* a comment on its own line goes above the output line of the first node below it
  (header comments thus stay at the top); one below every node goes at the end.

Unlike ``fmt``, the other syntax may order things differently from the source, so a
comment follows its node, not its place in the text. YAML comments are found as the
``#``s outside every token of the YAML scanner, so a ``#`` inside a scalar is never
taken for one.
"""

from __future__ import annotations

import re
from typing import Iterable

import yaml

from etrobo_dsl import ir
from etrobo_dsl.lang.comments import Comment, scan
from etrobo_dsl.lang.writer_etr import Line

_BLOCK_HEADER = re.compile(r"[|>][-+0-9]*")
#: characters a YAML comment may not hold (the YAML reader's own rule)
_YAML_UNPRINTABLE = yaml.reader.Reader.NON_PRINTABLE


def scan_yaml(text: str) -> tuple[list[Comment], list[str]]:
    """All comments of YAML ``text`` (already known to load) and the code part of each line."""
    rows = text.split("\n")
    covered: list[list[tuple[int, int]]] = [[] for _ in rows]  # 0-based [start, end) columns
    if "#" in text:
        for token in yaml.scan(text, Loader=yaml.SafeLoader):
            start, end = token.start_mark, token.end_mark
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
    for number in range(max(first, 1), min(last, len(code_lines)) + 1):
        code = code_lines[number - 1]
        if pattern.match(code):
            return number, len(code) - len(code.lstrip()) + 1
    return None, 0


def _top_level_word(line: Line, root: int) -> str | None:
    """The key of a line that stands for a key of the strategy mapping itself."""
    if line.search is not None and line.source_line is None and line.search[1] == root \
            and not line.text.startswith(" "):
        return line.search[0]
    if line.source_line == root and line.text.startswith("strategy"):
        return "strategy"
    return None


def _clean(text: str, target: str) -> str:
    """A comment's text safe in the target syntax (YAML refuses some raw characters)."""
    return _YAML_UNPRINTABLE.sub("?", text) if target == "yaml" else text


def place_comments(out: Iterable[Line], comments: list[Comment], code_lines: list[str],
                   source_syntax: str, target: str, root: int = 1) -> str:
    """The text of ``out`` (lines of the ``target`` writer) with ``comments`` attached to
    the nodes they belong to; ``code_lines`` are the source's lines without comments,
    ``root`` the strategy's first source line (own-line comments above it stay on top)."""
    rows: list[tuple[str, int | None, int]] = []
    for line in out:
        src, col = _resolve(line, code_lines, source_syntax, root)
        if source_syntax == "yaml" and line.text.strip() == "}":
            src = None  # a .etr block's closing brace stands for no YAML node
        rows.append((line.text, src, col))
    anchors = sorted((src, col, i) for i, (_t, src, col) in enumerate(rows) if src is not None)
    above: dict[int, list[str]] = {}
    after: dict[int, list[str]] = {}
    tail: list[str] = []
    head: list[str] = []
    for c in comments:
        text = _clean(c.text, target)
        if c.own_line and c.line < root:
            head.append(text)
            continue
        if not c.own_line:
            same = [a for a in anchors if a[0] == c.line]
            before = [a for a in same if a[1] < c.column] or same[:1]
            if not before:  # nothing starts on this line: the node it is inside of
                before = [a for a in anchors if a[0] < c.line]
            if before:
                after.setdefault(max(before)[2], []).append(text)
                continue
        below = [a for a in anchors if a[0] > c.line]
        if below:
            above.setdefault(min(below)[2], []).append(text)
        else:
            tail.append(text)
    result: list[str] = head
    for i, (text, _src, _col) in enumerate(rows):
        indent = " " * (len(text) - len(text.lstrip(" ")))
        result.extend(indent + t for t in above.get(i, ()))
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
    return place_comments(out, comments, code_lines, source_syntax, target, root)
