"""The YAML side of reading a course file (:func:`etrobo_dsl.sim.course_io.parse_yaml`
calls :func:`parse_yaml` here only for a text the cache has not seen): libyaml's safe
loader with unique string keys, a nesting limit counted before anything is built."""

from __future__ import annotations

import re
from typing import Any

import yaml

from etrobo_dsl.errors import CourseError
from etrobo_dsl.sim.course_io import _INT_DIGITS, MAX_COURSE_DEPTH, MAX_COURSE_NUMBER


class _UniqueKeyLoader(getattr(yaml, "CSafeLoader", yaml.SafeLoader)):  # type: ignore[misc]
    """Safe loader (libyaml's when PyYAML has it) that rejects duplicate keys and
    non-string keys (``on:`` → True).

    It also reads ``1e9`` as a number: YAML 1.1 wants a dot in a float (``1.0e9``),
    YAML 1.2 and every course author do not.
    """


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


def _construct_int(loader: _UniqueKeyLoader, node: yaml.ScalarNode) -> int:
    if len(node.value) > _INT_DIGITS:
        raise CourseError(f"line {node.start_mark.line + 1}: the number {node.value[:20]}... has "
                          f"{len(node.value)} characters; course values are at most "
                          f"{MAX_COURSE_NUMBER:g}")
    return int(loader.construct_yaml_int(node))


_UniqueKeyLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_mapping)
_UniqueKeyLoader.add_constructor("tag:yaml.org,2002:int", _construct_int)
_UniqueKeyLoader.add_implicit_resolver(
    "tag:yaml.org,2002:float", re.compile(r"^[-+]?[0-9][0-9_]*(?:\.[0-9_]*)?[eE][-+]?[0-9]+$"),
    list("-+0123456789"))


def _check_depth(text: str, source: str) -> None:
    """Refuse nesting deeper than :data:`MAX_COURSE_DEPTH` before anything is built
    (PyYAML composes recursively: a 5,000-deep list would overflow the stack).

    libyaml's event parser (when PyYAML has it) counts first: no recursion, and ten
    times the speed of the pure-Python one, with the same marks. A text it refuses
    (its own nesting limit, which its scanner may meet before the events reach ours,
    or a syntax error) is counted again by the pure-Python parser, so the message is
    always the one below or the load's own."""
    fast = getattr(yaml, "CSafeLoader", None)
    for loader in ((fast,) if fast is not None else ()) + (yaml.SafeLoader,):
        try:
            _count_depth(text, source, loader)
            return
        except yaml.YAMLError:
            continue  # reported with its position by the load that follows


def _count_depth(text: str, source: str, loader: Any) -> None:
    depth = 0
    for event in yaml.parse(text, Loader=loader):
        if isinstance(event, (yaml.MappingStartEvent, yaml.SequenceStartEvent)):
            depth += 1
            if depth > MAX_COURSE_DEPTH:
                mark = event.start_mark
                where = f"{source}:{mark.line + 1}:{mark.column + 1}" if mark is not None else source
                raise CourseError(f"{where}: nested more than "
                                  f"{MAX_COURSE_DEPTH} lists or mappings deep",
                                  hint="a course file needs only a few levels")
        elif isinstance(event, (yaml.MappingEndEvent, yaml.SequenceEndEvent)):
            depth -= 1


def parse_yaml(text: str, source: str) -> Any:
    """Parse a course file's text (its size already checked), with ``source`` in every error."""
    _check_depth(text, source)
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
    return data
