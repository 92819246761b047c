"""Physical units and dimensions.

Every physical value in a strategy carries a unit. The mechanisms work in fixed
canonical units: mm, deg, s, % (power), mm/s, deg/s, and plain numbers.
"""

from __future__ import annotations

import math
from enum import Enum


class Dim(str, Enum):
    LENGTH = "length"
    ANGLE = "angle"
    TIME = "time"
    PERCENT = "percent"
    SPEED = "speed"
    ANGULAR_SPEED = "angular_speed"
    NUMBER = "number"  # dimensionless (gains, counts, ratios)

    def __str__(self) -> str:  # pragma: no cover - trivial
        return self.value


#: unit symbol -> (dimension, factor to the canonical unit of that dimension)
UNITS: dict[str, tuple[Dim, float]] = {
    "mm": (Dim.LENGTH, 1.0),
    "cm": (Dim.LENGTH, 10.0),
    "m": (Dim.LENGTH, 1000.0),
    "deg": (Dim.ANGLE, 1.0),
    "rad": (Dim.ANGLE, 180.0 / math.pi),
    "ms": (Dim.TIME, 0.001),
    "s": (Dim.TIME, 1.0),
    "%": (Dim.PERCENT, 1.0),
    "mm/s": (Dim.SPEED, 1.0),
    "cm/s": (Dim.SPEED, 10.0),
    "m/s": (Dim.SPEED, 1000.0),
    "deg/s": (Dim.ANGULAR_SPEED, 1.0),
    "rad/s": (Dim.ANGULAR_SPEED, 180.0 / math.pi),
}

#: canonical unit symbol of each dimension (what the mechanisms receive)
CANONICAL: dict[Dim, str] = {
    Dim.LENGTH: "mm",
    Dim.ANGLE: "deg",
    Dim.TIME: "s",
    Dim.PERCENT: "%",
    Dim.SPEED: "mm/s",
    Dim.ANGULAR_SPEED: "deg/s",
    Dim.NUMBER: "",
}


def dimension_of(unit: str | None) -> Dim:
    """Dimension of a unit symbol; ``None`` means a bare number."""
    if unit is None:
        return Dim.NUMBER
    try:
        return UNITS[unit][0]
    except KeyError:
        raise KeyError(unit) from None


def to_canonical(value: float, unit: str | None) -> float:
    """Convert ``value unit`` to the canonical unit of its dimension."""
    if unit is None:
        return float(value)
    return float(value) * UNITS[unit][1]


def from_canonical(value: float, unit: str | None) -> float:
    if unit is None:
        return float(value)
    return float(value) / UNITS[unit][1]


def units_of(dim: Dim) -> list[str]:
    return [u for u, (d, _) in UNITS.items() if d is dim]


def format_quantity(value: float, unit: str | None) -> str:
    """Canonical text form: ``15 mm``, ``0.5``, ``-30 %``."""
    text = repr(float(value))
    if text.endswith(".0"):
        text = text[:-2]
    return text if unit is None else f"{text} {unit}"
