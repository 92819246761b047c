"""Robot profiles: data files describing a robot's geometry, limits, motors and sensors.

Shipped profiles live in ``etrobo_dsl/data/robots/NAME.yaml``; a path to a YAML file
works too. Pure YAML, no numpy: the linter uses this for robot-dependent limits.

A profile declares its ``drive`` (docs/robots.md): ``steered_trike`` (two driven rear
wheels and a steered front wheel, the NXTrike; the default) or ``differential`` (two
driven wheels and a free caster; it turns by wheel speeds and can spin on the spot).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from importlib import resources
from pathlib import Path
from typing import Any

import yaml

from etrobo_dsl.errors import CourseError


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
    """Load a shipped profile by name or a profile file by path."""
    path = Path(name_or_path)
    if path.suffix in (".yaml", ".yml") and path.exists():
        text = path.read_text(encoding="utf-8")
    else:
        res = resources.files("etrobo_dsl") / "data" / "robots" / f"{name_or_path}.yaml"
        if not res.is_file():
            known = ", ".join(shipped_robots())
            raise CourseError(f"unknown robot profile {name_or_path!r} (known: {known})")
        text = res.read_text(encoding="utf-8")
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        raise CourseError(f"robot profile {name_or_path!r} is not valid YAML: {exc}") from None
    if not isinstance(data, dict) or "name" not in data:
        raise CourseError(f"robot profile {name_or_path!r} must be a mapping with a 'name'")
    _check_drive(name_or_path, data)
    return RobotProfile(str(data["name"]), data)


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
