"""The ev3dev backend: a robot on an EV3 brick running ev3dev, through python-ev3dev2.

Layout (ports from the robot profile's ``devices.ev3dev.ports``): two large motors
drive the rear wheels, a motor turns the front steering through a gear, a colour
sensor in reflected-light mode looks down at the line, an ultrasonic sensor looks
ahead, a gyro measures the yaw rate, a touch sensor starts the run. The battery is
read through ev3dev's power-supply class.

Scales: the colour sensor's reflected light is 0..100 with *lighter = larger* (the
NXT's raw value is the other way round); it is reported raw, and the runtime's
calibration (black and white samples) normalises either direction. The ultrasonic
sensor's centimetres are clamped to the port's 0..255 (255 = nothing).

A ``drive: differential`` profile (``hackev``) has two drive motors and no steering
motor: the steering target is ignored and the measured angle reads 0.

The motors run in ``run-direct`` mode (duty cycle = our % power, takes effect at
once); the steering motor is position-controlled with the NXTrike rule
(:mod:`etrobo_dsl.devices.steering`). ``stop_all`` sends ``stop`` with the ``brake``
action to every motor. python-ev3dev2 is imported only when an adapter is created.
"""

from __future__ import annotations

import os
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

from etrobo_dsl.devices.calibrate import CalibrationPrompt
from etrobo_dsl.devices.config import BATTERY_EVERY_S
from etrobo_dsl.devices.hardware import PacedAdapter, motor_power
from etrobo_dsl.devices.port import Reading, Surface
from etrobo_dsl.devices.realtime import Clock, Sleep
from etrobo_dsl.errors import DeviceError
from etrobo_dsl.robot import RobotProfile

#: conventional EV3 wiring, overridden by the profile
DEFAULT_PORTS = {
    "left_motor": "outB", "right_motor": "outC", "steer_motor": "outA",
    "touch": "in1", "gyro": "in2", "light": "in3", "sonar": "in4",
}

_ROLE_NAMES = {
    "left_motor": "left drive motor", "right_motor": "right drive motor", "steer_motor": "steering motor",
    "light": "colour sensor", "sonar": "ultrasonic sensor", "gyro": "gyro sensor", "touch": "touch sensor",
}


def _import_ev3dev2() -> Any:
    import logging

    # ev3dev2.button warns at import when evdev (the brick's buttons) is missing, which is
    # always the case off the brick (rehearsal); we never use the buttons.
    logging.getLogger("ev3dev2.button").addHandler(logging.NullHandler())
    try:
        import ev3dev2  # noqa: F401 - the hardware library, only on demand
        import ev3dev2.motor
        import ev3dev2.power
        import ev3dev2.sensor.lego
    except ImportError as exc:
        raise DeviceError(
            f"the ev3dev backend needs python-ev3dev2 ({exc})",
            hint="pip install 'etrobo-dsl[ev3dev]' on the EV3 brick",
        ) from None
    return ev3dev2


@contextmanager
def _device_root(root: str | None) -> Iterator[None]:
    """Let python-ev3dev2 find devices under ``root`` instead of ``/sys/class``.

    The library reads its class-level ``DEVICE_ROOT_PATH`` only while constructing a
    device (each device keeps its own path), so it is set for construction only.
    """
    import ev3dev2

    previous = ev3dev2.Device.DEVICE_ROOT_PATH
    if root is not None:
        ev3dev2.Device.DEVICE_ROOT_PATH = root
    try:
        yield
    finally:
        ev3dev2.Device.DEVICE_ROOT_PATH = previous


class EV3DevDevice(PacedAdapter):
    """The :class:`~etrobo_dsl.devices.port.Device` port on python-ev3dev2.

    ``sysfs_root`` points the library at another device tree (the fake one in tests
    and rehearsal; on the brick leave it ``None`` for ``/sys/class``; the
    ``ETROBO_EV3_SYSFS`` environment variable sets it too). ``clock``/``sleep`` pace the
    real-time loop (a simulated clock in tests).
    """

    backend = "ev3dev"

    def __init__(
        self,
        profile: RobotProfile,
        *,
        sysfs_root: str | None = None,
        clock: Clock | None = None,
        sleep: Sleep | None = None,
        prompt: CalibrationPrompt | None = None,
        period_s: float | None = None,
    ) -> None:
        self._init_pacing(profile, DEFAULT_PORTS, clock=clock, sleep=sleep, prompt=prompt, period_s=period_s)
        self._steer_now = 0.0  # last measured steering angle, for the position control
        self._running = False
        self._last_sonar = (float("-inf"), 255.0)
        self._last_battery = (float("-inf"), 0.0)
        lib = _import_ev3dev2()
        root = sysfs_root or os.environ.get("ETROBO_EV3_SYSFS")
        self._m: dict[str, Any] = {}
        self._s: dict[str, Any] = {}
        self._modes: dict[int, str] = {}  # sensor -> the mode this adapter set
        with _device_root(root):
            motor_classes = {
                "left_motor": lib.motor.LargeMotor, "right_motor": lib.motor.LargeMotor, "steer_motor": lib.motor.Motor,
            }
            if not self.config.port("steer_motor"):  # a differential drive: two motors only
                del motor_classes["steer_motor"]
            sensor_classes = {
                "light": lib.sensor.lego.ColorSensor, "sonar": lib.sensor.lego.UltrasonicSensor,
                "gyro": lib.sensor.lego.GyroSensor, "touch": lib.sensor.lego.TouchSensor,
            }
            try:
                for role, cls in motor_classes.items():
                    self._m[role] = self._open(cls, role)
                for role, cls in sensor_classes.items():
                    if self.config.port(role):
                        self._s[role] = self._open(cls, role)
                self._battery = self._open_battery(lib)
                for motor in self._m.values():
                    motor.stop_action = "brake"
                    motor.command = "stop"
                self._enc0 = {role: motor.position for role, motor in self._m.items()}
                for role, mode in (("light", "COL-REFLECT"), ("gyro", "GYRO-RATE"), ("touch", "TOUCH"),
                                   ("sonar", "US-DIST-CM")):
                    if role in self._s:
                        self._s[role].mode = mode
                        self._modes[id(self._s[role])] = mode
                # US-DIST-CM reports fixed point (decimals = 1 on the EV3 sensor)
                self._sonar_scale = 10.0 ** -self._s["sonar"].decimals if "sonar" in self._s else 1.0
            except DeviceError:
                self._close_quietly()
                raise
            except Exception as exc:  # noqa: BLE001 - library errors become a clear message
                self._close_quietly()
                raise DeviceError(f"ev3dev: could not set up the robot: {type(exc).__name__}: {exc}") from None
        self.timer.start()

    def _open(self, cls: Any, role: str) -> Any:
        import ev3dev2

        port = self.config.ports[role]
        try:
            return cls(port)
        except ev3dev2.DeviceNotFound:
            where = ev3dev2.Device.DEVICE_ROOT_PATH
            raise DeviceError(
                f"ev3dev: no {_ROLE_NAMES[role]} ({cls.__name__}) found on port {port} (under {where})",
                hint=f"plug it into {port}, or set devices.ev3dev.ports.{role} in the robot profile "
                     f"{self.profile.name!r}",
            ) from None

    def _open_battery(self, lib: Any) -> Any:
        try:
            return lib.power.PowerSupply()
        except lib.DeviceNotFound:
            return None  # battery voltage then reads as the profile's nominal value

    # -- the Device port -------------------------------------------------------
    def read(self) -> Reading:
        now = self.clock()
        m, s = self._m, self._s
        left = float(m["left_motor"].position - self._enc0["left_motor"])
        right = float(m["right_motor"].position - self._enc0["right_motor"])
        steer = (self.steering.angle_deg(m["steer_motor"].position - self._enc0["steer_motor"])
                 if "steer_motor" in m else 0.0)
        light = float(self._value(s["light"], "COL-REFLECT")) if "light" in s else 0.0
        gyro = float(self._value(s["gyro"], "GYRO-RATE")) if "gyro" in s else 0.0
        touch = bool(self._value(s["touch"], "TOUCH")) if "touch" in s else False
        if "sonar" in s and now - self._last_sonar[0] >= self.config.sonar_period_s:
            sonar = self._value(s["sonar"], "US-DIST-CM") * self._sonar_scale
            self._last_sonar = (now, float(min(255.0, max(0.0, round(sonar)))))
        if now - self._last_battery[0] >= BATTERY_EVERY_S:
            volts = (self._battery.measured_voltage / 1e6) if self._battery is not None else float(
                self.profile.section("battery").get("new_v", 9.0))
            self._last_battery = (now, volts)
        battery = self._last_battery[1]
        self._steer_now = steer
        return Reading(
            t_s=self.timer.elapsed_s(), light_raw=light, enc_left_deg=left, enc_right_deg=right,
            steer_deg=steer, sonar_cm=self._last_sonar[1], gyro_dps=gyro, battery_v=battery, touch=touch,
        )

    def _value(self, sensor: Any, mode: str) -> int:
        """``value0`` in ``mode``. The adapter owns the sensors' modes, so it remembers
        the mode it set instead of reading it back every tick (the library's typed
        properties read ``mode`` on every call: one more sysfs read per sensor)."""
        key = id(sensor)
        if self._modes.get(key) != mode:
            sensor.mode = mode
            self._modes[key] = mode
        return int(sensor.value(0))

    def write(self, left_pct: float, right_pct: float, steer_deg: float) -> None:
        m = self._m
        m["left_motor"].duty_cycle_sp = motor_power(left_pct)
        m["right_motor"].duty_cycle_sp = motor_power(right_pct)
        if "steer_motor" in m:
            m["steer_motor"].duty_cycle_sp = motor_power(self.steering.pwm(steer_deg, self._steer_now))
        if not self._running:
            for motor in m.values():
                motor.command = "run-direct"
            self._running = True

    def stop_all(self) -> None:
        errors = []
        for role, motor in self._m.items():
            try:
                motor.command = "stop"
            except Exception as exc:  # noqa: BLE001 - try every motor before reporting
                errors.append(f"{_ROLE_NAMES[role]} on {self.config.ports[role]}: {exc}")
        self._running = False
        if errors:
            raise DeviceError("ev3dev: stop failed for " + "; ".join(errors))

    def calibration_sample(self, surface: Surface) -> float:
        touch = self._s.get("touch")
        return self._calibrate(
            surface,
            read_light=lambda: float(self._value(self._s["light"], "COL-REFLECT")) if "light" in self._s else 0.0,
            touch=(lambda: bool(self._value(touch, "TOUCH"))) if touch is not None else None,
        )

    def close(self) -> None:
        self._close_quietly()

    def _close_quietly(self) -> None:
        for motor in self._m.values():
            try:
                motor.command = "stop"
            except Exception:  # noqa: BLE001 - best effort on the way out
                pass
