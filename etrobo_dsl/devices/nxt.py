"""The nxt backend: an NXT brick driven from the host with nxt-python (USB or Bluetooth).

The host sends direct commands each control period: motor powers out
(SETOUTPUTSTATE), encoders in (GETOUTPUTSTATE), the light and touch sensors in
(GETINPUTVALUES), the ultrasonic sensor over I2C (LSWRITE/LSGETSTATUS/LSREAD) no
faster than the profile's sonar period, the battery level once a second. Each direct
command is a round trip (about 30 ms over Bluetooth, docs/facts.md), so the loop period is
much longer than nxtOSEK's on-brick 4 ms: set ``devices.nxt.period_ms`` in the
profile (or ``run --period``) for your link.

Light: the NXT light sensor's raw 10-bit value, *darker = larger* (docs/facts.md: black 591,
white 542); calibration normalises it. There is no gyro on the NXTrike: the gyro reads
0 and is not among the device's sensors, so a strategy that needs it is refused.

Link loss: an NXT keeps running its last motor command when the host goes away. On a
transport failure ``stop_all`` reconnects once (if it was given a way to) and brakes
every motor; if that fails too, it says so loudly: stop the robot by hand.
"""

from __future__ import annotations

import contextlib
import logging
import re
import struct
from collections.abc import Callable
from typing import Any

from etrobo_dsl.devices.calibrate import CalibrationPrompt
from etrobo_dsl.devices.config import BATTERY_EVERY_S
from etrobo_dsl.devices.deadline import deadline
from etrobo_dsl.devices.hardware import PacedAdapter, motor_power
from etrobo_dsl.devices.port import Reading, Surface
from etrobo_dsl.devices.realtime import Clock, Sleep
from etrobo_dsl.errors import DeviceError
from etrobo_dsl.robot import RobotProfile

#: assumption: the NXTrike's usual wiring; set devices.nxt.ports to match yours
DEFAULT_PORTS = {
    "left_motor": "B", "right_motor": "C", "steer_motor": "A",
    "touch": "S1", "sonar": "S2", "light": "S3",
}

CONNECT_TIMEOUT_S = 10.0  # a Bluetooth connect takes a few seconds

_MAC = re.compile(r"^[0-9A-Fa-f]{2}(:[0-9A-Fa-f]{2}){5}$")


def _import_nxt() -> Any:
    try:
        import nxt.brick  # noqa: F401 - the hardware library, only on demand
        import nxt.error
        import nxt.locator
        import nxt.motor
        import nxt.sensor
        import nxt.sensor.generic
    except ImportError as exc:
        raise DeviceError(f"the nxt backend needs nxt-python ({exc})",
                          hint="pip install 'etrobo-dsl[nxt]'") from None
    return nxt


def locator_kwargs(address: str | None) -> dict[str, Any]:
    """``--address`` to ``nxt.locator.find`` arguments.

    ``usb`` → the USB backend; ``00:16:53:01:02:03`` → that Bluetooth address;
    ``HOST:PORT`` → an ``nxt-server`` socket; anything else → the brick's name.
    """
    if not address:
        return {}
    if address == "usb":
        return {"backends": ["usb"]}
    if address in ("bt", "bluetooth"):
        return {"backends": ["bluetooth"]}
    if _MAC.match(address):
        return {"host": address.upper()}
    host, sep, port = address.rpartition(":")
    if sep and port.isdigit():
        return {"backends": ["socket"], "server_host": host, "server_port": int(port)}
    return {"name": address}


class NXTDevice(PacedAdapter):
    """The :class:`~etrobo_dsl.devices.port.Device` port on nxt-python.

    Give either ``brick`` (an :class:`nxt.brick.Brick`, already connected) or
    ``connect`` (a callable returning one, used again to reconnect for a stop), or
    neither: then ``address`` is looked up with ``nxt.locator.find``.
    """

    backend = "nxt"

    def __init__(
        self,
        profile: RobotProfile,
        *,
        address: str | None = None,
        brick: Any = None,
        connect: Callable[[], Any] | None = None,
        clock: Clock | None = None,
        sleep: Sleep | None = None,
        prompt: CalibrationPrompt | None = None,
        period_s: float | None = None,
        connect_timeout_s: float = CONNECT_TIMEOUT_S,
    ) -> None:
        self.lib = _import_nxt()
        if profile.differential:
            raise DeviceError(f"nxt: robot profile {profile.name!r} is a differential drive; the nxt "
                              "backend drives a steered trike (three motors)",
                              hint="run a two-wheel robot with the ev3dev backend")
        self._init_pacing(profile, DEFAULT_PORTS, clock=clock, sleep=sleep, prompt=prompt, period_s=period_s)
        self.address = address or "any address (USB, then Bluetooth)"
        self._connect = connect or (None if brick is not None else self._locate(address))
        self._powers: dict[str, int | None] = {r: None for r in ("left_motor", "right_motor", "steer_motor")}
        self._last_sonar = (float("-inf"), 255.0)
        self._last_battery = (float("-inf"), 0.0)
        self._steer_now = 0.0
        with deadline(connect_timeout_s, f"nxt: the NXT at {self.address}"):
            self.brick = brick if brick is not None else self._open_brick()
            try:
                self._setup()
            except BaseException:
                if brick is None:  # ours: close it now, quietly (a given brick is the caller's)
                    self.close()
                raise
        self.timer.start()

    # -- connection -----------------------------------------------------------
    def _locate(self, address: str | None) -> Callable[[], Any]:
        kwargs = locator_kwargs(address)

        def connect() -> Any:
            return self.lib.locator.find(**kwargs)

        return connect

    def _open_brick(self) -> Any:
        if self._connect is None:
            raise DeviceError("nxt: neither a brick nor a way to connect to one was given")
        said = _BackendLog()
        try:
            with said:
                return self._connect()
        except self.lib.locator.BrickNotFoundError:
            raise DeviceError(f"nxt: no NXT brick found at {self.address}{said.text()}",
                              hint="switch the NXT on; check the USB cable, or pair it for Bluetooth "
                                   "and give --address 00:16:53:XX:XX:XX") from None
        except DeviceError:
            raise
        except UnicodeDecodeError:  # nxt-server answers its handshake with a text
            raise self._not_an_nxt("could not connect to", "its first answer is not text") from None
        except Exception as exc:  # noqa: BLE001 - backend errors (USB permissions, BT) as one message
            hint = ("USB needs libusb and pyusb, Bluetooth needs pybluez (pip install pyusb pybluez)"
                    if "backend" in str(exc).lower() else None)
            raise DeviceError(f"nxt: could not connect to the NXT at {self.address}: {exc}{said.text()}",
                              hint=hint) from None

    def _setup(self) -> None:
        lib, ports = self.lib, self.config.ports
        try:
            self.brick.keep_alive()  # one round trip: is anybody there (and keep the brick awake)
            self._motor_port = {r: lib.motor.Port[ports[r]] for r in self._powers}
            self._m = {r: lib.motor.Motor(self.brick, p) for r, p in self._motor_port.items()}
            self._enc0 = {r: m.get_tacho().tacho_count for r, m in self._m.items()}
            generic = lib.sensor.generic
            self._s: dict[str, Any] = {}
            for role, cls in (("light", generic.Light), ("touch", generic.Touch), ("sonar", generic.Ultrasonic)):
                if role in ports:
                    self._s[role] = cls(self.brick, lib.sensor.Port[ports[role]])
        except (KeyError, ValueError) as exc:
            raise DeviceError(f"nxt: bad port name {exc} in devices.nxt.ports of profile {self.profile.name!r}",
                              hint="motors are A, B, C; sensors S1..S4") from None
        except DeviceError:
            raise
        except (lib.error.ProtocolError, struct.error, UnicodeDecodeError) as exc:
            # the first direct commands' replies do not decode: something else answers
            raise self._not_an_nxt("did not set up", f"its replies do not decode "
                                                     f"({type(exc).__name__}: {exc})") from None
        except Exception as exc:  # noqa: BLE001
            raise DeviceError(f"nxt: the NXT at {self.address} did not set up: {type(exc).__name__}: {exc}") from None

    def _not_an_nxt(self, what: str, why: str) -> DeviceError:
        """Bytes came back, but not the NXT protocol: another server, or a garbled link."""
        lead = f"could not connect to the NXT at {self.address}" if what.startswith("could") else \
            f"the NXT at {self.address} did not set up"
        return DeviceError(f"nxt: {lead}: the peer does not speak the NXT protocol: {why}",
                           hint="check --address: HOST:PORT must be an `nxt-server` with a brick attached; "
                                "over USB or Bluetooth, reconnect the brick")

    # -- the Device port -------------------------------------------------------
    def read(self) -> Reading:
        now = self.clock()
        enc = {r: m.get_tacho().tacho_count - self._enc0[r] for r, m in self._m.items()}
        s = self._s
        light = float(s["light"].get_input_values().raw_value) if "light" in s else 0.0
        touch = bool(s["touch"].get_input_values().scaled_value) if "touch" in s else False
        if "sonar" in s and now - self._last_sonar[0] >= self.config.sonar_period_s:
            self._last_sonar = (now, float(s["sonar"].get_distance()))
        if now - self._last_battery[0] >= BATTERY_EVERY_S:
            self._last_battery = (now, self.brick.get_battery_level() / 1000.0)
        self._steer_now = self.steering.angle_deg(enc["steer_motor"])
        return Reading(
            t_s=self.timer.elapsed_s(), light_raw=light, enc_left_deg=float(enc["left_motor"]),
            enc_right_deg=float(enc["right_motor"]), steer_deg=self._steer_now, sonar_cm=self._last_sonar[1],
            gyro_dps=0.0, battery_v=self._last_battery[1], touch=touch,
        )

    def write(self, left_pct: float, right_pct: float, steer_deg: float) -> None:
        wanted = {
            "left_motor": motor_power(left_pct), "right_motor": motor_power(right_pct),
            "steer_motor": motor_power(self.steering.pwm(steer_deg, self._steer_now)),
        }
        for role, power in wanted.items():
            if power != self._powers[role]:  # each command costs link time: send changes only
                self._m[role].run(power)
                self._powers[role] = power

    def stop_all(self) -> None:
        try:
            self._brake(self._m)
        except Exception as first:  # noqa: BLE001 - the link may be gone: reconnect once
            if self._connect is None:
                raise DeviceError(f"nxt: could not stop the motors: {first}",
                                  hint="the NXT keeps its last command: stop the robot by hand") from None
            try:
                self.brick = self._connect()
                self._m = {r: self.lib.motor.Motor(self.brick, p) for r, p in self._motor_port.items()}
                self._brake(self._m)
            except Exception as second:  # noqa: BLE001
                raise DeviceError(
                    f"nxt: link to the NXT at {self.address} lost ({first}); reconnecting failed ({second})",
                    hint="the NXT keeps its last command: stop the robot by hand") from None
        finally:
            self._powers = {r: None for r in self._powers}

    @staticmethod
    def _brake(motors: dict[str, Any]) -> None:
        errors = []
        for motor in motors.values():
            try:
                motor.brake()
            except Exception as exc:  # noqa: BLE001 - try every motor first
                errors.append(exc)
        if errors:
            raise errors[0]

    def calibration_sample(self, surface: Surface) -> float:
        touch = self._s.get("touch")
        light = self._s.get("light")
        return self._calibrate(
            surface,
            read_light=lambda: float(light.get_input_values().raw_value) if light is not None else 0.0,
            touch=(lambda: bool(touch.get_input_values().scaled_value)) if touch is not None else None,
        )

    def close(self) -> None:
        """Disconnect, quietly. When the link is already broken nxt-python's
        ``Brick.close`` raises and leaves its connection set, so the brick's ``__del__``
        would try again at exit and print "Exception ignored ... Traceback": the failed
        brick forgets its connection (this instance only) so that never happens."""
        brick = getattr(self, "brick", None)
        if brick is None:
            return
        try:
            brick.close()
        except Exception:  # noqa: BLE001 - best effort on the way out
            with contextlib.suppress(Exception):
                brick._sock = None  # what Brick.close sets after a clean close


class _BackendLog(logging.Handler):
    """Collects what nxt-python's backends log while connecting (they log failures with
    a traceback; the user gets the one-line reasons inside our error instead)."""

    def __init__(self) -> None:
        super().__init__(logging.INFO)
        self.lines: list[str] = []
        self._logger = logging.getLogger("nxt")

    def emit(self, record: logging.LogRecord) -> None:
        if record.levelno >= logging.WARNING:
            reason = f": {record.exc_info[1]}" if record.exc_info and record.exc_info[1] else ""
            self.lines.append(record.getMessage() + reason)

    def __enter__(self) -> "_BackendLog":
        self._propagate = self._logger.propagate
        self._logger.addHandler(self)
        self._logger.propagate = False
        return self

    def __exit__(self, *exc: object) -> None:
        self._logger.removeHandler(self)
        self._logger.propagate = self._propagate

    def text(self) -> str:
        return f" ({'; '.join(self.lines)})" if self.lines else ""
