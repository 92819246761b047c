"""Robot profiles: data files describing a robot's geometry, limits, motors and sensors.

Shipped profiles live in ``etrobo_dsl/data/robots/NAME.yaml``; a path to a YAML file
works too. Pure YAML, no numpy: the linter uses this for robot-dependent limits.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from importlib import resources
from pathlib import Path
from typing import Any

import yaml

from etrobo_dsl.errors import CourseError
from etrobo_dsl.fileio import input_problem


@dataclass(frozen=True)
class RobotProfile:
    name: str
    data: dict[str, Any]

    @property
    def period_s(self) -> float:
        return float(self.data.get("period_ms", 4)) / 1000.0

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
    if path.suffix in (".yaml", ".yml") and (path.exists() or path.is_symlink()):
        problem = input_problem(path)
        if problem is not None:  # a FIFO would hang the read
            raise CourseError(f"{path}: cannot read the robot profile: {problem}")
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
    return RobotProfile(str(data["name"]), data)
