"""A fake ev3dev sysfs tree that python-ev3dev2 drives as if it were a real EV3.

The tree holds ``tacho-motor/motorN``, ``lego-sensor/sensorN`` and
``power_supply/lego-ev3-battery`` folders of attribute files with the ev3dev names,
contents and group permission bits (``0o664`` read-write, ``0o444`` read-only,
``0o220`` write-only: python-ev3dev2 picks its open mode from the group bits).
Point ``ev3dev2.Device.DEVICE_ROOT_PATH`` at :attr:`FakeEV3Sysfs.root`.

Why writes are "consumed": python-ev3dev2 keeps each attribute file open and writes a
new value at offset 0 without truncating (real sysfs stores each ``write`` whole).
On a regular file a shorter value written over a longer one would leave a tail
(``-5`` over ``100`` reads ``-50``). So the fake, like a driver, takes each write-side
attribute's content at :meth:`poll` and empties the file, and rewrites readable ones
(``mode``, ``stop_action``) with the exact stored value. ``poll`` runs at every
:meth:`advance` (the adapter's sleep) and before every query of the command log.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

RW, RO, WO = 0o664, 0o444, 0o220

MOTOR_COMMANDS = ("run-forever", "run-to-abs-pos", "run-to-rel-pos", "run-timed", "run-direct", "stop", "reset")
STOP_ACTIONS = ("coast", "brake", "hold")

#: driver -> (count_per_rot, max_speed counts/s) from the ev3dev tacho-motor docs
MOTOR_DRIVERS = {"lego-ev3-l-motor": (360, 1050), "lego-ev3-m-motor": (360, 1560), "lego-nxt-motor": (360, 1020)}

#: sensor driver -> modes, each (mode, decimals, units)
SENSOR_DRIVERS: dict[str, tuple[tuple[str, int, str], ...]] = {
    "lego-ev3-color": (("COL-REFLECT", 0, "pct"), ("COL-AMBIENT", 0, "pct"), ("COL-COLOR", 0, "col"),
                       ("REF-RAW", 0, ""), ("RGB-RAW", 0, "")),
    "lego-ev3-us": (("US-DIST-CM", 1, "cm"), ("US-DIST-IN", 1, "in"), ("US-LISTEN", 0, ""),
                    ("US-SI-CM", 1, "cm"), ("US-SI-IN", 1, "in")),
    "lego-ev3-gyro": (("GYRO-ANG", 0, "deg"), ("GYRO-RATE", 0, "d/s"), ("GYRO-FAS", 0, ""),
                      ("GYRO-G&A", 0, ""), ("GYRO-CAL", 0, ""), ("TILT-ANG", 0, ""), ("TILT-RATE", 0, "")),
    "lego-ev3-touch": (("TOUCH", 0, ""),),
}


def _longest_prefix(content: str, known: tuple[str, ...]) -> str | None:
    best = None
    for word in known:
        if content.startswith(word) and (best is None or len(word) > len(best)):
            best = word
    return best


@dataclass
class FakeTacho:
    address: str
    driver: str
    path: Path
    position: float = 0.0  # tacho counts
    speed: float = 0.0  # counts/s
    duty_sp: int = 0
    command: str = "stop"
    stop_action: str = "coast"
    position_sp: int = 0

    @property
    def running(self) -> bool:
        return self.command == "run-direct"

    @property
    def effective_duty(self) -> int:
        """What the motor is being driven with: 0 unless running direct."""
        return self.duty_sp if self.running else 0


@dataclass
class FakeSensor:
    address: str
    driver: str
    path: Path
    mode: str
    values: dict[str, float] = field(default_factory=dict)  # mode -> value0 in user units
    broken: bool = False


@dataclass(frozen=True, slots=True)
class MotorEvent:
    t_s: float
    address: str
    attribute: str  # "command" | "duty_cycle_sp" | "stop_action"
    value: str


class FakeEV3Sysfs:
    """A sysfs tree with three tacho motors and four sensors, and a tiny motor model.

    ``motors`` / ``sensors`` map a port (``outA``, ``in1``) to an ev3dev driver name;
    leave a port out to emulate "nothing plugged in". ``world`` replaces the built-in
    kinematic model (each motor turns at duty x max_speed); the rehearsal mode plugs
    the simulator in there.
    """

    def __init__(
        self,
        root: str | os.PathLike[str],
        *,
        motors: dict[str, str] | None = None,
        sensors: dict[str, str] | None = None,
        battery_v: float = 8.0,
        world: Callable[["FakeEV3Sysfs", float], None] | None = None,
    ) -> None:
        self.root = str(root)
        self._published: dict[Path, str] = {}  # what publish() last wrote, per file
        self.closed = False
        self.time_s = 0.0
        self.battery_v = battery_v
        self.world = world or kinematic_world
        self.log: list[MotorEvent] = []
        self.hooks: list[Callable[[FakeEV3Sysfs], None]] = []  # run after every advance
        self.motors: dict[str, FakeTacho] = {}
        self.sensors: dict[str, FakeSensor] = {}
        motors = motors if motors is not None else {
            "outA": "lego-ev3-m-motor", "outB": "lego-ev3-l-motor", "outC": "lego-ev3-l-motor"}
        sensors = sensors if sensors is not None else {
            "in1": "lego-ev3-touch", "in2": "lego-ev3-gyro", "in3": "lego-ev3-color", "in4": "lego-ev3-us"}
        for i, (port, driver) in enumerate(sorted(motors.items())):
            self._add_motor(i, port, driver)
        for i, (port, driver) in enumerate(sorted(sensors.items())):
            self._add_sensor(i, port, driver)
        self._add_battery()
        self.publish()

    # -- tree construction ----------------------------------------------------
    @staticmethod
    def _attr(folder: Path, name: str, value: str, mode: int) -> None:
        path = folder / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(value)
        os.chmod(path, mode)

    def _add_motor(self, index: int, port: str, driver: str) -> None:
        folder = Path(self.root) / "tacho-motor" / f"motor{index}"
        count_per_rot, max_speed = MOTOR_DRIVERS[driver]
        a = self._attr
        a(folder, "address", f"ev3-ports:{port}", RO)
        a(folder, "driver_name", driver, RO)
        a(folder, "commands", " ".join(MOTOR_COMMANDS), RO)
        a(folder, "command", "", WO)
        a(folder, "count_per_rot", str(count_per_rot), RO)
        a(folder, "max_speed", str(max_speed), RO)
        a(folder, "stop_actions", " ".join(STOP_ACTIONS), RO)
        a(folder, "stop_action", "coast", RW)
        a(folder, "polarity", "normal", RW)
        for name in ("duty_cycle_sp", "speed_sp", "position_sp", "time_sp"):
            a(folder, name, "", RW)
        for name in ("position", "speed", "duty_cycle"):
            a(folder, name, "0", RW if name == "position" else RO)
        a(folder, "state", "", RO)
        self.motors[port] = FakeTacho(port, driver, folder)

    def _add_sensor(self, index: int, port: str, driver: str) -> None:
        folder = Path(self.root) / "lego-sensor" / f"sensor{index}"
        modes = SENSOR_DRIVERS[driver]
        a = self._attr
        a(folder, "address", f"ev3-ports:{port}", RO)
        a(folder, "driver_name", driver, RO)
        a(folder, "modes", " ".join(m for m, _d, _u in modes), RO)
        a(folder, "mode", modes[0][0], RW)
        a(folder, "commands", "", RO)
        a(folder, "command", "", WO)
        for name in ("num_values", "decimals", "units"):
            a(folder, name, "", RO)
        for n in range(8):
            a(folder, f"value{n}", "0", RO)
        defaults = {"COL-REFLECT": 50.0, "US-DIST-CM": 255.0, "GYRO-RATE": 0.0, "GYRO-ANG": 0.0, "TOUCH": 0.0}
        self.sensors[port] = FakeSensor(port, driver, folder, modes[0][0],
                                        {m: defaults.get(m, 0.0) for m, _d, _u in modes})

    def _add_battery(self) -> None:
        folder = Path(self.root) / "power_supply" / "lego-ev3-battery"
        a = self._attr
        a(folder, "type", "Unknown", RO)
        a(folder, "technology", "Unknown", RO)
        a(folder, "voltage_max_design", "9000000", RO)
        a(folder, "voltage_min_design", "7000000", RO)
        a(folder, "voltage_now", "0", RO)
        a(folder, "current_now", "0", RO)
        self._battery = folder

    # -- the "driver": consume writes, publish readings ----------------------
    @staticmethod
    def _take(path: Path) -> str:
        """Read what the library wrote and empty the file for the next write."""
        content = path.read_bytes().decode(errors="replace").strip()
        if content:
            with open(path, "r+b") as fh:
                fh.truncate(0)
        return content

    def _put(self, path: Path, value: str) -> None:
        """Store ``value`` in place (the library holds this inode open); skip if unchanged."""
        old = self._published.get(path)
        if old == value:
            return
        data = value.encode()
        with open(path, "r+b") as fh:
            fh.write(data)
            if old is None or len(data) < len(old):
                fh.truncate(len(data))
        self._published[path] = value

    def close(self) -> None:
        """Take the last writes; afterwards the log and state stay readable, the files may go."""
        self.poll()
        self.closed = True

    def poll(self) -> None:
        """Apply every attribute write the library made since the last poll."""
        if self.closed:
            return
        for port, m in self.motors.items():
            duty = self._take(m.path / "duty_cycle_sp")
            if duty:
                m.duty_sp = max(-100, min(100, int(duty)))
                self.log.append(MotorEvent(self.time_s, port, "duty_cycle_sp", str(m.duty_sp)))
            for name in ("speed_sp", "time_sp", "position_sp"):
                self._take(m.path / name)
            raw = (m.path / "stop_action").read_text().strip()
            action = _longest_prefix(raw, STOP_ACTIONS)
            if action and (action != m.stop_action or raw != action):
                m.stop_action = action
                self._published.pop(m.path / "stop_action", None)
                self._put(m.path / "stop_action", action)
            command = _longest_prefix(self._take(m.path / "command"), MOTOR_COMMANDS)
            if command:
                m.command = "stop" if command == "reset" else command
                if command == "reset":
                    m.duty_sp = 0
                self.log.append(MotorEvent(self.time_s, port, "command", command))
        for s in self.sensors.values():
            raw = (s.path / "mode").read_text().strip()
            mode = _longest_prefix(raw, tuple(s.values))
            if mode and (mode != s.mode or raw != mode):
                s.mode = mode
                self._published.pop(s.path / "mode", None)
                self._put(s.path / "mode", mode)

    def publish(self) -> None:
        """Write the current state into the readable attribute files."""
        for m in self.motors.values():
            self._put(m.path / "position", str(int(round(m.position))))
            self._put(m.path / "speed", str(int(round(m.speed))))
            self._put(m.path / "duty_cycle", str(m.effective_duty))
            self._put(m.path / "state", "running" if m.running and m.duty_sp else "")
        for s in self.sensors.values():
            decimals, units = next((d, u) for mode, d, u in SENSOR_DRIVERS[s.driver] if mode == s.mode)
            self._put(s.path / "num_values", "1")
            self._put(s.path / "decimals", str(decimals))
            self._put(s.path / "units", units)
            value = "" if s.broken else str(int(round(s.values.get(s.mode, 0.0) * 10**decimals)))
            self._put(s.path / "value0", value)
        self._put(self._battery / "voltage_now", str(int(self.battery_v * 1e6)))

    # -- clock ---------------------------------------------------------------
    def clock(self) -> float:
        """Simulated monotonic clock (s); pass it to the adapter as ``clock``."""
        return self.time_s

    def sleep(self, dt: float) -> None:
        """The adapter's sleep: time passes on the fake robot instead of the host."""
        self.advance(dt)

    def advance(self, dt: float) -> None:
        self.poll()
        if dt > 0:
            self.world(self, dt)
            self.time_s += dt
        self.publish()
        for hook in list(self.hooks):
            hook(self)

    # -- test helpers --------------------------------------------------------
    def set_sensor(self, port: str, mode: str, value: float) -> None:
        self.sensors[port].values[mode] = value
        self.publish()

    def break_sensor(self, port: str) -> None:
        """The sensor's value file reads empty from now on (a failing read)."""
        self.sensors[port].broken = True
        self.publish()

    def events(self, address: str | None = None) -> list[MotorEvent]:
        self.poll()
        return [e for e in self.log if address is None or e.address == address]

    def last_command(self, address: str) -> MotorEvent | None:
        """The last run/stop command the motor received (after a final poll)."""
        commands = [e for e in self.events(address) if e.attribute == "command"]
        return commands[-1] if commands else None

    def is_stopped(self, address: str) -> bool:
        """True when the motor's last command stops it, or it runs direct at zero duty."""
        self.poll()
        return self.motors[address].effective_duty == 0


def scratch_dir(prefix: str = "etrobo-fake-sysfs-") -> str:
    """A new folder for a fake tree, in RAM (``/dev/shm``) when the machine has it.

    The fake empties and rewrites small files every tick; on a disk-backed ``/tmp``
    each truncate can cost milliseconds, on tmpfs tens of microseconds.
    """
    import tempfile

    shm = "/dev/shm"
    base = shm if os.path.isdir(shm) and os.access(shm, os.W_OK) else None
    return tempfile.mkdtemp(prefix=prefix, dir=base)


def kinematic_world(fake: FakeEV3Sysfs, dt: float) -> None:
    """Each motor turns at duty/100 x its max speed, scaled by battery (no inertia)."""
    for m in fake.motors.values():
        _cpr, max_speed = MOTOR_DRIVERS[m.driver]
        m.speed = m.effective_duty / 100.0 * max_speed * min(1.0, fake.battery_v / 9.0)
        m.position += m.speed * dt
