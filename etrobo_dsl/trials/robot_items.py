"""The robot-profile values a robustness report moves: every number the profile marks
as an **assumption** (docs/robots.md: nobody published it; a team should measure it).

A number is an assumption when the comment on its own line, or on the line of a key
above it (``sim:  # ... every value here is an assumption``), says so. The ``devices``
section (the device backends' ports and periods) is not simulated and is left out, and
so is a value of 0 (a relative step of it is no step). Each becomes an item named
``robot:SECTION.KEY`` probed by a relative step on both sides, within ±``span`` of its
value (the search limit); only the simulated robot moves, the program keeps the profile.

An assumption whose window cannot have the knife-edge margin says why on its own line,
as a strategy's literal does (:mod:`etrobo_dsl.lang.narrow`, the same scanner):
``tread_mm: 150  # assumption  # etrobo: narrow[tread_mm] REASON``; NAME is the key
(``tread_mm``) or its dotted name (``geometry.tread_mm``).
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path
from typing import Any, Iterator, Sequence

import yaml

from etrobo_dsl.errors import CourseError
from etrobo_dsl.locate import is_path, strategy_robot
from etrobo_dsl.trials.robustness import Item

#: the prefix of a robot item's name
PREFIX = "robot:"
#: how far a robot value is searched on each side, relative to its value (±50 %)
DEFAULT_SPAN = 0.5
#: top-level sections of a profile that the simulator does not read
NOT_SIMULATED = ("devices",)
_WORD = "assumption"


def profile_text(name_or_path: str) -> str:
    """The text of a shipped profile (by name) or of a profile file (by path); the
    profile has been loaded (and so checked) before this is called."""
    return Path(profile_path(name_or_path)).read_text(encoding="utf-8")


def _comment(lines: list[str], line: int, column: int) -> str:
    """The comment after column ``column`` (0-based) of line ``line`` (0-based), or ""."""
    if line >= len(lines):
        return ""
    rest = lines[line][column:].strip()
    return rest[1:] if rest.startswith("#") else ""


def _walk(node: Any, lines: list[str], prefix: str, marked: bool) -> Iterator[tuple[str, float, int]]:
    if not isinstance(node, yaml.MappingNode):
        return
    for key, value in node.value:
        if not isinstance(key, yaml.ScalarNode):
            continue
        name = f"{prefix}{key.value}"
        if not prefix and key.value in NOT_SIMULATED:
            continue
        if isinstance(value, yaml.MappingNode):
            here = _WORD in _comment(lines, key.end_mark.line, key.end_mark.column + 1).lower()
            yield from _walk(value, lines, name + ".", marked or here)
        elif isinstance(value, yaml.ScalarNode) and value.tag.endswith((":int", ":float")):
            note = _comment(lines, value.end_mark.line, value.end_mark.column).lower()
            if marked or _WORD in note:
                number = float(yaml.safe_load(value.value))
                if number != 0:
                    yield name, number, value.end_mark.line + 1


def assumptions(text: str) -> list[tuple[str, float]]:
    """(dotted key, value) of every number ``text`` (a profile) marks as an assumption."""
    return [(name, number) for name, number, _ in _located(text)]


def _located(text: str) -> list[tuple[str, float, int]]:
    """(dotted key, value, 1-based line) of every assumption of ``text``."""
    try:
        root = yaml.compose(text, Loader=yaml.SafeLoader)
    except yaml.YAMLError as exc:
        raise CourseError(f"malformed robot profile: not valid YAML: {exc}") from None
    return list(_walk(root, text.splitlines(), "", False))


def profile_path(name_or_path: str) -> str:
    """Where the profile's text is, for a warning's FILE:LINE."""
    if is_path(name_or_path):
        return name_or_path
    return str(resources.files("etrobo_dsl") / "data" / "robots" / f"{name_or_path}.yaml")


def explain_robot(text: str, items: Sequence[Item], path: str = "") -> tuple[dict[str, str], list[str]]:
    """(item name -> reason, warnings): the robot items among ``items`` that a
    ``# etrobo: narrow[NAME] REASON`` comment of the profile ``text`` explains, and a
    warning (``PATH:LINE``) for each malformed comment or one that names no assumption
    on its line."""
    from etrobo_dsl.lang.narrow import _at, find_explanations

    found, warnings = find_explanations(text, path)
    if not found:
        return {}, warnings
    by_line: dict[int, list[str]] = {}
    for name, _, line in _located(text):
        by_line.setdefault(line, []).append(name)
    wanted = {it.name for it in items if it.kind == "robot"}
    explained: dict[str, str] = {}
    for ex in found:
        here = by_line.get(ex.line, [])
        for name in ex.names:
            hits = [key for key in here if name in (key, key.rsplit(".", 1)[-1])]
            if not hits:
                known = ", ".join(here) or "none"
                warnings.append(f"{_at(path, ex.line)}: '# etrobo: narrow[{name}]' names no assumption on its line "
                                f"(assumptions here: {known})")
            for key in hits:
                if PREFIX + key in wanted:
                    explained[PREFIX + key] = ex.reason
    return explained, warnings


def robot_items(strategy: Any, path: str, robot: str | None = None,
                span: float = DEFAULT_SPAN) -> list[Item]:
    """An item per assumption of the robot profile the strategy runs with."""
    name = strategy_robot(strategy, path, robot)
    items = []
    for key, value in assumptions(profile_text(name)):
        half = abs(value) * span
        items.append(Item(PREFIX + key, "robot", value, None, value - half, value + half,
                          range_is_limit=True))
    return items
