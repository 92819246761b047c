"""A stand-in for ``libraspike_art_python``, the compiled serial layer under
etrobo-python's ``raspike_art`` backend (it talks to the SPIKE hub over USB and is not
on PyPI). It is the lowest level the library allows us to replace: every etrobo-python
device object above it is the library's own. The fake hub turns each motor's power
into counts and records every call."""

from __future__ import annotations

import enum
import time
import types
from typing import Any


class pbio_port(enum.IntEnum):  # noqa: N801 - the binding's names
    ID_A = 0
    ID_B = 1
    ID_C = 2
    ID_D = 3
    ID_E = 4
    ID_F = 5


class pbio_color(enum.IntEnum):  # noqa: N801
    BLACK = 0
    RED = 1
    GREEN = 2
    ORANGE = 3


class hub_button(enum.IntEnum):  # noqa: N801
    LEFT = 0
    RIGHT = 1
    BT = 2
    CENTER = 3


class pup_direction(enum.IntEnum):  # noqa: N801
    CLOCKWISE = 0
    COUNTERCLOCKWISE = 1


sound = types.SimpleNamespace(MANUAL_STOP=0)


class FakeHub:
    def __init__(self) -> None:
        self.calls: list[tuple[str, Any]] = []
        self.powers: dict[int, list[int]] = {}
        self.directions: dict[int, int] = {}
        self.counts: dict[int, float] = {}
        self.reflection = 42
        self.distance_mm = 2000
        self.yaw_dps = 12.0
        self.opened: str | None = None

    def module(self) -> types.ModuleType:
        m = types.ModuleType("libraspike_art_python")
        hub = self
        m.pbio_port, m.pbio_color, m.hub_button = pbio_port, pbio_color, hub_button
        m.pup_direction, m.sound = pup_direction, sound

        def open_usb(port: str) -> object:
            hub.opened = port
            return object()

        m.raspike_open_usb_communication = open_usb
        m.raspike_prot_init = lambda desc: None
        m.raspike_prot_receive = lambda: time.sleep(0.002)
        m.pup_motor_get_device = lambda port: int(port)
        m.pup_motor_setup = lambda dev, direction, reset: hub.directions.__setitem__(dev, int(direction))
        m.pup_motor_get_count = lambda dev: int(hub.counts.get(dev, 0))
        m.pup_motor_reset_count = lambda dev: hub.counts.__setitem__(dev, 0)

        def set_power(dev: int, power: int) -> None:
            hub.powers.setdefault(dev, []).append(int(power))
            hub.counts[dev] = hub.counts.get(dev, 0) + power * 0.1

        m.pup_motor_set_power = set_power
        m.pup_motor_stop = lambda dev: hub.powers.setdefault(dev, []).append(0)
        m.pup_motor_brake = lambda dev: None
        m.pup_color_sensor_get_device = lambda port: int(port)
        m.pup_color_sensor_reflection = lambda dev: hub.reflection
        m.pup_color_sensor_ambient = lambda dev: 0
        m.pup_color_sensor_rgb = lambda dev: (0, 0, 0)
        m.pup_force_sensor_get_device = lambda port: int(port)
        m.pup_force_sensor_touched = lambda dev: False
        m.pup_ultrasonic_sensor_get_device = lambda port: int(port)
        m.pup_ultrasonic_sensor_distance = lambda dev: hub.distance_mm
        m.pup_ultrasonic_sensor_presence = lambda dev: False
        m.hub_imu_get_angular_velocity = lambda: (0.0, 0.0, hub.yaw_dps)
        m.hub_imu_get_acceleration = lambda: (0.0, 0.0, 9.8)
        m.hub_battery_get_voltage = lambda: 8100
        m.hub_battery_get_current = lambda: 150
        m.hub_button_is_pressed = lambda button: False
        m.hub_light_on_color = lambda color: None
        m.hub_speaker_play_tone = lambda f, d: None
        m.hub_speaker_set_volume = lambda v: None
        return m
