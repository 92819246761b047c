"""The simulated robot (the NXTrike; a differential drive in ``sim/differential.py``): implements the device port (``etrobo_dsl.devices.port``) on a course.

Model (numbers from the robot profile; assumptions documented there):

- **Drive.** Each rear motor's target surface speed is ``v0 · PWM/100 · V/9 V · gain``
  (v0 from 170 rpm and the 81.6 mm wheel ≈ 726 mm/s). The body has two degrees of
  freedom, rear-axle speed ``v`` and yaw rate ``ω`` (the rear axle does not slide
  sideways). Each rear wheel pushes towards its target with the motor time constant,
  bounded by traction; the front wheel rolls along its steering direction and resists
  sideways sliding up to ``front_grip_mm_s2`` (an implicit impulse each step). Rear
  powers that agree with the steering give the kinematic turn ``ω = v·tan δ / wheelbase``;
  disagreeing ones make the light front wheel slide. Encoders count the wheels' rotation
  in whole degrees; a blocked robot does not move and its encoders stop changing, except
  that one rear wheel against a climb edge stands while the other rolls round it (a
  skewed robot squares itself on the edge, ``physics._pivot``).
- **Steering.** The organisers' P control: PWM = clamp(3 × error, 30..75) on the
  8-counts-per-degree steering encoder, slewing at ``max_rate_deg_s`` × PWM/75 × V/9,
  limited to ±80 deg.
- **Steps.** See :mod:`etrobo_dsl.sim.terrain` and the ``sim:`` keys of the profile.
- **Light.** raw = black − (black − white) · contrast · reflectance − ambient + noise
  (+ 100 Hz flicker), rounded; the reflectance raster is blurred by the spot size.
- **Sonar.** Three rays over the beam every ``sonar.period_ms`` (≥ 15 ms); whole cm,
  255 = nothing. Only obstacles and the train echo.
"""

from __future__ import annotations

import math
from math import cos as _cos, floor as _floor, sin as _sin  # see physics.py
from pathlib import Path
from typing import Any, Iterable

from etrobo_dsl.devices.port import Reading, Surface
from etrobo_dsl.errors import CourseError, UsageError
from etrobo_dsl.robot import RobotProfile, load_robot
from etrobo_dsl.sim import differential
from etrobo_dsl.sim.course import Course, load_course
from etrobo_dsl.sim.geometry import Pose, point_in_polygon
from etrobo_dsl.sim.noise import table as noise_table
from etrobo_dsl.sim.physics import NOISE_MASK, NOISE_N, constants, constants2, step
from etrobo_dsl.sim.randomize import Conditions, draw, parse_keys
from etrobo_dsl.sim.raster import raster_for
from etrobo_dsl.sim.scoring import Scorer
from etrobo_dsl.sim.terrain import Terrain, Zones
from etrobo_dsl.sim.truth import Truth
from etrobo_dsl.tracefile import TraceRecorder

WHEELS = ("front", "rear-left", "rear-right")
#: a blocked episode this long is a ``stall`` event
STALL_S = 1.0
DEG = math.pi / 180.0


class Simulator:
    """One simulated run. Drive it through the port: ``read → write → sync`` each period."""

    def __init__(self, course: "str | Path | Course" = "R", robot: "str | RobotProfile" = "nxtrike",
                 seed: int = 0, randomize: "str | Iterable[str] | None" = (),
                 battery_v: float | None = None, layout: "Iterable[int] | None" = None,
                 start: "float | Pose | None" = None) -> None:
        from etrobo_dsl.sim.world import TrainState, World  # pymunk stays inside sim/

        self.robot = robot if isinstance(robot, RobotProfile) else load_robot(robot)
        base = load_course(course)
        self.seed = int(seed)
        self.randomize = parse_keys(randomize)
        geo, mot, st, lt, so, bat = (self.robot.section(k) for k in
                                     ("geometry", "motor", "steering", "light", "sonar", "battery"))
        sim = self.robot.section("sim")
        self.period_s = self.robot.period_s
        # physics sub-steps of at most 5 ms keep the motor model and edge checks accurate
        self.substeps = max(1, math.ceil(self.period_s / 0.005 - 1e-9))
        self.dt_s = self.period_s / self.substeps
        tr = base.train
        c = draw(self.seed, self.randomize, float(lt.get("noise_raw", 1.5)),
                 (float(bat.get("new_v", 9.0)), float(bat.get("worn_v", 7.2))),
                 tr.speed_range_mm_s if tr else None, tr.perimeter_mm if tr else 0.0,
                 base.grids[0].size if base.grids else 0)
        if battery_v is not None:
            c = Conditions(**{**c.__dict__, "battery_v": float(battery_v)})
        lay = tuple(layout) if layout is not None else c.layout
        self.course = base.with_layout(lay) if lay is not None else base
        self.conditions = c
        # geometry and model constants (plain floats for the hot loop)
        self.r_wheel = float(geo.get("wheel_diameter_mm", 81.6)) / 2
        self.tread = float(geo.get("tread_mm", 150))
        self.wheelbase = float(geo.get("wheelbase_mm", 170))
        self.sensor_ahead = self.wheelbase + float(geo.get("sensor_offset_mm", 60))
        self.sonar_ahead = float(sim.get("sonar_ahead_mm", self.sensor_ahead))
        self.v0 = float(mot.get("no_load_rpm", 170)) / 60.0 * math.pi * 2 * self.r_wheel
        self.v_nom = float(mot.get("nominal_v", 9.0))
        self.tau = float(mot.get("time_constant_s", 0.06))
        self.accel_max = float(sim.get("traction_accel_mm_s2", 5500))
        self.front_grip = float(sim.get("front_grip_mm_s2", 2350))
        self.yaw_radius = float(sim.get("yaw_radius_mm", 100))
        self.steer_limit = float(self.robot.limits.get("steer_limit_deg", 80))
        self.steer_counts = float(st.get("counts_per_deg", 8))
        self.steer_p = float(st.get("p_gain", 3.0))
        self.steer_pwm = (float(st.get("pwm_min", 30)), float(st.get("pwm_max", 75)))
        self.steer_rate = float(st.get("max_rate_deg_s", 240))
        self.black = float(lt.get("black_raw", 591))
        self.white = float(lt.get("white_raw", 542))
        self.sonar_period = max(0.015, float(so.get("period_ms", 40)) / 1000.0)  # docs/facts.md: >= 15 ms
        self.sonar_cone = float(so.get("cone_deg", 15))
        self.sonar_max = float(so.get("max_cm", 255))
        self.climb = {k: float(sim.get(k, d)) for k, d in (
            ("surge_power_pct", 90), ("surge_from_pct", 50), ("surge_window_s", 0.3),
            ("rear_climb_pct", 60), ("rear_push_s", 0.1))}
        self.still_mm_s = float(sim.get("still_mm_s", 5))
        self.gyro_noise = float(sim.get("gyro_noise_dps", 0.5))
        self.sonar_noise = float(sim.get("sonar_noise_cm", 0.5))
        foot = (float(sim.get("body_rear_mm", 60)), float(sim.get("body_front_mm", 250)),
                float(sim.get("body_width_mm", 180)))
        self.footprint = foot
        self.wheel_names = WHEELS
        if self.robot.differential:  # two driven wheels and a caster (sim/differential.py)
            differential.configure(self, geo)
        rear, front, width = foot
        self._parking_offsets = ((0, self.tread / 2), (0, -self.tread / 2), (self.wheelbase, 0),
                                 (-rear, width / 2), (-rear, -width / 2), (front, width / 2),
                                 (front, -width / 2))
        # the world
        self.raster = raster_for(self.course, float(lt.get("spot_mm", 8)))
        self.terrain = Terrain(self.course, float(sim.get("wheel_width_mm", 20)))
        self.zones = Zones(self.course, foot[1] + 60.0)
        train = None
        if self.course.train is not None:
            t = self.course.train
            train = TrainState(t, c.train_speed_mm_s or t.speed_mm_s,
                               t.phase_mm if c.train_phase_mm is None else c.train_phase_mm)
        self.world = World(self.course, foot, train)
        self.scorer = Scorer(self.course)
        # noise table: deterministic per seed, cheap to read in the loop (65536 draws: the
        # sequence repeats after ~2 min of simulated time, longer than a run)
        # (kept on disk for the first seeds: etrobo_dsl/sim/noise.py)
        self._noise = noise_table(self.seed, NOISE_N)
        self._ni = 0
        # state
        #: course distance of the start (``start``: a course distance, rear axle on the
        #: line there, or a pose); gates and sections behind it are not scored
        self.start_s_mm = 0.0
        origin = self.course.start
        if start is not None:
            origin = start if isinstance(start, Pose) else self.course.line.pose_at(float(start))
        pose = origin.local(c.start_ahead_mm, c.start_left_mm, c.start_heading_deg)
        self.x, self.y, self.th = pose.x_mm, pose.y_mm, pose.heading_deg * DEG
        self.v = 0.0
        self.om = 0.0  # yaw rate, rad/s counter-clockwise
        self.delta = 0.0
        self.enc_l = self.enc_r = 0.0
        self.cmd_l = self.cmd_r = self.cmd_steer = 0.0
        self.n = 0  # physics steps
        self.ticks = 0  # control periods
        self.t = 0.0
        self.sonar = 255.0
        self._next_sonar = 0.0
        self.levels = [-1, -1, -1]
        self.push_since = [-1.0, -1.0, -1.0]
        self.t_low = 0.0
        self.failure: dict[str, Any] | None = None
        self.ended = False
        self.contacts: list[str] = []
        #: what happened on the course, as it happened: (t, kind, text, x, y) of the rear
        #: axle; gate crossings, contacts, wheels onto boards, the end, stalls (rare: no
        #: per-tick cost)
        self.events: list[tuple[float, str, str, float, float]] = []
        self.stall_since = self.stall_last = -1.0  # the current blocked episode (physics)
        self.stall_what = ""
        self.recorder: TraceRecorder | None = None
        self._samples: tuple[list[tuple[float, float]], list[float]] | None = None
        self._touch_until = -1.0
        self._every = 1
        self._light = self.black
        self._k = constants(self)
        self._k2 = constants2(self)
        self._kr = self._read_constants()
        if start is not None:
            self.start_s_mm = float(start) if not isinstance(start, Pose) else self.course_distance_mm()
            self.scorer.start_at(self.start_s_mm)
        self._check_start()

    # -- the device port ---------------------------------------------------------
    def read(self) -> Reading:
        """The sensors at the start of this period."""
        (black, scale, offset, noise, flicker, ahead, inv_px, data, width, height, gyro_noise,
         battery) = self._kr
        th = self.th
        ix = int((self.x + ahead * _cos(th)) * inv_px)
        iy = int((self.y + ahead * _sin(th)) * inv_px)
        refl = data[iy * width + ix] if 0 <= ix < width and 0 <= iy < height else 255
        tab = self._noise
        ni = (self._ni + 1) & NOISE_MASK
        self._ni = (ni + 1) & NOISE_MASK
        raw = black - scale * refl - offset + noise * tab[ni]
        if flicker:
            raw += flicker * _sin(628.3185307179587 * self.t)  # 100 Hz mains flicker
        self._light = light = float(round(raw))
        counts = self.steer_counts
        return Reading(self.t, light, float(_floor(self.enc_l)), float(_floor(self.enc_r)),
                       round(self.delta * counts) / counts, self.sonar,
                       -self.om / DEG + gyro_noise * tab[self._ni], battery, self.t < self._touch_until)

    def write(self, left_pct: float, right_pct: float, steer_deg: float) -> None:
        """Motor powers in % (+ forward) and the steering target in deg (+ right)."""
        self.cmd_l = -100.0 if left_pct < -100.0 else (100.0 if left_pct > 100.0 else float(left_pct))
        self.cmd_r = -100.0 if right_pct < -100.0 else (100.0 if right_pct > 100.0 else float(right_pct))
        lim = self.steer_limit
        self.cmd_steer = -lim if steer_deg < -lim else (lim if steer_deg > lim else float(steer_deg))

    def stop_all(self) -> None:
        self.cmd_l = self.cmd_r = 0.0
        self.cmd_steer = self.delta

    def calibration_sample(self, surface: Surface) -> float:
        """Raw light over the line (``black``) or over white at the start."""
        if surface not in ("black", "white"):
            raise UsageError(f"calibration surface must be 'black' or 'white', not {surface!r}")
        c = self.conditions
        refl = 0.0 if surface == "black" else 1.0
        self._ni = (self._ni + 1) & NOISE_MASK
        return float(round(self.black - (self.black - self.white) * c.contrast * refl - c.ambient_raw
                           + c.noise_raw * self._noise[self._ni]))

    def press_touch(self, duration_s: float = 0.2) -> None:
        """Hold the touch button for ``duration_s`` from now (a simulated run needs no start
        press; this is for strategies and tests that wait for one)."""
        self._touch_until = self.t + float(duration_s)

    def close(self) -> None:
        self.stop_all()

    def sync(self) -> bool:
        """Advance one control period; False once the run has ended."""
        if self.ended:
            return False
        if self.substeps == 1:
            step(self)
        else:
            for _ in range(self.substeps):
                step(self)
                if self.ended:
                    break
        self.ticks += 1
        if self.recorder is not None and self.ticks % self._every == 0:
            self.recorder.row(self.t, self.x, self.y, self.th / DEG, self._light, self.sonar, self.cmd_l,
                              self.cmd_r, self.delta, self.v)
            self.recorder.extra("gyro_dps", -self.om / DEG)  # the yaw rate the gyro reads, less its noise
        return not self.ended

    # -- ground truth, score, trace -------------------------------------------------
    @property
    def truth(self) -> Truth:
        names = self.terrain.wheel_boards(self.levels)
        return Truth(self.t, self.x, self.y, self.th / DEG, self.v, self.delta, names,
                     tuple(self.contacts), self.ended, self.failure,
                     tuple(g.name for g in self.course.gates if g.name in self.scorer.gate_t))

    def course_distance_mm(self) -> float:
        """Course distance ``s`` of the line point nearest the rear axle (ground truth);
        the first of equally near points, every 10 mm of the drawn line."""
        if self._samples is None:
            self._samples = self.course.line.points(10.0)
        pts, ss = self._samples
        x, y = self.x, self.y
        best, best_d = -1, math.inf
        for i, (px, py) in enumerate(pts):
            dx, dy = px - x, py - y
            d = dx * dx + dy * dy
            if d < best_d:
                best, best_d = i, d
        if best < 0:  # no drawn line, or a pose that is not a number (numpy's argmin: the first)
            return ss[0] if ss else 0.0
        return ss[best]

    def pose_of(self, part: str) -> tuple[float, float]:
        """Course position of ``rear``, ``front``, ``rear-left``, ``rear-right``, ``sensor``, ``sonar``."""
        p = Pose(self.x, self.y, self.th / DEG)
        ahead, left = {"rear": (0, 0), "front": (self.wheelbase, 0), "rear-left": (0, self.tread / 2),
                       "rear-right": (0, -self.tread / 2), "sensor": (self.sensor_ahead, 0),
                       "sonar": (self.sonar_ahead, 0)}[part]
        return p.point(ahead, left)

    def score(self) -> dict[str, Any]:
        self._parking_check(final=True)
        self.stall_begin(math.inf, 0)  # the last stall, if it lasted, up to the end
        return self.scorer.result(self.t, self.failure)

    def stall_begin(self, t: float, blocked: int) -> None:
        """A new blocked episode starts at ``t`` (physics calls this only while the robot
        is blocked): the previous one becomes a ``stall`` event if it lasted
        ``STALL_S``; ``blocked`` is the mask of the wheels against an edge."""
        t0, t1 = self.stall_since, self.stall_last
        if t0 >= 0.0 and t1 - t0 >= STALL_S:
            to = f"{t1:.1f} s"
            if t == math.inf and self.t - t1 < 0.05:  # still blocked when the run ended
                limit = self.failure is not None and self.failure["kind"] == "time_limit"
                to = "the time limit" if limit else "the end of the run"
            text = f"against {self.stall_what} from {t0:.1f} s to {to}"
            self.events.append((t0, "stall", text, self.x, self.y))
            if self.recorder is not None:
                self.recorder.mark(t0, "stall", text, "sim")
        self.stall_since = self.stall_last = t
        if t != math.inf:
            self.stall_what = self._stall_what(blocked)

    def _stall_what(self, blocked: int) -> str:
        """What the blocked wheels stand against: a board's edge, or an obstacle."""
        half = 0.5 * self.tread
        ter = self.terrain
        found = []
        for i, (ahead, left) in enumerate(((self.wheelbase, 0.0), (0.0, half), (0.0, -half))):
            if not blocked >> i & 1:
                continue
            for nudge in (10.0, -10.0):
                p = Pose(self.x, self.y, self.th / DEG).point(ahead + nudge, left)
                b = ter.board_at(*p)
                if b >= 0 and b != self.levels[i]:
                    found.append(f"the edge of {ter.names[b]} ({WHEELS[i]} wheel)")
                    break
        if found:
            return ", ".join(found)
        return f"obstacle {self.contacts[-1]}" if self.contacts else "an obstacle"

    def record(self, every: int = 1, recorder: TraceRecorder | None = None) -> TraceRecorder:
        """Record every ``every``-th tick into ``recorder`` (a new one by default)."""
        self._every = max(1, int(every))
        self.recorder = recorder or TraceRecorder()
        self.recorder.meta.update({"course": self.course.name, "course_source": self.course.source,
                                   "robot": self.robot.name, "seed": self.seed,
                                   "randomize": sorted(self.randomize), "period_s": self.period_s,
                                   "layout": list(self.course.layout) if self.course.layout else None,
                                   "battery_v": self.conditions.battery_v})
        return self.recorder

    @property
    def trace(self) -> TraceRecorder | None:
        return self.recorder

    def mark(self, t_s: float, kind: str, text: str, source: str = "") -> None:
        """Something happened on the course (called when it happens, never per tick)."""
        self.events.append((t_s, kind, text, self.x, self.y))
        if self.recorder is not None:
            self.recorder.mark(t_s, kind, text, source)

    def set_label(self, text: str) -> None:
        if self.recorder is not None:
            self.recorder.set_label(text)

    # -- helpers used by physics ------------------------------------------------------
    def _read_constants(self) -> tuple[Any, ...]:
        """Light model constants folded once per run (see the module docstring)."""
        c = self.conditions
        r = self.raster
        return (self.black, (self.black - self.white) * c.contrast / 255.0, c.ambient_raw, c.noise_raw,
                c.flicker_raw, self.sensor_ahead, 1.0 / r.pixel_mm, r.data, r.width, r.height,
                self.gyro_noise, c.battery_v)

    def _end(self, kind: str, where: str, x: float, y: float) -> None:
        self.ended = True
        self.failure = {"kind": kind, "t_s": round(self.t, 6), "x_mm": round(x, 1), "y_mm": round(y, 1),
                        "s_mm": round(self.course_distance_mm(), 0), "where": where}
        self.mark(self.t, kind, where, "sim")

    def _parking_check(self, final: bool = False) -> None:
        if not self.course.parking:
            return
        still = abs(self.v) < self.still_mm_s
        # the wheels and the body's corners, as Pose.point places them (the same arithmetic)
        h = math.radians(self.th / DEG)
        c, sn, x, y = _cos(h), _sin(h), self.x, self.y
        pts = [(x + c * a - sn * b, y + sn * a + c * b) for a, b in self._parking_offsets]
        for name, poly in self.course.parking.items():
            inside = all(point_in_polygon(px, py, poly) for px, py in pts)
            self.scorer.parking(self.t, name, inside, still)

    def _check_start(self) -> None:
        w, h = self.course.mat_mm
        if not (0 < self.x < w and 0 < self.y < h):
            raise CourseError(f"{self.course.source}: start: the start ({self.x:.0f}, {self.y:.0f}) mm "
                              "is outside the mat", hint="check 'start' and 'line.start' against 'mat'")
        for i, part in enumerate(WHEELS):
            self.levels[i] = self.terrain.board_at(*self.pose_of(part))

