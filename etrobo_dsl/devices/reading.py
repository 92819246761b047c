"""One sensor snapshot, :class:`Reading`: what a device's ``read()`` returns every period.

Import it from :mod:`etrobo_dsl.devices.port`, which re-exports it beside the
``Device`` protocol. It lives in a module of its own so that the optional compiled
build (``etrobo_dsl/compiled.py``) can compile it: the simulator then fills it and the
front end reads it as C doubles. A hardware adapter builds it as before, in either
build (a float field given an int keeps the int in the pure build and stores it as a
float in the compiled one; there a field given a value of another type is a
``TypeError`` at once). It is a dataclass (fields, repr, equality, ``replace``) with its
own ``__init__``: the one ``dataclasses`` writes would run interpreted in either build.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(slots=True, init=False)  # its own __init__: compiled, a reading a tick is cheap
class Reading:
    """One snapshot of every sensor, taken at the start of a control period."""

    t_s: float  # device clock since the run started
    light_raw: float  # raw reflected-light value (scale per robot profile)
    enc_left_deg: float  # rear-left wheel encoder, 1 count = 1 deg
    enc_right_deg: float  # rear-right wheel encoder
    steer_deg: float  # measured front steering angle (+ right)
    sonar_cm: float  # 0..255, 255 = nothing; refreshed no faster than the sensor allows
    gyro_dps: float  # yaw rate, + = turning right
    battery_v: float  # battery voltage
    touch: bool  # touch button pressed

    def __init__(self, t_s: float, light_raw: float, enc_left_deg: float, enc_right_deg: float,
                 steer_deg: float, sonar_cm: float, gyro_dps: float, battery_v: float,
                 touch: bool) -> None:
        self.t_s = t_s
        self.light_raw = light_raw
        self.enc_left_deg = enc_left_deg
        self.enc_right_deg = enc_right_deg
        self.steer_deg = steer_deg
        self.sonar_cm = sonar_cm
        self.gyro_dps = gyro_dps
        self.battery_v = battery_v
        self.touch = touch
