"""Device settings from a robot profile's ``devices:`` section.

A profile names, per backend, which port each motor and sensor is plugged into, the
control period the backend runs at, and which sensors that robot really has::

    devices:
      ev3dev:
        period_ms: 10
        ports: {left_motor: outB, right_motor: outC, steer_motor: outA,
                light: in3, sonar: in4, gyro: in2, touch: in1}

A ``drive: differential`` robot has no steering motor: its ``steer_motor`` is ``null``
(or left out) and the adapter sends 0 deg and reports 0 deg. An ``arm_motor`` may be
named (the official simulator's robot has one on A); the adapters leave it alone.

A port set to ``null`` (or left out, for a sensor) means "not fitted": the adapter
then reports the port's neutral value (sonar 255 = nothing, gyro 0, touch released)
and the sensor is missing from :attr:`DeviceConfig.sensors`, so ``run`` refuses a
strategy that needs it before anything moves.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from etrobo_dsl.errors import DeviceError
from etrobo_dsl.robot import RobotProfile

#: roles a profile may assign to a port; the drive motors are required, the steering
#: motor on a steered trike only (a differential robot has none); the arm is optional
MOTOR_ROLES = ("left_motor", "right_motor", "steer_motor")
OTHER_ROLES = ("arm_motor",)
SENSOR_ROLES = ("light", "sonar", "gyro", "touch")

#: the battery changes slowly: adapters read it once a second, not every period
BATTERY_EVERY_S = 1.0

#: port sensor names the adapters always provide when the motors are there
_ALWAYS = ("encoders", "battery")


@dataclass(frozen=True)
class DeviceConfig:
    """What one backend needs to know about one robot."""

    backend: str
    period_s: float
    ports: dict[str, str]  # role -> port name, only fitted ones
    steering: dict[str, float]
    light: dict[str, float]
    sonar_period_s: float
    options: dict[str, Any] = field(default_factory=dict)

    @property
    def sensors(self) -> tuple[str, ...]:
        """Profile sensor names this robot has on this backend."""
        fitted = tuple(r for r in SENSOR_ROLES if r in self.ports)
        steering = ("steering",) if "steer_motor" in self.ports else ()
        return _ALWAYS[:1] + steering + _ALWAYS[1:] + fitted

    def port(self, role: str) -> str | None:
        return self.ports.get(role)


def _as_float(section: dict[str, Any], key: str, default: float) -> float:
    value = section.get(key, default)
    try:
        return float(value)
    except (TypeError, ValueError):
        raise DeviceError(f"robot profile: {key} must be a number, got {value!r}") from None


def device_config(profile: RobotProfile, backend: str, defaults: dict[str, str]) -> DeviceConfig:
    """Read the ``devices.BACKEND`` settings of ``profile`` over the adapter's defaults.

    ``defaults`` are the adapter's conventional ports; the profile overrides them
    role by role (``null`` unplugs a role). Unknown roles are an error, so a typo in
    the profile does not silently leave a sensor unconfigured.
    """
    devices = profile.section("devices")
    raw = devices.get(backend, {})
    if not isinstance(raw, dict):
        raise DeviceError(f"robot profile {profile.name!r}: devices.{backend} must be a mapping")
    ports: dict[str, str | None] = dict(defaults)
    given = raw.get("ports", {}) or {}
    if not isinstance(given, dict):
        raise DeviceError(f"robot profile {profile.name!r}: devices.{backend}.ports must be a mapping")
    if profile.differential:
        ports.pop("steer_motor", None)  # no default steering motor on a differential drive
    for role, port in given.items():
        if role not in MOTOR_ROLES + OTHER_ROLES + SENSOR_ROLES:
            known = ", ".join(MOTOR_ROLES + OTHER_ROLES + SENSOR_ROLES)
            raise DeviceError(
                f"robot profile {profile.name!r}: unknown port role {role!r} in devices.{backend}.ports",
                hint=f"known roles: {known}",
            )
        ports[role] = None if port is None else str(port)
    if profile.differential and ports.get("steer_motor"):
        raise DeviceError(f"robot profile {profile.name!r}: devices.{backend}.ports.steer_motor: a "
                          "differential drive has no steering motor", hint="set it to null or remove it")
    for role in MOTOR_ROLES[:2] if profile.differential else MOTOR_ROLES:
        if not ports.get(role):
            raise DeviceError(f"robot profile {profile.name!r}: devices.{backend}.ports needs {role}")
    period_ms = _as_float(raw, "period_ms", profile.period_s * 1000.0)
    if period_ms <= 0:
        raise DeviceError(f"robot profile {profile.name!r}: devices.{backend}.period_ms must be > 0")
    steering = {k: float(v) for k, v in profile.section("steering").items() if isinstance(v, (int, float))}
    light = {k: float(v) for k, v in profile.section("light").items() if isinstance(v, (int, float))}
    sonar_ms = _as_float(profile.section("sonar"), "period_ms", 40.0)
    options = {k: v for k, v in raw.items() if k not in ("ports", "period_ms")}
    return DeviceConfig(
        backend=backend,
        period_s=period_ms / 1000.0,
        ports={r: p for r, p in ports.items() if p},
        steering=steering,
        light=light,
        sonar_period_s=max(sonar_ms, 15.0) / 1000.0,  # docs/facts.md: poll no faster than 15 ms
        options=options,
    )
