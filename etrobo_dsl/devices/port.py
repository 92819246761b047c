"""The device port: the one interface a robot (real or simulated) offers the runtime.

Sign conventions, stated once: motor power in % from -100 (full reverse) to 100 (full
forward); steering angle in degrees, positive = right; encoders in degrees of wheel
rotation, positive = forward; sonar in whole cm, 255 = nothing seen; light is the
sensor's raw value (on the NXT darker = larger).

The simulator (``etrobo_dsl.sim``) implements this port and, besides it, ground truth
that only scoring and traces may use. A hardware adapter implements it on a robot
library. The runtime sees nothing but this port.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal, Protocol, runtime_checkable

Surface = Literal["black", "white"]


@dataclass(slots=True)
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


@runtime_checkable
class Device(Protocol):
    """A robot the runtime can drive.

    The runtime's loop, each control period: ``read()`` → compute → ``write()`` →
    ``sync()``. ``sync`` advances to the next period: the simulator steps its world,
    a real device sleeps until the deadline. ``sync`` returns False when the device
    ends the run by itself (the simulated robot fell or left the course, the stop
    button was pressed). ``stop_all`` must leave every motor stopped whatever state
    the device is in; adapters call it on any error, and the runtime calls it at the
    end of every run.
    """

    period_s: float

    def read(self) -> Reading: ...

    def write(self, left_pct: float, right_pct: float, steer_deg: float) -> None: ...

    def sync(self) -> bool: ...

    def stop_all(self) -> None: ...

    def calibration_sample(self, surface: Surface) -> float:
        """Raw light value over ``surface`` (the device may prompt the user)."""
        ...

    def close(self) -> None: ...
