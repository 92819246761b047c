"""The etrobo-python backend: the official simulator, RasPike-ART and RasPike, through
the etrobo-python library (``pip install 'etrobo-dsl[etrobo]'``).

etrobo-python owns the loop: ``ETRobo.dispatch`` calls a handler once a period with
the device objects. The runtime keeps its own loop (``read → write → sync``) on the
main thread, where Ctrl-C and SIGTERM reach the fail-safe, and the library's
dispatch runs on a thread of its own; the two meet once a period:

1. the library calls our handler: it reads every sensor through the library's device
   objects into a :class:`~etrobo_dsl.devices.port.Reading` and hands it over;
2. the runtime, waiting in ``sync()``, takes the reading, computes one tick and
   ``write()``s its command;
3. the handler sets the motor powers through the library's motor objects and returns;
   the library sends them.

Stopping: ``stop_all`` sets every motor's power to 0 and lets the library send it
with the next period; then the handler raises ``StopIteration``, which ends
``dispatch``. If the peer falls silent, the library's own timeout ends ``dispatch``;
``sync()`` then raises a :class:`~etrobo_dsl.errors.DeviceError` and the fail-safe
stops the run (the last command the library wrote is 0; a silent peer cannot be told).

Before each period the handler checks what it can of the peer's datagram through the
library (the simulator backend's ``ETRX`` magic and version, and that the clock moves
on by whole periods); a peer that breaks the protocol, or that skips more than
:data:`MAX_SKIPPED` of the last :data:`WINDOW` periods, ends the run the same way.
"""

from __future__ import annotations

import importlib
import queue
import threading
from typing import Any

from etrobo_dsl.devices.config import device_config
from etrobo_dsl.devices.hardware import motor_power
from etrobo_dsl.devices.port import Reading, Surface
from etrobo_dsl.errors import DeviceError, EtroboError
from etrobo_dsl.robot import RobotProfile

BACKENDS = ("simulator", "raspike_art", "raspike")
#: the conventional wiring of the official simulator's robot, overridden by the profile
DEFAULT_PORTS = {"right_motor": "B", "left_motor": "C", "arm_motor": "A", "touch": "1",
                 "light": "2", "sonar": "3", "gyro": "4"}
#: on a SPIKE hub (RasPike-ART, RasPike) the profile names every port; the gyro is the hub's IMU
HUB_PORTS = {"gyro": "hub"}
#: at most this many periods of the last WINDOW may be skipped by the peer
MAX_SKIPPED, WINDOW = 5, 100
_DEVICE_TYPES = {"left_motor": "Motor", "right_motor": "Motor", "light": "ColorSensor",
                 "sonar": "SonarSensor", "gyro": "GyroSensor", "touch": "TouchSensor"}


def sonar_cm_of(distance: Any, in_mm: bool, nothing_mm: float) -> Any:
    """The library's sonar distance in the port's cm (255 = nothing). SPIKE speaks mm
    with a fixed maximum for nothing (``in_mm``); a number or a numpy array."""
    if not in_mm:
        return distance
    if isinstance(distance, (int, float)):
        return 255.0 if distance >= nothing_mm or distance < 0 else distance / 10.0
    import numpy as np

    return np.where((distance >= nothing_mm) | (distance < 0), 255.0, distance / 10.0)


def import_etrobo_python(module: str = "etrobo_python", *, need: str = "the etrobo-python backend",
                         error: type[EtroboError] = DeviceError) -> Any:
    """``module`` of the etrobo-python library (the one place the package imports it
    first: this backend and :mod:`etrobo_dsl.runlog`); without the library, ``error``
    (exit 2) saying that ``need`` needs it and how to install it."""
    try:
        return importlib.import_module(module)
    except ImportError:
        raise error(f"{need} needs the etrobo-python library", hint="pip install 'etrobo-dsl[etrobo]'") from None


class EtroboPythonDevice:
    """The Device port on an etrobo-python backend (see the module doc)."""

    def __init__(self, profile: RobotProfile, *, backend: str = "simulator", course: str = "left",
                 host: str | None = None, period_s: float | None = None,
                 timeout_s: float = 5.0, prompt: Any = None, logfile: str | None = None,
                 serial: str | None = None) -> None:
        if backend not in BACKENDS:
            raise DeviceError(f"unknown etrobo-python backend {backend!r}",
                              hint=f"use one of {', '.join(BACKENDS)}")
        if course not in ("left", "right"):
            raise DeviceError(f"course side must be left or right, not {course!r}")
        lib = import_etrobo_python()
        self.lib = lib
        self.profile = profile
        self.backend = backend
        self.config = device_config(profile, backend,
                                    DEFAULT_PORTS if backend == "simulator" else HUB_PORTS)
        section = profile.section("devices").get(backend, {}) or {}
        #: motors mounted the other way round (a mirrored left motor): etrobo-python's ReversedMotor
        self.reversed = set(section.get("reversed", []) or [])
        sonar = profile.section("sonar")
        self.sonar_mm = sonar.get("unit") == "mm"
        self.nothing_mm = float(sonar.get("nothing_mm", 2000))
        self.period_s = period_s or self.config.period_s
        self.course, self.host, self.timeout_s = course, host, timeout_s
        self.prompt, self.logfile, self.serial = prompt, logfile, serial
        self._readings: queue.Queue[Reading | BaseException] = queue.Queue(maxsize=1)
        self._commands: queue.Queue[tuple[float, float]] = queue.Queue(maxsize=1)
        self._command = (0.0, 0.0)
        self._stopping = threading.Event()
        self._closed = threading.Event()
        self._last_t: float | None = None
        self._skips: list[int] = []
        self.ticks = 0
        self.fault: str | None = None
        self.robot = lib.ETRobo(backend=backend)
        self.robot.add_hub("hub")
        ports = self.config.ports
        self.roles = [r for r in _DEVICE_TYPES if ports.get(r)]
        for role in self.roles:
            kind = "ReversedMotor" if role in self.reversed else _DEVICE_TYPES[role]
            self.robot.add_device(role, device_type=getattr(lib, kind), port=str(ports[role]))
        self.robot.add_handler(self._handler)
        self._thread = threading.Thread(target=self._dispatch, name="etrobo-python", daemon=True)
        self._thread.start()
        self._first: Reading | None = self._take(f"the {backend} backend did not start its first period")
        self._current: Reading = self._first

    # ------------------------------------------------------------------ the library's side
    def _dispatch(self) -> None:
        try:
            if self.backend == "simulator" and self.host:
                from etrobo_python.backends.simulator import dispatcher

                dispatcher._get_remote_address = lambda: self.host  # the library's own address hook
            extra = {"port": self.serial} if self.serial else {}
            self.robot.dispatch(interval=self.period_s, course=self.course,
                                timeout=self.timeout_s, logfile=self.logfile, **extra)
        except BaseException as exc:  # noqa: BLE001 - handed to the runtime's thread
            self._hand(exc)
        finally:
            self._closed.set()
            self._hand(DeviceError(
                f"the {self.backend} peer stopped answering (etrobo-python's "
                f"{self.timeout_s:g} s timeout)" if not self._stopping.is_set() else "run ended",
                hint="is the simulator (or etrobo-dsl sim-server) running on this course side?"))

    def _hand(self, item: Reading | BaseException) -> None:
        try:
            self._readings.put_nowait(item)
        except queue.Full:
            pass

    @staticmethod
    def _set_wheels(devices: dict[str, Any], left: float, right: float) -> None:
        """The wheels' powers, through the library's own motor objects."""
        for role, pct in (("left_motor", left), ("right_motor", right)):
            if role in devices:
                devices[role].set_power(motor_power(pct))

    def _handler(self, hub: Any, **devices: Any) -> None:
        if self._stopping.is_set():
            self._set_wheels(devices, 0.0, 0.0)
            raise StopIteration
        problem = self._check_peer(hub)
        if problem is not None:
            self.fault = problem
            self._set_wheels(devices, 0.0, 0.0)
            self._stopping.set()
            self._hand(DeviceError(problem))
            return  # the library sends the stop; the next call ends dispatch
        self._hand(self._read(hub, devices))
        try:
            left, right = self._commands.get(timeout=max(1.0, 50 * self.period_s))
        except queue.Empty:
            left, right = 0.0, 0.0  # the runtime is gone: stop
            self._stopping.set()
        self._set_wheels(devices, left, right)

    def _check_peer(self, hub: Any) -> str | None:
        """The simulator's datagram, read through the library: its magic and version, and a
        clock that moves on by whole periods. (On a hub the library paces the handler by
        the wall clock, and there is no peer's clock to check.)"""
        if self.backend != "simulator":
            return None
        from etrobo_python.backends.simulator import connector

        magic, version = connector._get_connector().read_values("<4sI", 0)
        if magic != b"ETRX" or version != 1:
            return (f"the simulator's datagram is not the protocol (magic {magic!r}, "
                    f"version {version})")
        t = float(hub.get_time())
        if self._last_t is not None:
            steps = round((t - self._last_t) / self.period_s)
            if steps < 1:
                return (f"the peer's clock did not move on ({self._last_t:.3f} s, then {t:.3f} s): "
                        "a truncated or repeated datagram")
            self._skips = (self._skips + [steps - 1])[-WINDOW:]
            if sum(self._skips) > MAX_SKIPPED:
                return (f"the peer skipped {sum(self._skips)} of the last "
                        f"{len(self._skips) + sum(self._skips)} periods (datagrams lost)")
        self._last_t = t
        return None

    def _read(self, hub: Any, d: dict[str, Any]) -> Reading:
        self.ticks += 1
        light = d["light"].get_brightness() if "light" in d else 0.0
        left = d["left_motor"].get_count() if "left_motor" in d else 0.0
        right = d["right_motor"].get_count() if "right_motor" in d else 0.0
        sonar = float(d["sonar"].get_distance()) if "sonar" in d else 255.0
        if self.sonar_mm:
            sonar = sonar_cm_of(sonar, True, self.nothing_mm)
        gyro = d["gyro"].get_angular_velocity() if "gyro" in d else 0.0
        touch = bool(d["touch"].is_pressed()) if "touch" in d else False
        if self.backend == "simulator":
            # the library's simulator backend reports a fixed 8,000 mV, not a measurement:
            # a fresh pack as the profile has it, so battery compensation is neutral there
            battery = float(self.profile.section("battery").get("new_v", 8.0))
        else:
            battery = float(hub.get_battery_voltage()) / 1000.0
        return Reading(float(hub.get_time()), float(light), float(left), float(right), 0.0,
                       float(min(255, max(0, sonar))), float(gyro), battery, touch)

    # ------------------------------------------------------------------ the runtime's side
    def _take(self, what: str) -> Reading:
        try:
            item = self._readings.get(timeout=self.timeout_s + 1.0)
        except queue.Empty:
            raise DeviceError(f"{what} within {self.timeout_s + 1:g} s",
                              hint="is the simulator (or etrobo-dsl sim-server) running?") from None
        if isinstance(item, BaseException):
            raise item if isinstance(item, DeviceError) else DeviceError(
                f"etrobo-python: {type(item).__name__}: {item}")
        return item

    def read(self) -> Reading:
        return self._current

    def write(self, left_pct: float, right_pct: float, steer_deg: float) -> None:
        self._command = (left_pct, right_pct)  # no steering on these robots

    def sync(self) -> bool:
        try:
            self._commands.put(self._command, timeout=self.timeout_s)
        except queue.Full:
            raise DeviceError("etrobo-python did not take the command") from None
        self._current = self._take(f"the {self.backend} backend's next period did not come")
        return True

    def stop_all(self) -> None:
        """Every motor's next command is 0, then the library's dispatch ends."""
        self._command = (0.0, 0.0)
        self._stopping.set()
        try:
            self._commands.put_nowait((0.0, 0.0))
        except queue.Full:
            pass
        self._thread.join(timeout=max(0.5, 5 * self.period_s) + 0.5)

    def calibration_sample(self, surface: Surface) -> float:
        """The official simulator cannot be asked to place the robot: the profile's
        ``light.black_raw``/``white_raw`` stand in (measure them); on a real robot the
        user is asked to place it and the current reading is taken."""
        if self.backend == "simulator" or self.prompt is None:
            return float(self.profile.section("light").get(f"{surface}_raw", 0 if surface == "black" else 100))
        self.prompt.show(f"place the colour sensor over {surface}")
        self.prompt.confirmed()
        return float(self.read().light_raw)

    def timing(self) -> dict[str, float | int]:
        return {"ticks": self.ticks, "skipped": sum(self._skips)}

    def close(self) -> None:
        self.stop_all()
