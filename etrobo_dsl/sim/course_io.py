"""Reading course files: checked access to YAML values with the file and key in every error.

A course file is a few KB; the limits below refuse a hostile or broken one before it
costs memory or time (docs/courses.md, "Limits"). The raster the light sensor reads is
sized by the mat, the line is sampled every millimetre, so the mat area and the drawn
length bound what a course costs.
"""

from __future__ import annotations

import difflib
import math
from typing import Any, NoReturn


from etrobo_dsl.errors import CourseError

#: bytes of a course file (the shipped R course is 5 KB; the pure-Python YAML reader
#: takes seconds per MB)
MAX_COURSE_BYTES = 256_000
#: nesting of YAML mappings and lists (a course needs 5)
MAX_COURSE_DEPTH = 32
#: every number in a course file: |value| at most this (mm, degrees, seconds)
MAX_COURSE_NUMBER = 1e9
#: each side of the mat, and its area (the official mat is 5460 x 3640 mm, 19.9 m²)
MAX_MAT_SIDE_MM = 20_000.0
MAX_MAT_AREA_MM2 = 40e6
#: drawn length of the main line, the marks, the grey markers and the train track
#: together (the official line is about 17 m)
MAX_DRAWN_MM = 100_000.0
#: width of a drawn line (the official line is 20 mm)
MAX_LINE_WIDTH_MM = 100.0
#: entries of any one list (pieces, gates, boards, polygon points ...)
MAX_ENTRIES = 1000
#: points of one polygon, and boards on a course (boards are checked pairwise for overlap)
MAX_POLYGON_POINTS = 32
MAX_BOARDS = 64
#: cells on a side of an obstacle grid
MAX_GRID_SIZE = 16

_INT_DIGITS = 30  # an integer longer than this cannot be a course value


def parse_yaml(text: str, source: str) -> dict[str, Any]:
    """Parse a course file's text into a mapping, with ``source`` in every error. The
    mapping of a text parsed before comes from the cache (:mod:`etrobo_dsl.yamlcache`),
    without importing PyYAML (:mod:`etrobo_dsl.sim.course_yaml` parses)."""
    if len(text) > MAX_COURSE_BYTES:
        raise CourseError(f"{source}: the course file has {len(text):,} characters; the limit is "
                          f"{MAX_COURSE_BYTES:,}", hint="a course file is a few KB (docs/courses.md, Limits)")
    from etrobo_dsl.yamlcache import cached

    def parse(t: str) -> Any:
        from etrobo_dsl.sim.course_yaml import parse_yaml as parse_text

        return parse_text(t, source)

    data = cached("course", text, parse)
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

    def number(self, value: Any, key: str, what: str = "") -> float:
        """``value`` as a finite float within :data:`MAX_COURSE_NUMBER`, or fail."""
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            self.fail(f"expected a number{what}, found {_show(value)}", key)
        if isinstance(value, float) and not math.isfinite(value):
            self.fail(f"expected a finite number{what}, found {value}", key)
        if abs(value) > MAX_COURSE_NUMBER:
            self.fail(f"{_show(value)} is out of range{what} (at most {MAX_COURSE_NUMBER:g} in size)", key)
        return float(value)

    def num(self, key: str, default: float | None = None, *, positive: bool = False,
            minimum: float | None = None, maximum: float | None = None) -> float:
        if key not in self.data:
            if default is None:
                self.fail("missing (a number is required)", key)
            return float(default)
        value = self.number(self.data[key], key)
        if positive and value <= 0:
            self.fail(f"must be > 0, found {value:g}", key)
        if minimum is not None and value < minimum:
            self.fail(f"must be >= {minimum:g}, found {value:g}", key)
        if maximum is not None and value > maximum:
            self.fail(f"must be <= {maximum:g}, found {value:g}", key)
        return value

    def whole(self, key: str, default: int, lo: int, hi: int) -> int:
        """A whole number in ``lo..hi`` (``size: 0.5`` is refused, not read as 0)."""
        value = self.data.get(key, default)
        if isinstance(value, float) and value.is_integer() and abs(value) <= MAX_COURSE_NUMBER:
            value = int(value)
        if isinstance(value, bool) or not isinstance(value, int):
            self.fail(f"expected a whole number, found {_show(value)}", key)
        if not lo <= value <= hi:
            self.fail(f"must be {lo}..{hi}, found {value}", key)
        return value

    def names(self, key: str) -> list[str]:
        """A string or a list of strings (absent: empty)."""
        value = self.data.get(key) or []
        items = [value] if isinstance(value, str) else value
        if not isinstance(items, list) or not all(isinstance(v, str) for v in items):
            self.fail(f"expected a name or a list of names, found {_show(value)}", key)
        return list(items)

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
        self.bounded(value, key)
        return [Node(v, self.source, f"{base}[{i}]") for i, v in enumerate(value)]

    def bounded(self, value: list[Any], key: str) -> None:
        if len(value) > MAX_ENTRIES:
            self.fail(f"{len(value):,} entries; the limit is {MAX_ENTRIES:,}", key)

    def raw(self, key: str, default: Any = None) -> Any:
        return self.data.get(key, default)

    def points(self, key: str) -> list[tuple[float, float]]:
        value = self.data.get(key)
        if not isinstance(value, list) or len(value) < 3:
            self.fail("expected a list of at least 3 [x, y] points", key)
        if len(value) > MAX_POLYGON_POINTS:
            self.fail(f"{len(value):,} points; the limit is {MAX_POLYGON_POINTS}", key)
        out = []
        for i, p in enumerate(value):
            if not isinstance(p, list) or len(p) != 2:
                self.fail(f"point {i} must be [number, number], found {_show(p)}", key)
            out.append((self.number(p[0], key, f" in point {i}"), self.number(p[1], key, f" in point {i}")))
        return out

    def int_list(self, key: str, lo: int, hi: int, length: int | None = None) -> list[int]:
        value = self.data.get(key)
        if not isinstance(value, list) or not all(isinstance(v, int) and not isinstance(v, bool)
                                                  for v in value):
            self.fail("expected a list of whole numbers", key)
        self.bounded(value, key)
        if length is not None and len(value) != length:
            self.fail(f"expected {length} entries, found {len(value)}", key)
        for v in value:
            if not lo <= v <= hi:
                self.fail(f"entries must be {lo}..{hi}, found {v}", key)
        return list(value)


def _show(value: Any) -> str:
    """A value for a message, cut short (a hostile file may hold megabytes in one value)."""
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."
