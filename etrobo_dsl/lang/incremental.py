""".etr loading that re-parses only the top-level statements an edit touched.

The language server loads a document again after every change; a 2,000-state file
takes about 0.2 s to parse whole. :class:`IncrementalLoader` keeps the parsed pieces
of the document's last version and, for the next one:

1. cuts the text into *chunks* at lines that start (in column 1, outside any ``{}``
   block, string or comment) with a statement keyword such as ``machine`` or ``plan``;
2. parses each chunk it has not seen at that line (grammar start symbol
   ``items_start``: a run of top-level statements) and reuses the others;
3. hands all statements to the same callback that builds the strategy after a whole
   parse (:meth:`~etrobo_dsl.lang.transformer.IRBuilder.start`).

The answer is always :func:`etrobo_dsl.lang.load_text`'s: when a chunk has a syntax
error (error recovery can carry a mistake across statements), the first chunk does
not open with ``strategy``, or a later one does, the whole text is parsed as before.
Why a clean split gives the whole parse: each chunk begins with a keyword that the
LALR tables accept after any complete statement, so the contextual lexer reads the
same tokens, and the grammar is unambiguous, so a run of complete statements parses
only one way (``tests/lang/test_incremental.py`` compares both on many edits).
"""

from __future__ import annotations

import gc
import re
from typing import Any

from etrobo_dsl.diagnostics import Diagnostic
from etrobo_dsl.lang import LoadResult, load_text
from etrobo_dsl.lang.items import Item
from etrobo_dsl.lang.limits import MAX_INPUT_BYTES

#: statement keywords a chunk may start with (`req` is left out: it belongs to the
#: statement before it; `strategy` too: it must be the file's first statement)
SPLIT_KEYWORDS = ("machine", "plan", "param", "profile", "calibration", "robot", "course",
                  "target")
# strings and comments are matched whole, so a brace or keyword inside them is not seen
_SCAN = re.compile(r'"(?:[^"\\\n]|\\.)*"|#[^\n]*|[{}]|^(?:' + "|".join(SPLIT_KEYWORDS) + r")\b",
                   re.M)

#: a chunk: (its top-level statements, the builder's findings about them)
Chunk = tuple[list[Any], tuple[Diagnostic, ...]]


def chunk_starts(text: str) -> list[int]:
    """Offsets where a chunk starts: 0, then every line that opens with a statement
    keyword at brace depth 0."""
    starts = [0]
    depth = 0
    for m in _SCAN.finditer(text):
        c = text[m.start()]
        if c == "{":
            depth += 1
        elif c == "}":
            depth -= 1
        elif c != '"' and c != "#" and depth == 0 and m.start() > 0:
            starts.append(m.start())
    return starts


class IncrementalLoader:
    """Loads successive versions of one ``.etr`` document (one loader per document)."""

    def __init__(self) -> None:
        #: (path, first line, chunk text) -> its parse, for the last version that loaded
        self._chunks: dict[tuple[str, int, str], Chunk] = {}
        self.reparsed = 0  # chunks parsed by the last load (the tests watch it)

    def load(self, text: str, path: str) -> LoadResult:
        """What ``load_text(text, path)`` returns, reusing the last version's chunks."""
        if not path.lower().endswith(".etr") or len(text) > MAX_INPUT_BYTES:
            return load_text(text, path)
        paused = gc.isenabled()
        if paused:
            gc.disable()  # as load_text: many small objects, no cycles
        try:
            result = self._load(text, path)
        finally:
            if paused:
                gc.enable()
        return result if result is not None else load_text(text, path)

    def _load(self, text: str, path: str) -> LoadResult | None:
        from etrobo_dsl.lang.parser import build_strategy, parse_full

        starts = chunk_starts(text)
        old, new = self._chunks, {}
        self._chunks = new
        self.reparsed = 0
        items: list[Any] = []
        diags: list[Diagnostic] = []
        line = 1
        for k, begin in enumerate(starts):
            end = starts[k + 1] if k + 1 < len(starts) else len(text)
            piece = text[begin:end]
            key = (path, line, piece)
            chunk = old.get(key)
            if chunk is None:
                node, found = parse_full(piece, "items_start", path, line, 1)
                if node is None:
                    # a syntax error: the whole parse reports it; the chunks of the last
                    # version that loaded are kept for the version that mends it
                    self._chunks = old
                    return None
                chunk = (node, tuple(found))
                self.reparsed += 1
            new[key] = chunk
            items += chunk[0]
            diags += chunk[1]
            line += piece.count("\n")
        heads = [i for i, x in enumerate(items) if isinstance(x, Item) and x.kind == "strategy"]
        if heads != [0]:
            self._chunks = old
            return None  # no `strategy` first, or a second one: the whole parse says so
        strategy, more = build_strategy(items, path)
        return LoadResult(strategy, tuple(diags) + tuple(more), text, path, "etr")


__all__ = ["IncrementalLoader", "SPLIT_KEYWORDS", "chunk_starts"]
