"""Hardware-in-the-loop rehearsal: the real ev3dev code path, with the simulator as the robot.

:class:`Rehearsal` builds a fake ev3dev sysfs tree
(:class:`~etrobo_dsl.devices.fakes.ev3_sysfs.FakeEV3Sysfs`) and makes the simulator
its physics, once per control period (a per-tick hook in the fake's clock):

- the motor ``duty_cycle_sp``/``command`` files python-ev3dev2 wrote → the
  simulator's ``write`` (drive powers; the steering motor's duty moves a steering
  target at the profile's steering rate, as the motor would turn the worm gear);
- the simulator's encoders and steering angle → the tacho ``position`` files;
- its light, sonar, gyro and battery → the colour sensor's ``value0`` (COL-REFLECT),
  the ultrasonic, gyro and power-supply files.

So :class:`~etrobo_dsl.devices.ev3dev.EV3DevDevice` runs unmodified (library, sysfs
reads and writes, steering rule, real-time loop on the simulated clock) around a
simulated course. During calibration a scripted user holds the robot over black or
white and presses the touch sensor. This module sits outside ``devices/`` because it
imports the simulator (lazily, when a rehearsal is built).
"""

from __future__ import annotations

import shutil
import time
import weakref
from typing import Any

from etrobo_dsl.devices.config import device_config
from etrobo_dsl.devices.ev3dev import DEFAULT_PORTS, EV3DevDevice
from etrobo_dsl.devices.fakes.ev3_sysfs import FakeEV3Sysfs, scratch_dir
from etrobo_dsl.devices.port import Reading, Surface
from etrobo_dsl.robot import RobotProfile, load_robot

_SENSOR_DRIVERS = {"light": "lego-ev3-color", "sonar": "lego-ev3-us", "gyro": "lego-ev3-gyro",
                   "touch": "lego-ev3-touch"}

#: ticks of the scripted calibration press: pressed from tick 2 to 4, then released
_PRESS = range(2, 5)


class Rehearsal:
    """A simulated course behind a fake EV3 sysfs tree. ``close()`` removes the tree."""

    def __init__(self, course: str, robot: RobotProfile | str = "ev3", *, seed: int = 0) -> None:
        from etrobo_dsl.sim import Simulator

        self.profile = robot if isinstance(robot, RobotProfile) else load_robot(robot)
        self.sim = Simulator(course=course, robot=self.profile, seed=seed)
        cfg = device_config(self.profile, "ev3dev", DEFAULT_PORTS)
        self.ports = cfg.ports
        st = self.profile.section("steering")
        self._counts = float(st.get("counts_per_deg", 8))
        self._rate = float(st.get("max_rate_deg_s", 240))
        self._pwm_max = float(st.get("pwm_max", 75))
        self._limit = float(self.profile.limits.get("steer_limit_deg", 80))
        self._dir = scratch_dir("etrobo-rehearsal-")
        # the tree lives in RAM: remove it at exit even if nobody calls close()
        self._cleanup = weakref.finalize(self, shutil.rmtree, self._dir, True)
        motors = {self.ports["left_motor"]: "lego-ev3-l-motor", self.ports["right_motor"]: "lego-ev3-l-motor"}
        if "steer_motor" in self.ports:  # a differential robot has none
            motors[self.ports["steer_motor"]] = "lego-ev3-m-motor"
        sensors = {self.ports[r]: d for r, d in _SENSOR_DRIVERS.items() if r in self.ports}
        self.alive = True
        self.calibrating: Surface | None = None
        self._press_tick = 0
        self._reading: Reading = self.sim.read()
        self.fake = FakeEV3Sysfs(self._dir, motors=motors, sensors=sensors,
                                 battery_v=self._reading.battery_v, world=self._world)
        self._publish(self._reading)
        self.fake.publish()

    def device(self) -> "RehearsalDevice":
        """The ev3dev adapter on the fake tree, on the simulator's clock."""
        ev3 = EV3DevDevice(self.profile, sysfs_root=self.fake.root, clock=self.fake.clock, sleep=self.fake.sleep)
        return RehearsalDevice(ev3, self)

    def score(self) -> dict[str, Any]:
        return dict(self.sim.score())

    def close(self) -> None:
        self.sim.close()
        self.fake.close()  # keeps the motor log for inspection
        self._cleanup()

    # -- the bridge: one simulator period per fake time step -------------------
    def _world(self, fake: FakeEV3Sysfs, dt: float) -> None:
        if self.calibrating is not None:
            self._calibration_tick(fake)
            return
        m = fake.motors
        left = m[self.ports["left_motor"]].effective_duty
        right = m[self.ports["right_motor"]].effective_duty
        target = 0.0
        if "steer_motor" in self.ports:
            steer_duty = m[self.ports["steer_motor"]].effective_duty
            # the steering motor turns the worm gear at a rate proportional to its duty
            target = self._reading.steer_deg + steer_duty / self._pwm_max * self._rate * dt
            target = max(-self._limit, min(self._limit, target))
        self.sim.write(float(left), float(right), target)
        for _ in range(max(1, round(dt / self.sim.period_s))):
            if not self.sim.sync():
                self.alive = False
                break
        self._reading = self.sim.read()
        self._publish(self._reading)

    def _publish(self, r: Reading) -> None:
        fake, p = self.fake, self.ports
        fake.motors[p["left_motor"]].position = r.enc_left_deg
        fake.motors[p["right_motor"]].position = r.enc_right_deg
        if "steer_motor" in p:
            fake.motors[p["steer_motor"]].position = r.steer_deg * self._counts
        values = {"light": ("COL-REFLECT", max(0.0, min(100.0, r.light_raw))),
                  "sonar": ("US-DIST-CM", r.sonar_cm), "gyro": ("GYRO-RATE", r.gyro_dps),
                  "touch": ("TOUCH", 1.0 if r.touch else 0.0)}
        for role, (mode, value) in values.items():
            if role in p:
                fake.sensors[p[role]].values[mode] = value
        fake.battery_v = r.battery_v

    def _calibration_tick(self, fake: FakeEV3Sysfs) -> None:
        light = self.sim.calibration_sample(self.calibrating or "white")
        if "light" in self.ports:
            fake.sensors[self.ports["light"]].values["COL-REFLECT"] = max(0.0, min(100.0, light))
        if "touch" in self.ports:
            fake.sensors[self.ports["touch"]].values["TOUCH"] = 1.0 if self._press_tick in _PRESS else 0.0
        self._press_tick += 1


class RehearsalDevice:
    """The ev3dev adapter, ending the run when the simulated robot falls or leaves the course."""

    def __init__(self, ev3: EV3DevDevice, rehearsal: Rehearsal) -> None:
        self.ev3 = ev3
        self.rehearsal = rehearsal
        self.period_s = ev3.period_s
        self.timer = ev3.timer
        # Wall-clock loop accounting. The adapter's own timer runs on the fake's
        # simulated clock, which only moves inside ``sleep`` (where the simulator
        # steps), so its loop time is always 0. The work of a tick -- adapter reads,
        # interpreter, adapter writes -- is the wall time from the end of one
        # ``sync`` to the start of the next; the simulator's physics is left out.
        self._mark: float | None = None
        self._ticks = 0
        self._total_s = 0.0
        self._max_s = 0.0
        self._over = 0

    def read(self) -> Reading:
        if self._mark is None:
            self._mark = time.perf_counter()  # the first tick starts at its first read
        return self.ev3.read()

    def write(self, left_pct: float, right_pct: float, steer_deg: float) -> None:
        self.ev3.write(left_pct, right_pct, steer_deg)

    def sync(self) -> bool:
        now = time.perf_counter()
        if self._mark is not None:
            loop = now - self._mark
            self._ticks += 1
            self._total_s += loop
            self._max_s = max(self._max_s, loop)
            self._over += loop > self.period_s
        try:
            return self.ev3.sync() and self.rehearsal.alive
        finally:
            self._mark = time.perf_counter()

    def stop_all(self) -> None:
        self.ev3.stop_all()

    def calibration_sample(self, surface: Surface) -> float:
        r = self.rehearsal
        r.calibrating, r._press_tick = surface, 0
        try:
            return self.ev3.calibration_sample(surface)
        finally:
            self._mark = None  # the prompts are not a control tick
            r.calibrating = None
            r._publish(r._reading)  # the robot is back at the start: show the course again
            r.fake.publish()

    def timing(self) -> dict[str, float | int]:
        """The adapter's schedule (ticks, deadlines on the simulated clock) with the
        measured wall-clock loop time of the adapter code path; ``over_period_ticks``
        counts ticks whose work alone took longer than the period on this machine."""
        timing = dict(self.ev3.timing())
        if self._ticks:
            timing["mean_loop_ms"] = round(self._total_s / self._ticks * 1000.0, 3)
            timing["max_loop_ms"] = round(self._max_s * 1000.0, 3)
        timing["over_period_ticks"] = self._over
        return timing

    def close(self) -> None:
        self.ev3.close()
        self.rehearsal.close()
