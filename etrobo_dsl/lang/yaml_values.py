"""Checked reading of YAML values: mappings with known keys, names, expressions.

The shape checks and value readers that :mod:`yaml_loader` builds the IR with. Every
problem becomes a diagnostic; the reader returns ``None`` and the caller leaves that
part out. Expression strings are parsed with the same grammar as the text syntax,
positioned at the scalar in the YAML file, so a finding inside
``when: sonar < 30 xm`` points at ``xm``.
"""

from __future__ import annotations

import re
from typing import Any, Iterator

import yaml

from etrobo_dsl import ir
from etrobo_dsl.diagnostics import Diagnostic, Fix
from etrobo_dsl.lang.codes import diag, did_you_mean
from etrobo_dsl.lang.parser import parse
from etrobo_dsl.lang.yaml_reader import BOOL, FLOAT, INT, NULL, STR, YNode
from etrobo_dsl.units import number_message, number_problem

NAME_RE = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")
REQ_RE = re.compile(r"[A-Za-z0-9_]+(?:[-.][A-Za-z0-9_]+)*\Z")

TOP_KEYS = ("strategy", "robot", "course", "target", "req", "params", "calibration",
            "profiles", "plan", "machines")
PARAM_KEYS = ("value", "range", "doc", "req")
CALIBRATION_KEYS = ("black", "white", "threshold", "req")
PROFILE_KEYS = ("controller", "req")
SECTION_KEYS = ("section", "do", "until", "budget", "goal", "req")
RUN_KEYS = ("run", "as", "budget", "goal", "req")
MACHINE_KEYS = ("params", "req", "initial", "transitions", "states")
STATE_KEYS = ("do", "entry", "exit", "transitions", "timeout", "req", "final")
TRANSITION_KEYS = ("when", "if", "goto", "effect", "req")
TIMEOUT_KEYS = ("after", "goto")

_KIND_WORDS = {"map": "a mapping", "seq": "a list", "scalar": "a single value"}

#: (words in the description, expected kind, hint): the first match explains the shape
_SHAPE_HINTS = (
    ("the strategy", "map", "a strategy file is a mapping that starts with 'strategy: NAME'"),
    ("'machines'", "map", "one 'NAME:' per machine under 'machines:', each with initial: and states:"),
    ("states of", "map", "one 'NAME:' per state, e.g. 'approach: {do: line_trace(edge=left)}'"),
    ("timeout", "map", "e.g. 'timeout: {after: 8 s, goto: escape}'"),
    ("params", "map", "one 'NAME: VALUE' per param, e.g. 'back_up: 15 mm'"),
    ("'profiles'", "map", "one 'NAME: CONTROLLER' per profile, e.g. 'curve: pid(kp=1.2, ki=0, kd=0.1)'"),
    ("'calibration'", "map", "e.g. 'calibration: {black: sample, white: sample, threshold: 50 %}'"),
    ("transitions", "seq", "a list of '- when: EVENT' items, each with 'goto: STATE'"),
    ("'plan'", "seq", "a list of '- section: NAME' and '- run: MACHINE' items"),
    ("range", "seq", "write the range as [LOW, HIGH]"),
    ("'do'", "scalar", "write the action as text, e.g. 'do: line_trace(edge=left)'"),
    ("'entry'", "scalar", "write each action as text, e.g. 'entry: [stop()]'"),
    ("'exit'", "scalar", "write each action as text, e.g. 'exit: [stop()]'"),
    ("'effect'", "scalar", "write each action as text, e.g. 'effect: [stop()]'"),
    ("", "scalar", "write it as text on the same line, e.g. 'goto: escape' or 'after: 8 s'"),
)
_Entries = dict[str, tuple[YNode, YNode]]


#: characters of a YAML integer read as a number: longer ones cannot be a value
#: (Python refuses to convert more than 4,300 digits; floats end near 1.8e308)
_MAX_INT_CHARS = 400


def _yaml_number(node: YNode) -> float | None:
    """An INT or FLOAT scalar's value as a float; ``None`` when it is too large."""
    if node.tag == INT and len(node.value) > _MAX_INT_CHARS:
        return None
    method = "construct_yaml_int" if node.tag == INT else "construct_yaml_float"
    try:
        return float(getattr(yaml.constructor.SafeConstructor(), method)(yaml.ScalarNode(node.tag, node.value)))
    except (OverflowError, ValueError):
        return None


class YamlBuilder:
    """One YAML file's nodes -> :class:`ir.Strategy`; problems go to ``diagnostics``."""

    def __init__(self, path: str, text: str) -> None:
        self.path = path
        self.lines = text.split("\n")
        self.diagnostics: list[Diagnostic] = []

    # ------------------------------------------------------------------ shapes
    def _err(self, code: str, message: str, node: YNode, hint: str | None = None,
             fixes: tuple[Fix, ...] = ()) -> None:
        self.diagnostics.append(diag(code, message, node.span(self.path), hint, fixes))

    def _shape(self, node: YNode, kind: str, what: str) -> bool:
        if node.tag == "!rejected":
            return False  # already reported (E007)
        if node.kind != kind:
            found = "nothing" if node.tag == NULL else _KIND_WORDS[node.kind]
            hint = next((h for words, k, h in _SHAPE_HINTS if k == kind and words in what), None)
            self._err("E006", f"{what} must be {_KIND_WORDS[kind]}, found {found}", node, hint)
            return False
        return True

    def mapping(self, node: YNode, what: str, allowed: tuple[str, ...]) -> _Entries | None:
        """The entries of a mapping, checking each key (E003, E004, E005, E006)."""
        if not self._shape(node, "map", what):
            return None
        out: _Entries = {}
        guessed: set[str] = set()  # keys read from a misspelling of them (E005)
        for key, value in node.value:
            if key.kind != "scalar" or key.tag not in (STR, BOOL):
                self._err("E006", f"a key in {what} must be a word, found "
                          f"{_KIND_WORDS[key.kind] if key.kind != 'scalar' else repr(key.value)}", key,
                          f"keys are names such as {', '.join(allowed[:3])}")
                continue
            text = key.value
            if key.tag == BOOL:
                hint = ("transitions use 'when:'; or quote the key: 'on':" if text.lower() == "on"
                        else f"quote the key: '{text}':")
                self._err("E004", f"YAML reads the key '{text}' in {what} as a boolean", key, hint)
                if text.lower() == "on" and "when" in allowed and "when" not in out:
                    out["when"] = (key, value)  # surely meant `when:`; read it so, to check the rest
                continue
            if text in out and text in guessed:
                guessed.discard(text)  # the key itself after a misspelling of it: use this one
            elif text in out:
                first = out[text][0]
                self._err("E003", f"{what} has the key '{text}' twice (first on line {first.line})", key,
                          "remove one of them; YAML would silently keep only the last")
                continue
            if text not in allowed:
                close = did_you_mean(text, allowed)
                hint = f"did you mean '{close}'?" if close else f"allowed here: {', '.join(allowed)}"
                fixes = (Fix(key.span(self.path), close),) if close else ()
                self._err("E005", f"{what} has no key '{text}'", key, hint, fixes)
                if close and close not in out:
                    # read it as the key it surely means, so that its value is checked and
                    # the key is not reported missing too: one mistake, one finding
                    out[close] = (key, value)
                    guessed.add(close)
                continue
            out[text] = (key, value)
        return out

    def named_entries(self, node: YNode, what: str) -> Iterator[tuple[str, YNode, YNode]]:
        """Entries of a mapping whose keys are user names (params, states, machines)."""
        if not self._shape(node, "map", what):
            return
        seen: dict[str, YNode] = {}
        for key, value in node.value:
            if key.kind == "scalar" and key.tag == BOOL:
                self._err("E004", f"YAML reads the key '{key.value}' in {what} as a boolean", key,
                          f"quote it: '{key.value}':")
                continue
            name = self.name(key, f"a key of {what}")
            if name is None:
                continue
            if name in seen:
                self._err("E003", f"{what} has '{name}' twice (first on line {seen[name].line})", key,
                          "rename or remove one of them")
                continue
            seen[name] = key
            yield name, key, value

    def require(self, entries: _Entries, key: str, what: str, node: YNode,
                hint: str | None = None) -> YNode | None:
        if key in entries:
            return entries[key][1]
        self._err("E009", f"{what} needs '{key}:'", node, hint)
        return None

    # ------------------------------------------------------------------ values
    def name(self, node: YNode, what: str) -> str | None:
        if not self._shape(node, "scalar", what):
            return None
        if node.tag not in (STR, BOOL) or not NAME_RE.match(node.value):
            self._err("E006", f"{what} must be a name (letters, digits and _, not starting with a "
                      f"digit), found {node.value!r}", node)
            return None
        return str(node.value)

    def ref(self, node: YNode, what: str) -> str | None:
        """``robot:``/``course:``: a shipped name or a path to the user's own file."""
        if not self._shape(node, "scalar", what):
            return None
        if node.tag not in (STR, BOOL) or not str(node.value).strip():
            self._err("E006", f"{what} must be a name or a file path, found {node.value!r}", node)
            return None
        return str(node.value)

    def text(self, node: YNode, what: str) -> str | None:
        if not self._shape(node, "scalar", what):
            return None
        return str(node.value)

    def _place(self, node: YNode) -> tuple[int, int]:
        """Line and column of the first character of a scalar's value."""
        if node.style in ("|", ">"):
            line = node.line + 1
            src = self.lines[line - 1] if line - 1 < len(self.lines) else ""
            return line, len(src) - len(src.lstrip(" ")) + 1
        if node.style in ("'", '"'):
            return node.line, node.column + 1
        return node.line, node.column

    def _parse(self, node: YNode, start: str, what: str) -> Any:
        line, column = self._place(node)
        text = str(node.value)
        if node.line != node.end_line:
            text = text.replace("\n", " ")  # folded: positions on the first line only
        value, diags = parse(text, start, self.path, line, column, context=f"in {what}: ")
        self.diagnostics.extend(diags)
        return value

    def expr(self, node: YNode, what: str) -> ir.Expr | None:
        if not self._shape(node, "scalar", what):
            return None
        if node.tag in (INT, FLOAT):
            number = _yaml_number(node)
            problem = "too large" if number is None else number_problem(node.value, number, None)
            if problem == "too large" and node.tag == FLOAT and "n" in node.value.lower():
                self._err("E006", f"{what} must be a finite number, found {node.value}", node)
                return None
            if problem is not None or number is None:
                self._err("E006", f"{what}: {number_message(node.value, None, problem or 'too large')}",
                          node, "write it with another unit or a value nearer 1")
                return None
            return ir.Number(number, None, node.span(self.path))
        if node.tag == BOOL:
            span = node.span(self.path)
            return ir.Name("true" if node.value.lower() in ("true", "yes", "on", "y") else "false", span)
        if node.tag == NULL:
            self._err("E006", f"{what} needs a value, found nothing", node)
            return None
        return self._parse(node, "expr_start", what)  # type: ignore[no-any-return]

    def call(self, node: YNode, what: str, bare_name: bool) -> ir.Call | None:
        value = self.expr(node, what)
        if isinstance(value, ir.Name) and bare_name:
            return ir.Call(value.id, (), value.span)
        if value is not None and not isinstance(value, ir.Call):
            self._err("E006", f"{what} must be a call like name(arg=value), found {node.value!r}", node)
            return None
        return value

    def action(self, node: YNode, what: str) -> ir.ActionRef | None:
        if not self._shape(node, "scalar", what) or node.tag == NULL:
            return None
        return self._parse(node, "action_start", what)  # type: ignore[no-any-return]

    def actions(self, node: YNode, what: str) -> tuple[ir.ActionRef, ...]:
        items = node.value if node.kind == "seq" else [node]
        return tuple(a for a in (self.action(i, what) for i in items) if a is not None)

    def reqs(self, entries: _Entries) -> tuple[str, ...]:
        if "req" not in entries:
            return ()
        node = entries["req"][1]
        items = node.value if node.kind == "seq" else [node]
        out: list[str] = []
        for item in items:
            text = self.text(item, "a requirement id")
            if text is None:
                continue
            for part in (p.strip() for p in text.split(",")):
                if REQ_RE.match(part):
                    out.append(part)
                else:
                    self._err("E006", f"{part!r} is not a requirement id (like REQ01-11)", item)
        return tuple(out)

    def _opt(self, entries: _Entries, key: str, what: str) -> ir.Expr | None:
        return self.expr(entries[key][1], what) if key in entries else None
