"""The requirements file (USDM-style): requirements, groups and requirement specs.

```yaml
requirements:
  - id: REQ01
    text: Conquer all six difficult sections
    reason: ...
    explanation: ...
    groups:
      - name: Conquer the double bridge
        specs:
          - id: REQ01-01
            text: ...
```
Strategies tag their elements with these ids (`req REQ01-11`); the linter checks the
tags exist (E601) and reports specs no element covers (W602). Errors carry file:line.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

import yaml

from etrobo_dsl.errors import UsageError
from etrobo_dsl.fileio import input_problem
from etrobo_dsl.ir import Span

_TOP = {"id", "text", "reason", "explanation", "groups", "specs"}
_GROUP = {"name", "specs"}
_SPEC = {"id", "text", "reason", "explanation"}
_DETECT = re.compile(r"^requirements\s*:", re.M)
_OTHER_TOP = re.compile(r"^[A-Za-z_][\w-]*\s*:", re.M)


class RequirementsError(UsageError):
    """The requirements file is missing or malformed (exit 2); the message has file:line."""


@dataclass(frozen=True)
class RequirementSpec:
    id: str
    text: str
    parent: str  # id of the requirement it belongs to
    group: str | None  # name of its group, if any
    span: Span | None = field(default=None, compare=False)


@dataclass(frozen=True)
class Requirement:
    id: str
    text: str
    reason: str = ""
    explanation: str = ""
    groups: tuple[str, ...] = ()
    span: Span | None = field(default=None, compare=False)


@dataclass(frozen=True)
class Requirements:
    path: str
    requirements: tuple[Requirement, ...]
    specs: tuple[RequirementSpec, ...]
    source: str = field(default="", compare=False, repr=False)

    @property
    def ids(self) -> frozenset[str]:
        """Every id: the requirements' and their specs'."""
        return frozenset([r.id for r in self.requirements] + [s.id for s in self.specs])

    def get(self, req_id: str) -> Requirement | RequirementSpec | None:
        items: tuple[Requirement | RequirementSpec, ...] = (*self.requirements, *self.specs)
        for item in items:
            if item.id == req_id:
                return item
        return None


def is_requirements_file(path: str | Path) -> bool:
    """Whether a YAML file is a requirements file (its top-level key is `requirements:`)."""
    if input_problem(path) is not None:
        return False  # a FIFO would hang the read; the caller names the problem
    try:
        with open(path, encoding="utf-8", errors="replace") as fh:
            head = fh.read(65536)
    except OSError:
        return False
    first = _OTHER_TOP.search(head)
    return first is not None and _DETECT.match(head, first.start()) is not None


def load_requirements(path: str | Path) -> Requirements:
    """Read and check a requirements file; :class:`RequirementsError` on any problem."""
    name = str(path)
    problem = input_problem(path)
    if problem is not None:
        raise RequirementsError(f"cannot read requirements file {name}: {problem}")
    try:
        text = Path(path).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise RequirementsError(f"cannot read requirements file {name}: {exc}") from None
    try:
        root = yaml.compose(text, Loader=getattr(yaml, "CSafeLoader", yaml.SafeLoader))
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f"{name}:{mark.line + 1}:{mark.column + 1}" if mark else name
        raise RequirementsError(f"{where}: not valid YAML: {getattr(exc, 'problem', exc)}") \
            from None
    return _Reader(name, text).read(root)


class _Reader:
    def __init__(self, path: str, text: str) -> None:
        self.path = path
        self.text = text
        self.seen: dict[str, int] = {}

    def fail(self, node: yaml.Node | None, message: str, hint: str | None = None) -> RequirementsError:
        line = node.start_mark.line + 1 if node is not None else 1
        col = node.start_mark.column + 1 if node is not None else 1
        return RequirementsError(f"{self.path}:{line}:{col}: {message}", None, hint)

    def span(self, node: yaml.Node) -> Span:
        s, e = node.start_mark, node.end_mark
        return Span(self.path, s.line + 1, s.column + 1, e.line + 1, e.column + 1)

    def mapping(self, node: yaml.Node, allowed: set[str], what: str) -> dict[str, yaml.Node]:
        if not isinstance(node, yaml.MappingNode):
            raise self.fail(node, f"{what} must be a mapping")
        out: dict[str, yaml.Node] = {}
        for key, value in node.value:
            k: str | None = key.value if isinstance(key, yaml.ScalarNode) else None
            if k is None or k not in allowed:
                import difflib

                close = difflib.get_close_matches(str(k), sorted(allowed), n=1)
                raise self.fail(key, f"unknown key '{k}' in {what}",
                                f"did you mean '{close[0]}'?" if close else
                                "keys: " + ", ".join(sorted(allowed)))
            if k in out:
                raise self.fail(key, f"duplicate key '{k}' in {what}")
            out[k] = value
        return out

    def sequence(self, node: yaml.Node, what: str) -> list[yaml.Node]:
        if not isinstance(node, yaml.SequenceNode):
            raise self.fail(node, f"{what} must be a list")
        return list(node.value)

    def scalar(self, fields: dict[str, yaml.Node], key: str, owner: yaml.Node, what: str,
               required: bool = True) -> str:
        node = fields.get(key)
        if node is None:
            if required:
                raise self.fail(owner, f"{what} needs '{key}'")
            return ""
        if not isinstance(node, yaml.ScalarNode) or not str(node.value).strip():
            raise self.fail(node, f"'{key}' of {what} must be non-empty text")
        return str(node.value)

    def ident(self, fields: dict[str, yaml.Node], owner: yaml.Node, what: str) -> str:
        value = self.scalar(fields, "id", owner, what)
        if value in self.seen:
            raise self.fail(fields["id"], f"duplicate id '{value}' (first at line "
                            f"{self.seen[value]})")
        self.seen[value] = fields["id"].start_mark.line + 1
        return value

    def read(self, root: yaml.Node | None) -> Requirements:
        if root is None:
            raise RequirementsError(f"{self.path}:1:1: empty requirements file",
                                    hint="start with `requirements:`")
        top = self.mapping(root, {"requirements"}, "the requirements file")
        if "requirements" not in top:
            raise self.fail(root, "missing top-level 'requirements:' list")
        reqs: list[Requirement] = []
        specs: list[RequirementSpec] = []
        for node in self.sequence(top["requirements"], "'requirements'"):
            fields = self.mapping(node, _TOP, "a requirement")
            rid = self.ident(fields, node, "a requirement")
            groups: list[str] = []
            for spec_node in self.sequence(fields["specs"], "'specs'") if "specs" in fields else ():
                specs.append(self._spec(spec_node, rid, None))
            for group in self.sequence(fields["groups"], "'groups'") if "groups" in fields else ():
                gfields = self.mapping(group, _GROUP, "a group")
                gname = self.scalar(gfields, "name", group, "a group")
                groups.append(gname)
                for spec_node in self.sequence(gfields["specs"], "'specs'") \
                        if "specs" in gfields else ():
                    specs.append(self._spec(spec_node, rid, gname))
            reqs.append(Requirement(
                rid, self.scalar(fields, "text", node, f"requirement {rid}"),
                self.scalar(fields, "reason", node, rid, required=False),
                self.scalar(fields, "explanation", node, rid, required=False),
                tuple(groups), self.span(fields["id"])))
        return Requirements(self.path, tuple(reqs), tuple(specs), self.text)

    def _spec(self, node: yaml.Node, parent: str, group: str | None) -> RequirementSpec:
        fields = self.mapping(node, _SPEC, "a requirement spec")
        sid = self.ident(fields, node, "a requirement spec")
        return RequirementSpec(sid, self.scalar(fields, "text", node, f"spec {sid}"), parent,
                               group, self.span(fields["id"]))
