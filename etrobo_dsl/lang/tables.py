"""The LALR tables of ``grammar/etr.lark``, as plain data, cached between runs.

lark analyses the grammar (about 0.4 s, plus 0.1 s to import lark). The result we need
is plain data — the action table, each rule's length and how its children are
passed to its callback — so it is saved as JSON in the user's cache directory, keyed
by the grammar's hash, and later runs start without importing lark at all.

How children reach a callback reproduces lark's ``ExpandSingleChild`` and
``ChildFilterLALR`` (inlined ``_rules``, ``None`` for a missing ``[optional]``);
``tests/lang/test_etr.py`` checks the result against lark's own parser.
"""

from __future__ import annotations

import hashlib
import os
from dataclasses import dataclass
from typing import Any, Callable

from etrobo_dsl import cachefile
from etrobo_dsl.fileio import cache_dir as _user_cache_dir

#: bump when the cached layout or the builder's method names change
FORMAT = 2

#: one rule: (symbols, callback name or None (lark would build a tree), expand a single
#: child?, children to pass: [(index, inline its children?, Nones before it)], Nones after)
RuleSpec = tuple[int, "str | None", bool, "list[tuple[int, bool, int]] | None", int, str]


@dataclass
class Tables:
    """Everything the driver and the lexer need."""

    states: dict[int, dict[str, tuple[bool, int]]]
    rules: list[RuleSpec]
    start_states: dict[str, int]
    end_states: dict[str, int]
    keywords: dict[str, str]
    punct: dict[str, tuple[str, ...]]
    req_id: str
    patterns: dict[str, str | None]

    def to_json(self) -> dict[str, Any]:
        return {"states": {str(k): v for k, v in self.states.items()}, "rules": self.rules,
                "start_states": self.start_states, "end_states": self.end_states,
                "keywords": self.keywords, "punct": self.punct, "req_id": self.req_id,
                "patterns": self.patterns}

    @classmethod
    def from_json(cls, data: dict[str, Any]) -> "Tables":
        states = {int(k): {sym: (bool(a[0]), int(a[1])) for sym, a in row.items()}
                  for k, row in data["states"].items()}
        rules = [(int(r[0]), r[1], bool(r[2]), None if r[3] is None else [tuple(x) for x in r[3]],
                  int(r[4]), str(r[5])) for r in data["rules"]]
        return cls(states, rules, dict(data["start_states"]), dict(data["end_states"]),
                   dict(data["keywords"]), {k: tuple(v) for k, v in data["punct"].items()},
                   str(data["req_id"]), dict(data["patterns"]))  # type: ignore[arg-type]


def grammar_hash(grammar: str) -> str:
    """The cache key: the grammar text (with the builder's names), :data:`FORMAT` and the
    code that derives the tables from lark's (this module and the lexer's tables)."""
    return hashlib.sha256(f"{FORMAT}\n{_code()}\n{grammar}".encode("utf-8")).hexdigest()[:16]


_code_digest: str | None = None


def _code() -> str:
    global _code_digest
    if _code_digest is None:
        h = hashlib.sha256()
        here = os.path.dirname(os.path.abspath(__file__))
        for name in ("tables.py", "lexer.py"):
            try:
                with open(os.path.join(here, name), "rb") as fh:
                    h.update(fh.read())
            except OSError:  # no source beside the module (a frozen install)
                h.update(name.encode())
        _code_digest = h.hexdigest()
    return _code_digest


def cache_dir() -> str | None:
    """The user's own cache folder for etrobo-dsl, or ``None`` (no caching)."""
    folder = _user_cache_dir()
    return None if folder is None else str(folder)


#: a cache file larger than this is not read (the tables are about 80 KB)
MAX_CACHE_BYTES = 4 << 20


def _path(folder: str, key: str) -> str:
    return os.path.join(folder, f"etr-tables-{key}.json")


def load_cached(grammar: str) -> Tables | None:
    """The cached tables of ``grammar``, or ``None`` (then they are rebuilt) when the
    file is absent, not a regular file, too large, or fails any check: its header (the
    format, the key, the size and SHA-256 of the body) and then every table's shape and
    cross-references (:func:`check_tables`). A cache is never trusted."""
    folder = cache_dir()
    if folder is None:
        return None
    key = grammar_hash(grammar)
    body = cachefile.load(_path(folder, key), FORMAT, key, MAX_CACHE_BYTES)
    if body is None:
        return None
    try:
        return check_tables(Tables.from_json(body))
    except (ValueError, KeyError, TypeError, IndexError, AttributeError, RecursionError):
        return None  # damaged or foreign: rebuild


def save_cached(grammar: str, tables: Tables) -> None:
    folder = cache_dir()
    if folder is None:
        return
    key = grammar_hash(grammar)
    cachefile.save(_path(folder, key), FORMAT, key, tables.to_json())


def check_tables(t: Tables) -> Tables:
    """``t`` when its tables hang together, else :class:`ValueError`: every action names
    a known symbol and an existing state or rule, every child index is inside its rule,
    every keyword's terminal matches exactly that word, callbacks are plain names."""
    def need(ok: bool, what: str) -> None:
        if not ok:
            raise ValueError(f"parser tables: {what}")

    terminals = set(t.patterns)
    need(all(isinstance(k, str) and (v is None or isinstance(v, str)) for k, v in t.patterns.items()),
         "patterns")
    origins = set()
    for size, name, _expand1, include, append_none, origin in t.rules:
        need(size >= 0 and append_none >= 0 and isinstance(origin, str), "rule shape")
        need(name is None or (isinstance(name, str) and name.isidentifier() and not name.startswith("_")),
             "callback name")
        if include is not None:
            need(all(len(x) == 3 and 0 <= int(x[0]) < size and isinstance(x[1], bool)
                     and int(x[2]) >= 0 for x in include), "child index")
        origins.add(origin)
    symbols = terminals | origins | {"$END"}
    for row in t.states.values():
        for sym, (shift, arg) in row.items():
            need(sym in symbols, f"unknown symbol {sym!r}")
            need(arg in t.states if shift else 0 <= arg < len(t.rules), "action target")
    need(bool(t.start_states) and all(v in t.states for v in t.start_states.values())
         and all(v in t.states for v in t.end_states.values()), "start/end state")
    need(all(isinstance(w, str) and t.patterns.get(term) == w for w, term in t.keywords.items()),
         "keyword terminals")
    need(all(isinstance(c, str) and c in terminals for names in t.punct.values() for c in names),
         "punctuation terminals")
    need(isinstance(t.req_id, str) and "(?P<REQ_ID>" in t.req_id, "REQ_ID pattern")
    return t


def build_with_lark(grammar: str, start: list[str], builder: Any) -> tuple[Tables, Any]:
    """Analyse the grammar with lark; returns the tables and the lark parser itself."""
    from lark import Lark
    from lark.parse_tree_builder import ChildFilter, ExpandSingleChild

    from etrobo_dsl.lang.lexer import terminal_tables

    lk = Lark(grammar, parser="lalr", lexer="contextual", start=start,
              keep_all_tokens=True, maybe_placeholders=True, transformer=builder)
    inner = lk.parser.parser.parser  # lark's LALR _Parser: parse_table + callbacks
    table, callbacks = inner.parse_table, inner.callbacks
    rule_index: dict[Any, int] = {}
    rules: list[RuleSpec] = []
    states: dict[int, dict[str, tuple[bool, int]]] = {}
    for state, actions in table.states.items():
        row: dict[str, tuple[bool, int]] = {}
        for symbol, (action, arg) in actions.items():
            if action.name == "Shift":
                row[str(symbol)] = (True, arg)
                continue
            if arg not in rule_index:
                cb = callbacks[arg]  # lark wraps: ChildFilter(ExpandSingleChild(method))
                include = None
                append_none = 0
                if isinstance(cb, ChildFilter):
                    # (index, inline?, Nones before) or, without placeholders, (index, inline?)
                    include = [(x[0], bool(x[1]), int(x[2]) if len(x) > 2 else 0) for x in cb.to_include]
                    append_none = int(getattr(cb, "append_none", 0) or 0)
                    cb = cb.node_builder
                expand1 = isinstance(cb, ExpandSingleChild)
                name = arg.alias or arg.options.template_source or arg.origin.name
                has_method = callable(getattr(builder, str(name), None))
                rule_index[arg] = len(rules)
                rules.append((len(arg.expansion), str(name) if has_method else None, expand1,
                              include, append_none, str(arg.origin.name)))
            row[str(symbol)] = (False, rule_index[arg])
        states[state] = row
    keywords, punct, req_id = terminal_tables(lk.terminals)
    patterns = {t.name: (t.pattern.value if type(t.pattern).__name__ == "PatternStr" else None)
                for t in lk.terminals}
    tables = Tables(states, rules, dict(table.start_states), dict(table.end_states), keywords,
                    punct, req_id, patterns)
    return tables, lk


class Inline:
    """What an inlined helper rule (``_top_item``) hands its parent: its children."""

    __slots__ = ("children",)

    def __init__(self, children: list[Any]) -> None:
        self.children = children


def callback(spec: RuleSpec, builder: Any) -> Callable[[list[Any]], Any] | None:
    """The reduce callback for one rule; ``None`` for a chain rule that passes its one
    child on (``?sum: term``)."""
    size, name, expand1, include, append_none, _origin = spec
    if expand1 and size == 1 and include is None:
        return None
    node: Callable[[list[Any]], Any] = getattr(builder, name) if name else Inline
    if expand1:
        inner = node

        def node(children: list[Any]) -> Any:
            return children[0] if len(children) == 1 else inner(children)
    if include is not None:
        node = _filter(node, include, append_none)
    return node


def _filter(node: Callable[[list[Any]], Any], include: list[tuple[int, bool, int]],
             append_none: int) -> Callable[[list[Any]], Any]:
    first_i, first_inline, first_nones = include[0] if include else (0, False, 1)
    rest = include[1:]
    if first_inline and not first_nones:
        # a repetition (``sum: term (ADD_OP term)*``) reduces a helper rule once per item,
        # each time with the helper's list so far as its first child: extend that list
        # in place (it belongs to no one else: each value is reduced once), so a chain
        # of n items costs n steps, not n² copies
        def grow(children: list[Any]) -> Any:
            out: list[Any] = children[first_i].children
            _append(out, children, rest, append_none)
            return node(out)
        return grow

    def call(children: list[Any]) -> Any:
        out: list[Any] = []
        _append(out, children, include, append_none)
        return node(out)
    return call


def _append(out: list[Any], children: list[Any], include: list[tuple[int, bool, int]],
            append_none: int) -> None:
    for i, inline, nones in include:
        if nones:
            out += [None] * nones
        if inline:
            out += children[i].children
        else:
            out.append(children[i])
    if append_none:
        out += [None] * append_none
