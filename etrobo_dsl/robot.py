"""Robot profiles: data files describing a robot's geometry, limits, motors and sensors.

Shipped profiles live in ``etrobo_dsl/data/robots/NAME.yaml``; a path to a YAML file
works too. Pure YAML, no numpy: the linter uses this for robot-dependent limits.

A profile declares its ``drive`` (docs/robots.md): ``steered_trike`` (two driven rear
wheels and a steered front wheel, the NXTrike; the default) or ``differential`` (two
driven wheels and a free caster; it turns by wheel speeds and can spin on the spot).
"""

from __future__ import annotations

import copy
from dataclasses import dataclass
from functools import lru_cache
from importlib import resources
from pathlib import Path
from typing import Any, Mapping

from etrobo_dsl.errors import CourseError
from etrobo_dsl.fileio import input_problem
from etrobo_dsl.locate import is_path


STEERED_TRIKE = "steered_trike"
DIFFERENTIAL = "differential"
#: the drives a profile may declare
DRIVES: tuple[str, ...] = (STEERED_TRIKE, DIFFERENTIAL)
#: geometry a differential profile must give (the simulator and odometry need them)
_DIFFERENTIAL_NEEDS = ("wheel_diameter_mm", "tread_mm", "caster_mm")


@dataclass(frozen=True)
class RobotProfile:
    name: str
    data: dict[str, Any]

    @property
    def period_s(self) -> float:
        return float(self.data.get("period_ms", 4)) / 1000.0

    @property
    def drive(self) -> str:
        """``steered_trike`` or ``differential`` (validated when the profile loads)."""
        return str(self.data.get("drive", STEERED_TRIKE))

    @property
    def differential(self) -> bool:
        return self.drive == DIFFERENTIAL

    @property
    def limits(self) -> dict[str, float]:
        return {k: float(v) for k, v in self.data.get("limits", {}).items()}

    @property
    def sensors(self) -> tuple[str, ...]:
        return tuple(self.data.get("sensors", ()))

    def section(self, key: str) -> dict[str, Any]:
        value = self.data.get(key, {})
        return dict(value) if isinstance(value, dict) else {}


def shipped_robots() -> list[str]:
    root = resources.files("etrobo_dsl") / "data" / "robots"
    return sorted(p.name[:-5] for p in root.iterdir() if p.name.endswith(".yaml"))


@lru_cache(maxsize=16)
def load_robot(name_or_path: str) -> RobotProfile:
    """Load a shipped profile by name or a profile file by path (see :mod:`etrobo_dsl.locate`).

    A path that is not there, or a file that is not a profile, is a
    :class:`CourseError` naming the path and saying which of the two it is.
    """
    path = Path(name_or_path)
    if is_path(name_or_path):
        what = f"robot profile file {name_or_path!r}"
        problem = input_problem(path)
        if problem is not None:  # a FIFO would hang the read: named, never opened
            raise CourseError(f"{what} not found" if problem == "no such file" else f"{what}: {problem}",
                              hint="give a .yaml robot profile or a shipped robot name: "
                              + ", ".join(shipped_robots()))
        try:
            text = path.read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError) as exc:
            raise CourseError(f"malformed {what}: cannot read it as UTF-8 text ({exc})") from None
    else:
        what = f"robot profile {name_or_path!r}"
        res = resources.files("etrobo_dsl") / "data" / "robots" / f"{name_or_path}.yaml"
        if not res.is_file():
            known = ", ".join(shipped_robots())
            raise CourseError(f"unknown robot profile {name_or_path!r} (known: {known})")
        text = res.read_text(encoding="utf-8")
    from etrobo_dsl.yamlcache import cached

    data = cached("robot", text, lambda t: _parse_profile(t, what))
    if not isinstance(data, dict) or "name" not in data:
        raise CourseError(f"malformed {what}: it must be a mapping with a 'name'",
                          hint="the shipped profiles in etrobo_dsl/data/robots/ show the format")
    _check_drive(name_or_path, data)
    return RobotProfile(str(data["name"]), data)


def _parse_profile(text: str, what: str) -> Any:
    """A profile's YAML; :class:`CourseError` naming ``what`` and the position."""
    import yaml

    try:
        return _load_yaml(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        at = f" (line {mark.line + 1}, column {mark.column + 1})" if mark is not None else ""
        problem = getattr(exc, "problem", None) or "a YAML error"
        raise CourseError(f"malformed {what}: not valid YAML{at}: {problem}") from None


def _load_yaml(text: str) -> Any:
    """``yaml.safe_load`` through libyaml when PyYAML has it (a profile loads in a
    fifth of the time); a text libyaml refuses is read again by the pure-Python loader,
    whose error message (and position) is the one reported."""
    import yaml  # here, not at the top: a profile read from the cache needs no parser

    fast = getattr(yaml, "CSafeLoader", None)
    if fast is not None:
        try:
            return yaml.load(text, Loader=fast)  # noqa: S506 - libyaml's SafeLoader
        except yaml.YAMLError:
            pass
    return yaml.safe_load(text)


def _check_drive(where: str, data: dict[str, Any]) -> None:
    """The ``drive:`` key and the geometry its kind needs, with a clear message."""
    drive = data.get("drive", STEERED_TRIKE)
    if drive not in DRIVES:
        raise CourseError(f"robot profile {where!r}: drive: {drive!r} is not a drive",
                          hint="use one of: " + ", ".join(DRIVES))
    if drive != DIFFERENTIAL:
        return
    geo = data.get("geometry")
    geo = geo if isinstance(geo, dict) else {}
    for key in _DIFFERENTIAL_NEEDS:
        value = geo.get(key)
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise CourseError(f"robot profile {where!r}: geometry.{key} must be a number for a "
                              "differential drive", hint="see docs/robots.md for the profile format")
        if key != "caster_mm" and value <= 0:
            raise CourseError(f"robot profile {where!r}: geometry.{key} must be positive")
    if geo["caster_mm"] == 0:
        raise CourseError(f"robot profile {where!r}: geometry.caster_mm must not be 0 "
                          "(the caster sits ahead of (+) or behind (-) the wheel axle)")


def with_values(profile: RobotProfile, values: Mapping[str, float]) -> RobotProfile:
    """``profile`` with the numbers at the dotted keys of ``values`` replaced
    (``{"motor.time_constant_s": 0.08}``); the profile itself is not changed. A key that
    is not a number of the profile is a :class:`CourseError` naming it."""
    if not values:
        return profile
    data = copy.deepcopy(profile.data)
    for dotted, value in values.items():
        *parents, last = dotted.split(".")
        node: Any = data
        for key in parents:
            node = node.get(key) if isinstance(node, dict) else None
        old = node.get(last) if isinstance(node, dict) else None
        if isinstance(old, bool) or not isinstance(old, (int, float)):
            raise CourseError(f"robot profile {profile.name!r}: {dotted} is not a number of the profile",
                              hint="name a numeric key with dots, e.g. motor.time_constant_s")
        node[last] = float(value)
    return RobotProfile(profile.name, data)
