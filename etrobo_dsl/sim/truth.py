"""Ground truth of a simulated run: what scoring and traces see and strategies never do."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class Truth:
    """Pose of the rear-axle centre in the course frame (heading counter-clockwise from +x,
    continuous: it is not wrapped to ±180 deg, so turns can be counted)."""

    t_s: float
    x_mm: float
    y_mm: float
    heading_deg: float
    speed_mm_s: float
    steer_deg: float
    boards: tuple[str, str, str]  # board under the front, rear-left, rear-right wheel ("" = mat)
    contacts: tuple[str, ...]     # obstacles and "train" touched so far
    ended: bool
    failure: dict[str, Any] | None
    gates: tuple[str, ...] = ()   # gates passed so far, in order

    @property
    def pose(self) -> tuple[float, float, float]:
        return (self.x_mm, self.y_mm, self.heading_deg)
