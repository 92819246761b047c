"""Steering motor position control shared by the hardware adapters.

The front wheel is turned by a motor through a worm gear. The organisers' NXTrike
library drives it with a saturated P rule (docs/facts.md): steering motor PWM =
clamp(3 x error, 30..75) with the error in steering-motor encoder counts (8 counts per
steering degree, as the simulator models it), limit +-80 deg. Below a small dead band
the motor is stopped: at the 30 % floor the motor moves most of a degree per 10 ms
period, so a tighter band would make it hunt around the target.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True, slots=True)
class SteeringRule:
    counts_per_deg: float = 8.0  # docs/facts.md: 8 encoder counts per steering degree
    p_gain: float = 3.0  # docs/facts.md: PWM = clamp(3 x error, 30..75)
    pwm_min: float = 30.0
    pwm_max: float = 75.0
    limit_deg: float = 80.0  # docs/facts.md: +-80 deg
    deadband_deg: float = 1.0  # assumption: within 1 deg the steering is "there"

    @classmethod
    def from_profile(cls, steering: dict[str, float], limit_deg: float | None = None) -> "SteeringRule":
        """Build from a profile's ``steering:`` mapping (missing keys keep the NXTrike values)."""
        base = cls()
        return cls(
            counts_per_deg=steering.get("counts_per_deg", base.counts_per_deg),
            p_gain=steering.get("p_gain", base.p_gain),
            pwm_min=steering.get("pwm_min", base.pwm_min),
            pwm_max=steering.get("pwm_max", base.pwm_max),
            limit_deg=limit_deg if limit_deg is not None else steering.get("limit_deg", base.limit_deg),
            deadband_deg=steering.get("deadband_deg", base.deadband_deg),
        )

    def angle_deg(self, counts: float) -> float:
        """Steering angle from the steering motor's encoder counts."""
        return counts / self.counts_per_deg

    def pwm(self, target_deg: float, measured_deg: float) -> float:
        """Steering motor power in % (sign = direction) to move toward ``target_deg``."""
        target = max(-self.limit_deg, min(self.limit_deg, target_deg))
        error = target - measured_deg
        if abs(error) < self.deadband_deg:
            return 0.0
        magnitude = max(self.pwm_min, min(self.pwm_max, self.p_gain * abs(error) * self.counts_per_deg))
        return magnitude if error > 0 else -magnitude
