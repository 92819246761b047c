"""The per-tick snapshot every mechanism reads and writes: :class:`Tick` and :class:`Odometry`.

Import them from :mod:`etrobo_dsl.mechanisms.base` (which re-exports them beside
``Action`` and ``Detector``). They live in a module of their own so that the optional
compiled build (``etrobo_dsl/compiled.py``) can compile them: the compiled mechanisms then
read and write their fields as C doubles, not through Python's attribute lookup. Nothing
derives from them; a user's primitive reads and writes their fields as before, in either
build (a float field given an int keeps the int in the pure build and stores it as a
float in the compiled one).

Units: mm, deg, s, % power, normalised light (0 = black, 1 = white). Steering angle
+ = right; power + = forward; heading + = clockwise (turning right).
"""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(slots=True)
class Odometry:
    """Self-position estimate (seed: wheel distance = diameter x pi x encoder / 360)."""

    left_mm: float = 0.0
    right_mm: float = 0.0
    distance_mm: float = 0.0  # body distance = (left + right) / 2, re-anchorable
    heading_deg: float = 0.0  # + = turned right
    x_mm: float = 0.0
    y_mm: float = 0.0
    speed_mm_s: float = 0.0


@dataclass(slots=True)
class Tick:
    """One control period as the mechanisms see it.

    Inputs are filled by the runtime before the mechanisms run; mechanisms write the
    outputs (``left_pct``, ``right_pct``, ``steer_deg_cmd``). The runtime then applies
    battery compensation and limits and writes the device port.
    """

    t_s: float = 0.0
    dt_s: float = 0.004
    light: float = 1.0  # normalised, 0 = black .. 1 = white
    light_raw: float = 0.0
    threshold: float = 0.5  # normalised line-edge threshold
    sonar_cm: float = 255.0
    gyro_dps: float = 0.0
    battery_v: float = 9.0
    touch: bool = False
    enc_left_deg: float = 0.0
    enc_right_deg: float = 0.0
    steer_deg: float = 0.0  # measured
    odo: Odometry = field(default_factory=Odometry)
    # outputs
    left_pct: float = 0.0
    right_pct: float = 0.0
    steer_deg_cmd: float = 0.0
    # robot constants the mechanisms may need (filled once from the robot profile)
    robot: dict[str, float] = field(default_factory=dict)
