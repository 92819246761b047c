"""``--start`` and ``--from-item``: start a simulated run mid-course.

``--start s=14250mm`` puts the rear axle on the line at that course distance, heading
along it; ``--start 1200mm,800mm,90deg`` at a pose in the course frame (x, y, heading
counter-clockwise from +x, docs/courses.md). Every value carries its unit, as in a
strategy. ``--from-item NAME`` starts the plan at that item, skipping the ones before.
"""

from __future__ import annotations

import dataclasses
import math
import re
from typing import Any

from etrobo_dsl.errors import UsageError
from etrobo_dsl.units import UNITS, Dim

__all__ = ["parse_start", "plan_from"]

_QUANTITY = re.compile(r"\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*([a-z%/]*)\s*\Z")



def _quantity(text: str, dim: Dim, what: str, option: str) -> float:
    m = _QUANTITY.match(text)
    if not m:
        raise UsageError(f"{option}: {what} {text.strip()!r} is not a number with a unit")
    unit = m.group(2)
    if not unit:
        example = "14250mm" if dim is Dim.LENGTH else "90deg"
        raise UsageError(f"{option}: {what} {text.strip()!r} has no unit",
                         hint=f"write it with one, e.g. {example}")
    if unit not in UNITS or UNITS[unit][0] is not dim:
        raise UsageError(f"{option}: {what} {text.strip()!r}: '{unit}' is not a unit of {dim.value}")
    value = float(m.group(1)) * UNITS[unit][1]
    if not math.isfinite(value):
        raise UsageError(f"{option}: {what} {text.strip()!r} is not finite")
    return value


def parse_start(text: str, option: str = "--start") -> float | tuple[float, float, float]:
    """``s=14250mm`` → 14250.0; ``1200mm,800mm,90deg`` → (1200.0, 800.0, 90.0)."""
    text = text.strip()
    if text.startswith("s="):
        s = _quantity(text[2:], Dim.LENGTH, "the course distance", option)
        if s < 0:
            raise UsageError(f"{option}: the course distance must be 0 or more, got {text[2:]}")
        return s
    parts = text.split(",")
    if len(parts) != 3:
        raise UsageError(f"{option} {text!r}: expected s=DISTANCE or X,Y,HEADING",
                         hint="e.g. --start s=14250mm, or --start 1200mm,800mm,90deg")
    return (_quantity(parts[0], Dim.LENGTH, "x", option), _quantity(parts[1], Dim.LENGTH, "y", option),
            _quantity(parts[2], Dim.ANGLE, "the heading", option))


def plan_from(strategy: Any, item: str) -> Any:
    """``strategy`` with its plan starting at the item named ``item``."""
    names = [getattr(p, "name", None) or getattr(p, "label", None) for p in strategy.plan]
    if item not in names:
        known = ", ".join(str(n) for n in names if n)
        raise UsageError(f"--from-item: the plan has no item {item!r}",
                         hint=f"the plan's items: {known}" if known else None)
    return dataclasses.replace(strategy, plan=tuple(strategy.plan[names.index(item):]))
