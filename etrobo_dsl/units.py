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


def number_problem(text: str, value: float, unit: str | None) -> str | None:
    """Why the number written ``text`` (read as ``value``) with ``unit`` is no value, or
    ``None``: "too large" when it, or its value in the canonical unit, is infinite
    (``1e400 mm``, ``1e308 m``); "too small" when it has a non-zero digit but rounds to
    0 (``1e-400 mm``). Every reader of numbers (the .etr parser, YAML, ``--grid``) asks
    this, so overflow and underflow are refused alike everywhere."""
    canonical = value * UNITS[unit][1] if unit in UNITS else value
    if not (math.isfinite(value) and math.isfinite(canonical)):
        return "too large"
    mantissa = text.lower().split("e")[0] if not text.lower().lstrip("+-").startswith("0x") else text
    if canonical == 0 and any(c in "123456789" for c in mantissa):
        return "too small"
    return None


def number_message(text: str, unit: str | None, problem: str) -> str:
    shown = text if len(text) <= 30 else f"{text[:12]}...{text[-8:]} ({len(text)} characters)"
    written = f"{shown} {unit}" if unit else shown
    why = "it overflows to infinity" if problem == "too large" else "it rounds to 0"
    return f"the number {written} is {problem} ({why})"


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
