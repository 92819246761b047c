"""Battery compensation (REQ03-05: motor output independent of the battery level).

The motors' speed scales with the battery voltage (docs/facts.md), so the requested power
is scaled by nominal / measured voltage and clamped to the power limit. A measured
voltage of 0 or less (no reading) leaves the request unchanged.
"""

from __future__ import annotations


def compensation_factor(nominal_v: float, measured_v: float, max_factor: float = 1.5) -> float:
    """nominal / measured, at most ``max_factor`` (a dying battery is not chased)."""
    if measured_v <= 0.0:
        return 1.0
    return min(nominal_v / measured_v, max_factor)


def compensate(power_pct: float, factor: float, limit_pct: float = 100.0) -> float:
    """Scale a requested power by ``factor`` and clamp it to +-``limit_pct``."""
    p = power_pct * factor
    if p > limit_pct:
        return limit_pct
    if p < -limit_pct:
        return -limit_pct
    return p
