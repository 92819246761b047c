"""Reading course files: checked access to YAML values with the file and key in every error."""

from __future__ import annotations

import difflib
from typing import Any, NoReturn

import yaml

from etrobo_dsl.errors import CourseError


class _UniqueKeyLoader(getattr(yaml, "CSafeLoader", yaml.SafeLoader)):  # type: ignore[misc]
    """Safe loader (libyaml's when PyYAML has it) that rejects duplicate keys and
    non-string keys (``on:`` → True)."""


def _construct_mapping(loader: _UniqueKeyLoader, node: yaml.MappingNode, deep: bool = False
                       ) -> dict[Any, Any]:
    mapping: dict[Any, Any] = {}
    for key_node, value_node in node.value:
        key = loader.construct_object(key_node, deep=deep)
        line = key_node.start_mark.line + 1
        if not isinstance(key, str):
            raise CourseError(f"line {line}: key {key!r} is not a string",
                              hint="quote keys such as 'on', 'off', 'yes', 'no'")
        if key in mapping:
            raise CourseError(f"line {line}: duplicate key {key!r}")
        mapping[key] = loader.construct_object(value_node, deep=deep)
    return mapping


_UniqueKeyLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_mapping)


def parse_yaml(text: str, source: str) -> dict[str, Any]:
    """Parse a course file's text into a mapping, with ``source`` in every error."""
    try:
        data = yaml.load(text, Loader=_UniqueKeyLoader)  # noqa: S506 - a SafeLoader subclass
    except CourseError as exc:
        raise CourseError(f"{source}: {exc.message}", hint=exc.hint) from None
    except yaml.MarkedYAMLError as exc:
        # the file:line:col form of every other message, not PyYAML's "<unicode string>"
        mark = exc.problem_mark or exc.context_mark
        where = f"{source}:{mark.line + 1}:{mark.column + 1}" if mark is not None else source
        what = " ".join(str(x) for x in (exc.context, exc.problem) if x)
        ctx = exc.context_mark
        if ctx is not None and mark is not None and ctx.line != mark.line:
            what += f" (the construct started at line {ctx.line + 1}, column {ctx.column + 1})"
        raise CourseError(f"{where}: not valid YAML: {what}",
                          hint="check the indentation and the brackets on that line") from None
    except yaml.YAMLError as exc:
        raise CourseError(f"{source}: not valid YAML: {exc}") from None
    if not isinstance(data, dict):
        raise CourseError(f"{source}: a course file must be a mapping of keys")
    return data


class Node:
    """A mapping from the file with its key path, for precise error messages."""

    def __init__(self, data: Any, source: str, where: str) -> None:
        self.source = source
        self.where = where
        if not isinstance(data, dict):
            self.fail(f"expected a mapping, found {type(data).__name__}")
        self.data: dict[str, Any] = data

    def fail(self, message: str, key: str | None = None, hint: str | None = None) -> NoReturn:
        at = f"{self.where}.{key}" if key and self.where else (key or self.where or "top level")
        raise CourseError(f"{self.source}: {at}: {message}", hint=hint)

    def has(self, key: str) -> bool:
        return key in self.data

    def check_keys(self, allowed: tuple[str, ...]) -> None:
        for key in self.data:
            if key not in allowed:
                close = difflib.get_close_matches(key, allowed, n=1)
                hint = f"did you mean '{close[0]}'?" if close else f"known keys: {', '.join(allowed)}"
                self.fail("unknown key", key, hint)

    def num(self, key: str, default: float | None = None, *, positive: bool = False,
            minimum: float | None = None) -> float:
        if key not in self.data:
            if default is None:
                self.fail("missing (a number is required)", key)
            return float(default)
        value = self.data[key]
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            self.fail(f"expected a number, found {value!r}", key)
        if positive and value <= 0:
            self.fail(f"must be > 0, found {value}", key)
        if minimum is not None and value < minimum:
            self.fail(f"must be >= {minimum}, found {value}", key)
        return float(value)

    def text(self, key: str, default: str | None = None) -> str:
        if key not in self.data:
            if default is None:
                self.fail("missing (a string is required)", key)
            return str(default)
        value = self.data[key]
        if not isinstance(value, str):
            self.fail(f"expected a string, found {value!r}", key)
        return value

    def flag(self, key: str, default: bool = False) -> bool:
        value = self.data.get(key, default)
        if not isinstance(value, bool):
            self.fail(f"expected true or false, found {value!r}", key)
        return value

    def child(self, key: str) -> "Node":
        if key not in self.data:
            self.fail("missing", key)
        return Node(self.data[key], self.source, f"{self.where}.{key}" if self.where else key)

    def items(self, key: str) -> list["Node"]:
        """The entries of a list of mappings (empty when the key is absent)."""
        value = self.data.get(key, [])
        base = f"{self.where}.{key}" if self.where else key
        if not isinstance(value, list):
            self.fail("expected a list", key)
        return [Node(v, self.source, f"{base}[{i}]") for i, v in enumerate(value)]

    def raw(self, key: str, default: Any = None) -> Any:
        return self.data.get(key, default)

    def points(self, key: str) -> list[tuple[float, float]]:
        value = self.data.get(key)
        if not isinstance(value, list) or len(value) < 3:
            self.fail("expected a list of at least 3 [x, y] points", key)
        out = []
        for i, p in enumerate(value):
            if (not isinstance(p, list) or len(p) != 2
                    or not all(isinstance(c, (int, float)) and not isinstance(c, bool) for c in p)):
                self.fail(f"point {i} must be [number, number], found {p!r}", key)
            out.append((float(p[0]), float(p[1])))
        return out

    def int_list(self, key: str, lo: int, hi: int, length: int | None = None) -> list[int]:
        value = self.data.get(key)
        if not isinstance(value, list) or not all(isinstance(v, int) and not isinstance(v, bool)
                                                  for v in value):
            self.fail("expected a list of whole numbers", key)
        if length is not None and len(value) != length:
            self.fail(f"expected {length} entries, found {len(value)}", key)
        for v in value:
            if not lo <= v <= hi:
                self.fail(f"entries must be {lo}..{hi}, found {v}", key)
        return list(value)
