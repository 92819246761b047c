"""Read YAML into plain nodes with positions, safely and within limits.

PyYAML's composer would do most of this, but it recurses (deep nesting overflows the
stack), expands nothing lazily (alias bombs) and drops positions once constructed.
So we stream libyaml's events (C, when available) and compose small :class:`YNode`
records ourselves, with an explicit stack:

* a nesting deeper than ``MAX_YAML_DEPTH`` stops the read at once (libyaml's scanner
  gets quadratically slower with flow nesting, so we must not let it continue);
* every alias adds the size of the node it repeats; past ``MAX_YAML_NODES`` we stop;
* an alias may only refer to a finished node, so a recursive structure cannot exist;
* tags other than the plain YAML types are refused (E007): nothing is constructed.

Scalars keep their text and the tag YAML's resolver gives them (``on`` is a bool).
"""

from __future__ import annotations

from dataclasses import dataclass, field
import re
from typing import Any

import yaml

from etrobo_dsl.diagnostics import Diagnostic
from etrobo_dsl.ir import Span
from etrobo_dsl.lang.codes import diag
from etrobo_dsl.lang.fastnew import span as fast_span
from etrobo_dsl.lang.limits import MAX_YAML_DEPTH, MAX_YAML_NODES

_Loader: Any = getattr(yaml, "CSafeLoader", yaml.SafeLoader)

T = "tag:yaml.org,2002:"
STR, INT, FLOAT, BOOL, NULL = T + "str", T + "int", T + "float", T + "bool", T + "null"
MAP, SEQ = T + "map", T + "seq"
#: tags that only say "this is plain data"; anything else would construct an object
SAFE_TAGS = frozenset({STR, INT, FLOAT, BOOL, NULL, MAP, SEQ, T + "timestamp", "!"})


@dataclass(slots=True, eq=False)
class YNode:
    """A YAML node: ``kind`` is ``"map"`` (value: list of (key, value) pairs), ``"seq"``
    (value: list of nodes) or ``"scalar"`` (value: its text). Positions are 1-based."""

    kind: str
    value: Any
    tag: str
    line: int
    column: int
    end_line: int = 0
    end_column: int = 0
    style: str | None = None  # scalar style: None (plain), "'", '"', "|", ">"
    size: int = 1  # nodes in this subtree, aliases expanded
    anchor: str | None = field(default=None, repr=False)

    def span(self, path: str) -> Span:
        if self.end_line < self.line:  # a container the reader gave up inside
            return fast_span(path, self.line, self.column, self.line, self.column + 1)
        return fast_span(path, self.line, self.column, self.end_line, self.end_column)


class _Stop(Exception):
    """Reading ends with the diagnostic already recorded."""


_TAB_HINT = "YAML does not allow tabs for indentation; use spaces"
_YAML_HINTS = {
    "mapping values are not allowed": "a ': ' inside a value needs quotes around the value, "
                                      "or the line above is indented wrongly",
    "did not find expected key": "check the indentation: the keys of one mapping start in the same column",
    "while scanning a quoted scalar": "a quoted value must end with the same quote it starts with",
    "found undefined alias": "define the anchor (&name) before the alias (*name) that repeats it",
    "could not find expected ':'": "a key needs ':' after it; check the indentation of this line",
}


def read_yaml(text: str, path: str) -> tuple[YNode | None, list[Diagnostic]]:
    """The single document of ``text`` as a :class:`YNode` tree (``None`` when empty or
    unreadable) and the diagnostics met on the way."""
    diags: list[Diagnostic] = []
    loader = _Loader(text)
    # YAML also breaks lines at \r, NEL and LS; and its end-of-input mark may sit one
    # line past the text. Positions are clamped to the lines the file has.
    last_line = max(text.count("\n") + 1, len(text.splitlines()))
    try:
        root = _compose(loader, path, diags)
        if root is not None and last_line < _max_line(root):
            _clamp(root, last_line, set())
        return root, [_clamp_diag(d, last_line) for d in diags]
    except _Stop:
        return None, [_clamp_diag(d, last_line) for d in diags]
    except yaml.MarkedYAMLError as err:
        mark = err.problem_mark or err.context_mark
        line, col = (mark.line + 1, mark.column + 1) if mark is not None else (1, 1)
        if line > last_line:
            line, col = last_line, len(text.splitlines()[-1]) + 1 if text.splitlines() else 1
        problem = err.problem or "malformed YAML"
        context = f" ({err.context})" if err.context else ""
        hint = next((h for k, h in _YAML_HINTS.items() if k in problem + context), None)
        if mark is not None and 0 <= mark.index < len(text) and text[mark.index] == "\t":
            hint = _TAB_HINT
        if "maximum nesting depth" in problem:
            # newer libyaml stops deep nesting itself, before our own depth check sees it
            diags.append(diag("E008", f"the YAML is nested more than {MAX_YAML_DEPTH} levels deep",
                              Span(path, line, col, line, col + 1),
                              "a strategy needs only a few levels; flatten it"))
            return None, diags
        missing = _missing_colon(text, line, err.context_mark)
        if missing is not None:
            at, key, rest = missing
            diags.append(diag("E002", f"YAML syntax error: no ':' after the key '{key}'",
                              Span(path, at[0], at[1], at[0], at[1] + len(key)),
                              f"a key needs ':' after it: write `{key}: {rest}`"))
            return None, diags
        diags.append(diag("E002", f"YAML syntax error: {problem}{context}",
                          Span(path, line, col, line, col + 1), hint))
        return None, diags
    except yaml.YAMLError as err:  # e.g. a reader error: a control character in the text
        diags.append(diag("E002", f"YAML syntax error: {str(err).splitlines()[0]}",
                          Span(path, 1, 1, 1, 2), "remove control characters from the file"))
        return None, diags
    finally:
        loader.dispose()


_KEY_WITHOUT_COLON = re.compile(r"^(\s*)([A-Za-z_][\w-]*)[ \t]+([^\s:#'\"][^:#]*?)\s*(#.*)?$")


def _missing_colon(text: str, line: int, context_mark: Any) -> tuple[tuple[int, int], str, str] \
        | None:
    """``((line, column), key, value)`` when the syntax error at ``line`` comes from a
    mapping line written without its colon (``initial go``) just before it: YAML reads
    that line as a plain scalar and only fails at the next key. ``None`` otherwise."""
    lines = text.splitlines()
    candidates = []
    if context_mark is not None:
        candidates.append(context_mark.line + 1)
    before = line - 1
    while before >= 1 and (not lines[before - 1].strip()
                           or lines[before - 1].lstrip().startswith("#")):
        before -= 1
    candidates.append(before)
    for number in candidates:
        if not 1 <= number <= len(lines) or number > line:
            continue
        found = _KEY_WITHOUT_COLON.match(lines[number - 1])
        if found is None or (number < line and line <= len(lines)
                             and _indent(lines[line - 1]) > len(found.group(1))):
            continue
        return (number, len(found.group(1)) + 1), found.group(2), found.group(3)
    return None


def _indent(line: str) -> int:
    return len(line) - len(line.lstrip(" "))


def _compose(loader: Any, path: str, diags: list[Diagnostic]) -> YNode | None:
    anchors: dict[str, YNode] = {}
    stack: list[list[Any]] = []  # frames: [node, pending key or None, size of children]
    root: YNode | None = None
    documents = 0
    total = 0
    resolved: dict[tuple[str, Any], str] = {}

    def attach(node: YNode, weight: int) -> None:
        """Hang ``node`` under the open container; ``weight``: nodes it adds."""
        nonlocal root, total
        total += weight
        if total > MAX_YAML_NODES:
            diags.append(diag("E008", f"the YAML expands to more than {MAX_YAML_NODES:,} nodes "
                                      "(aliases repeating aliases?)", node.span(path),
                              "write the repeated parts out, or use fewer aliases"))
            raise _Stop
        if not stack:
            root = node
            return
        frame = stack[-1]
        parent: YNode = frame[0]
        if node.kind == "scalar" or node.anchor == "*":  # sizes of containers: at their end
            frame[2] += node.size
        if parent.kind == "seq":
            parent.value.append(node)
        elif frame[1] is None:
            frame[1] = node
        else:
            parent.value.append((frame[1], node))
            frame[1] = None

    while True:
        event = loader.get_event()
        if event is None:
            break
        cls = type(event)
        if cls is yaml.ScalarEvent:
            mark, end = event.start_mark, event.end_mark
            tag = _check_tag(event.tag, mark, path, diags)
            if tag is None:
                # the safe resolver's answer depends only on the text and whether it was
                # plain or quoted (no path resolvers), and strategies repeat their words
                key = (event.value, event.implicit)
                tag = resolved.get(key)
                if tag is None:
                    tag = resolved[key] = loader.resolve(yaml.ScalarNode, event.value, event.implicit)
            node = YNode("scalar", event.value, tag, mark.line + 1, mark.column + 1,
                         end.line + 1, end.column + 1, event.style or None)
            attach(node, 1)
            if event.anchor:
                anchors[event.anchor] = node
        elif cls is yaml.MappingStartEvent or cls is yaml.SequenceStartEvent:
            mark = event.start_mark
            is_map = cls is yaml.MappingStartEvent
            tag = _check_tag(event.tag, mark, path, diags) or (MAP if is_map else SEQ)
            node = YNode("map" if is_map else "seq", [], tag, mark.line + 1, mark.column + 1)
            node.anchor = event.anchor
            attach(node, 1)
            stack.append([node, None, 0])
            if len(stack) > MAX_YAML_DEPTH:
                diags.append(diag("E008", f"the YAML is nested more than {MAX_YAML_DEPTH} levels deep",
                                  node.span(path), "a strategy needs only a few levels; flatten it"))
                raise _Stop
        elif cls is yaml.MappingEndEvent or cls is yaml.SequenceEndEvent:
            node, _pending, children = stack.pop()
            end = event.end_mark
            node.end_line, node.end_column = end.line + 1, end.column + 1
            node.size = 1 + children
            if stack:
                stack[-1][2] += node.size
            if node.anchor:
                anchors[node.anchor] = node
        elif cls is yaml.AliasEvent:
            target = anchors.get(event.anchor)
            mark = event.start_mark
            if target is None:
                diags.append(diag("E002", f"the alias *{event.anchor} refers to no finished anchor",
                                  Span(path, mark.line + 1, mark.column + 1, mark.line + 1, mark.column + 2),
                                  "define the anchor (&name) before the alias, and not inside itself"))
                raise _Stop
            # an alias counts as the whole node it repeats
            ref = YNode(target.kind, target.value, target.tag, target.line, target.column,
                        target.end_line, target.end_column, target.style, target.size, "*")
            attach(ref, target.size)
        elif cls is yaml.DocumentStartEvent:
            documents += 1
            if documents > 1:
                mark = event.start_mark
                diags.append(diag("E002", "a strategy file holds one YAML document; found a second",
                                  Span(path, mark.line + 1, mark.column + 1, mark.line + 1, mark.column + 4),
                                  "remove the '---' line and everything after it, or split the file"))
                raise _Stop
    return root


def _max_line(node: YNode) -> int:
    return max(node.line, node.end_line)


def _clamp(node: YNode, last: int, seen: set[int]) -> None:
    """Pull positions past the last line back onto it (rare: odd line breaks)."""
    if id(node) in seen:
        return
    seen.add(id(node))
    node.line, node.end_line = min(node.line, last), min(node.end_line, last)
    children = node.value if node.kind == "seq" else [x for pair in node.value for x in pair] \
        if node.kind == "map" else []
    for child in children:
        _clamp(child, last, seen)


def _clamp_diag(d: Diagnostic, last: int) -> Diagnostic:
    s = d.span
    if s is None or (s.line <= last and s.end_line <= last):
        return d
    from dataclasses import replace

    return replace(d, span=Span(s.file, min(s.line, last), s.column, min(s.end_line, last), s.end_column))


def _check_tag(tag: str | None, mark: Any, path: str, diags: list[Diagnostic]) -> str | None:
    """``None`` for an implicit tag; the tag if safe; otherwise report E007."""
    if tag is None or tag == "!":
        return None
    if tag in SAFE_TAGS:
        return tag
    line, col = mark.line + 1, mark.column + 1
    diags.append(diag("E007", f"the YAML tag {tag!r} is not allowed",
                      Span(path, line, col, line, col + 1),
                      "strategy files hold plain data only; remove the tag"))
    return "!rejected"
