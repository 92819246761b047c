"""Keep comments through ``etrobo-dsl fmt``.

The IR has no comments, so the formatter puts them back by line numbers: every
canonical output line knows the source line of the node it came from
(:func:`etrobo_dsl.lang.writer_etr.lines`).

* a comment alone on its line goes just before the first output line whose source
  line is below it (so it stays above the statement it described);
* a comment after code goes at the end of the first output line made from that
  source line;
* comments left over at the end stay at the end.

Running the formatter on its own output changes nothing (a test checks this).
"""

from __future__ import annotations

import re
from typing import NamedTuple

from etrobo_dsl import ir
from etrobo_dsl.lang.writer_etr import Line, lines


class Comment(NamedTuple):
    line: int
    text: str  # from '#' on, trailing blanks removed
    own_line: bool  # nothing but blanks before it
    column: int = 1


def split_code(line: str) -> tuple[str, str | None]:
    """``(code, comment)`` of one source line; a ``#`` inside a string is not a comment."""
    in_string = False
    i = 0
    while i < len(line):
        ch = line[i]
        if in_string:
            if ch == "\\":
                i += 1
            elif ch == '"':
                in_string = False
        elif ch == '"':
            in_string = True
        elif ch == "#":
            return line[:i], line[i:].rstrip()
        i += 1
    return line, None


def scan(text: str) -> tuple[list[Comment], list[str]]:
    """All comments of ``text`` and the code part of each line."""
    comments: list[Comment] = []
    code_lines: list[str] = []
    for number, raw in enumerate(text.split("\n"), start=1):
        code, comment = split_code(raw)
        code_lines.append(code)
        if comment is not None:
            comments.append(Comment(number, comment, not code.strip(), len(code) + 1))
    return comments, code_lines


def _resolve(line: Line, code_lines: list[str]) -> tuple[int | None, int]:
    """Source line and column of an output line, searching for statements without a node."""
    if line.source_line is not None or line.search is None:
        return line.source_line, line.source_column
    word, first, last = line.search
    pattern = re.compile(r"\s*" + re.escape(word) + r"(\s|$)")
    for number in range(max(first, 1), min(last, len(code_lines)) + 1):
        code = code_lines[number - 1]
        if pattern.match(code):
            return number, len(code) - len(code.lstrip()) + 1
    return None, 0


def format_with_comments(strategy: ir.Strategy, source: str) -> str:
    """The canonical text of ``strategy`` with the comments of ``source`` in place."""
    comments, code_lines = scan(source)
    out_lines = [(ln.text, *_resolve(ln, code_lines)) for ln in lines(strategy)]
    by_source: dict[int, list[int]] = {}
    for index, (_text, src, _col) in enumerate(out_lines):
        if src is not None:
            by_source.setdefault(src, []).append(index)
    # a comment after code goes with the last statement that starts before it
    trailing: dict[int, list[str]] = {}
    pending: list[Comment] = []
    for c in comments:
        candidates = by_source.get(c.line, []) if not c.own_line else []
        if not candidates:
            pending.append(c)  # travels like a comment on its own line
            continue
        before = [i for i in candidates if out_lines[i][2] < c.column] or candidates[:1]
        trailing.setdefault(max(before, key=lambda i: out_lines[i][2]), []).append(c.text)
    out: list[str] = []
    p = 0
    for index, (text, src, _col) in enumerate(out_lines):
        if src is not None:
            indent = len(text) - len(text.lstrip(" "))
            if text.strip().startswith("}"):
                indent += 2  # a comment at the end of a block stays inside it
            while p < len(pending) and pending[p].line < src:
                out.append(" " * indent + pending[p].text)
                p += 1
        if index in trailing:
            text = "  ".join([text, *trailing[index]])
        out.append(text)
    out.extend(c.text for c in pending[p:])
    return "\n".join(out) + "\n"
