""".etr loading that re-parses only the top-level statements an edit touched.

The language server loads a document again after every change; a 2,000-state file
takes about 0.2 s to parse whole. :class:`IncrementalLoader` keeps the parsed pieces
of the document's last version and, for the next one:

1. cuts the text into *chunks* at lines that start (in column 1, outside any ``{}``
   block, string or comment) with a statement keyword such as ``machine`` or ``plan``;
2. parses each chunk whose text it has not seen (grammar start symbol ``items_start``:
   a run of top-level statements) and reuses the others; a chunk that now starts on
   another line (a line was added or removed above it) is moved there: the parse
   recorded every span it made, and each moves by the same number of lines (columns
   stay: a chunk starts in column 1). A chunk the parse had findings about is parsed
   again when it moves, as a message may quote a line number;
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
from etrobo_dsl.ir import Span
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


class Chunk:
    """One parsed chunk: its top-level statements, the builder's findings about them,
    every span the parse made and the line the chunk starts on (they are at)."""

    __slots__ = ("items", "found", "spans", "line")

    def __init__(self, items: list[Any], found: tuple[Diagnostic, ...], spans: list[Span],
                 line: int) -> None:
        self.items, self.found, self.spans, self.line = items, found, spans, line

    def move_to(self, line: int) -> None:
        """Put the chunk's statements on ``line`` onwards: every span moves by the same
        number of lines; columns stay, as a chunk always starts in column 1."""
        by = line - self.line
        if by:
            set_line, set_end = _SET_LINE, _SET_END_LINE
            for s in self.spans:
                set_line(s, s.line + by)
                set_end(s, s.end_line + by)
            self.line = line


# spans are frozen for everyone else; the loader owns the spans of its chunks and moves
# them in place through the slot descriptors (one pass over a chunk's spans)
_SET_LINE = Span.__dict__["line"].__set__
_SET_END_LINE = Span.__dict__["end_line"].__set__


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
    """Loads successive versions of one ``.etr`` document (one loader per document).

    The strategy a load returns shares its statements with the loader's chunks: the
    next load may move their spans to other lines, so only the newest version's
    strategy holds the right positions (the language server keeps only that one)."""

    def __init__(self) -> None:
        #: chunk text -> its parses in the last version that loaded (one per occurrence)
        self._chunks: dict[str, list[Chunk]] = {}
        self._path = ""
        self.reparsed = 0  # chunks parsed by the last load (the tests watch it)
        self.moved = 0  # chunks the last load reused on other lines

    def load(self, text: str, path: str) -> LoadResult:
        """What ``load_text(text, path)`` returns, reusing the last version's chunks."""
        if not path.lower().endswith(".etr") or len(text) > MAX_INPUT_BYTES:
            return load_text(text, path)
        if path != self._path:  # the spans name the file
            self._chunks, self._path = {}, path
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
        old = self._chunks
        taken: set[int] = set()
        placed: list[tuple[Chunk, int, str]] = []
        self.reparsed = self.moved = 0
        line = 1
        for k, begin in enumerate(starts):
            end = starts[k + 1] if k + 1 < len(starts) else len(text)
            piece = text[begin:end]
            chunk = _reusable(old.get(piece), line, taken)
            if chunk is None:
                spans: list[Span] = []
                node, found = parse_full(piece, "items_start", path, line, 1, spans=spans)
                if node is None:
                    # a syntax error: the whole parse reports it; the chunks of the last
                    # version that loaded are kept (unmoved) for the version that mends it
                    return None
                chunk = Chunk(node, tuple(found), spans, line)
                self.reparsed += 1
            else:
                taken.add(id(chunk))
            placed.append((chunk, line, piece))
            line += piece.count("\n")
        items: list[Any] = [x for chunk, _, _ in placed for x in chunk.items]
        heads = [i for i, x in enumerate(items) if isinstance(x, Item) and x.kind == "strategy"]
        if heads != [0]:
            return None  # no `strategy` first, or a second one: the whole parse says so
        new: dict[str, list[Chunk]] = {}
        diags: list[Diagnostic] = []
        for chunk, at, piece in placed:
            if chunk.line != at:
                chunk.move_to(at)
                self.moved += 1
            new.setdefault(piece, []).append(chunk)
            diags += chunk.found
        self._chunks = new
        strategy, more = build_strategy(items, path)
        return LoadResult(strategy, tuple(diags) + tuple(more), text, path, "etr")


def _reusable(candidates: list[Chunk] | None, line: int, taken: set[int]) -> Chunk | None:
    """The last version's parse of this chunk text to use at ``line``: the one on that
    line if there is one, else any not used yet. A chunk with findings stays on its
    line (a message may quote a line number)."""
    if not candidates:
        return None
    best = None
    for c in candidates:
        if id(c) in taken:
            continue
        if c.line == line:
            return c
        if best is None and not c.found:
            best = c
    return best


__all__ = ["IncrementalLoader", "SPLIT_KEYWORDS", "chunk_starts"]
