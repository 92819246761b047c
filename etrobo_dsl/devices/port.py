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

from typing import Literal, Protocol, runtime_checkable

# the snapshot lives in its own module (compiled in the optional compiled build)
from etrobo_dsl.devices.reading import Reading

__all__ = ["Device", "Reading", "Surface"]

Surface = Literal["black", "white"]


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
