"""The mechanisms' front end: device readings in, actuator commands out.

The engine calls, every control period::

    frontend.update(device.read(), tick)   # fill the Tick (light, encoders, odometry...)
    ... detectors, transitions, action.step(tick) ...
    device.write(*frontend.output(tick))   # battery compensation and robot limits

``robot`` is the flat dict of robot constants that every mechanism receives (see
:func:`robot_constants`).
"""

from __future__ import annotations

from typing import Any, Mapping

from etrobo_dsl.devices.port import Reading
from etrobo_dsl.mechanisms.base import Tick
from etrobo_dsl.mechanisms.control.battery import compensation_factor
from etrobo_dsl.mechanisms.control.normalise import Normaliser
from etrobo_dsl.mechanisms.control.odometry import OdometryEstimator

#: robot constants every mechanism may rely on, with the values used when a profile
#: leaves one out (NXTrike, docs/facts.md / nxtrike.yaml)
DEFAULTS: dict[str, float] = {
    "wheel_diameter_mm": 81.6,
    "tread_mm": 150.0,
    "wheelbase_mm": 170.0,
    "sensor_offset_mm": 60.0,
    "steer_limit_deg": 80.0,
    "power_limit_pct": 100.0,
    "nominal_v": 9.0,
    "period_s": 0.004,
}


def robot_constants(profile_data: Mapping[str, Any]) -> dict[str, float]:
    """Flatten a robot profile's ``geometry``, ``limits``, ``motor`` and ``steering``
    numbers into the dict the mechanisms take (``period_ms`` becomes ``period_s``). A
    ``drive: differential`` profile adds ``differential = 1`` and a steering limit of 0."""
    out = dict(DEFAULTS)
    for section in ("geometry", "limits", "motor", "steering"):
        values = profile_data.get(section) or {}
        if isinstance(values, Mapping):
            for key, value in values.items():
                if isinstance(value, (int, float)) and not isinstance(value, bool):
                    out[str(key)] = float(value)
    if isinstance(profile_data.get("period_ms"), (int, float)):
        out["period_s"] = float(profile_data["period_ms"]) / 1000.0
    if profile_data.get("drive") == "differential":
        # no steering motor: the front end sends 0 deg; mechanisms turn by wheel speeds
        out["differential"] = 1.0
        out["steer_limit_deg"] = 0.0
    return out


class FrontEnd:
    """Fills a :class:`Tick` from a device :class:`Reading` and limits the outputs."""

    __slots__ = ("robot", "normalise", "threshold", "_odo", "_prev_t", "_started",
                 "_factor", "_nominal_v", "_power_limit", "_steer_limit", "_period",
                 "compensate_battery", "_black", "_scale", "_battery_seen")

    def __init__(self, robot: Mapping[str, float], black_raw: float, white_raw: float,
                 threshold: float = 0.5, *, compensate_battery: bool = True) -> None:
        self.robot = {**DEFAULTS, **robot}
        self.normalise = Normaliser(black_raw, white_raw)
        self._black = self.normalise.black_raw
        self._scale = 1.0 / (self.normalise.white_raw - self.normalise.black_raw)
        self._battery_seen = False
        self.threshold = float(threshold)  # normalised 0..1 (REQ03-04)
        r = self.robot
        self._odo = OdometryEstimator(r["wheel_diameter_mm"], r["tread_mm"])
        self._nominal_v = r["nominal_v"]
        self._power_limit = r["power_limit_pct"]
        self._steer_limit = r["steer_limit_deg"]
        self._period = r["period_s"]
        self._prev_t = 0.0
        self._started = False
        self._factor = 1.0
        self.compensate_battery = compensate_battery

    def update(self, reading: Reading, tick: Tick) -> None:
        """Copy one reading into ``tick``: normalised light, encoders, odometry, dt."""
        t = reading.t_s
        if self._started:
            dt = t - self._prev_t
            tick.dt_s = dt if dt > 0.0 else self._period
        else:
            tick.dt_s = self._period
            self._started = True
            tick.robot = self.robot
            tick.threshold = self.threshold
        self._prev_t = t
        tick.t_s = t
        raw = reading.light_raw
        tick.light_raw = raw
        tick.light = (raw - self._black) * self._scale  # REQ03-03, see Normaliser
        el, er = reading.enc_left_deg, reading.enc_right_deg
        tick.enc_left_deg = el
        tick.enc_right_deg = er
        tick.steer_deg = reading.steer_deg
        tick.sonar_cm = reading.sonar_cm
        tick.gyro_dps = reading.gyro_dps
        v = reading.battery_v
        tick.touch = reading.touch
        self._odo.update(tick.odo, el, er, tick.dt_s)
        if v != tick.battery_v or not self._battery_seen:  # the factor only when it changes
            tick.battery_v = v
            self._battery_seen = True
            if self.compensate_battery:
                self._factor = compensation_factor(self._nominal_v, v)

    def output(self, tick: Tick) -> tuple[float, float, float]:
        """(left_pct, right_pct, steer_deg): REQ03-05 battery compensation, then limits."""
        f, lim = self._factor, self._power_limit
        s, slim = tick.steer_deg_cmd, self._steer_limit
        if s > slim:
            s = slim
        elif s < -slim:
            s = -slim
        # compensate() inline (two calls fewer per tick): the same product and clamp
        left, right = tick.left_pct * f, tick.right_pct * f
        left = lim if left > lim else (-lim if left < -lim else left)
        right = lim if right > lim else (-lim if right < -lim else right)
        return left, right, s
