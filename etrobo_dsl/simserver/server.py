"""``etrobo-dsl sim-server``: a stand-in for the official simulator, driven by ours.

It speaks the official simulator's UDP protocol (:mod:`.protocol`) on loopback, so an
etrobo-python program — ``etrobo-dsl run --device etrobo-python``, or any team's own
handler — runs against the pymunk world, headless.

Lockstep (the default): each datagram the controller sends is answered with the world
one controller period later, so the run is deterministic and as fast as the
controller answers. ``realtime=True`` paces the world to the wall clock instead, as
the official simulator does, using the controller's latest command.

Our choices where the official simulator's behaviour is not documented (docs/devices.md):

- The world starts when the controller's first datagram arrives; the answer to it is
  the world at time 0, sent twice (etrobo-python takes the first as its connection
  handshake and runs its handler on the second), so the clock the controller sees
  runs one period ahead of the world's and the controller's first command acts on
  the first period, as in ``etrobo-dsl sim``.
- The reflected light is the robot profile's raw light value (0..100); the colour
  id is 1 (black) below the middle of the profile's black..white and 6 (white) above;
  RGB are the reflected value scaled to 0..255; ambient is 0; the gyro angle is the
  integrated yaw rate, + = turning right, like the rate.
- When the run ends (goal, fall, time limit) the measurement is ``END``; the world
  stands still but keeps answering, so the controller ends its run itself.
- In lockstep, a controller that does not answer within ``answer_timeout_s`` gets the
  next period anyway (counted as ``late``), as the wall clock would give it.
"""

from __future__ import annotations

import json
import socket
import threading
import time
from dataclasses import dataclass, field
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from typing import Any
from urllib.parse import parse_qs, urlparse

from etrobo_dsl.errors import UsageError
from etrobo_dsl.robot import RobotProfile
from etrobo_dsl.simserver import protocol as p

MEASUREMENTS = ("READY", "GO", "END")


@dataclass
class Stats:
    packets_in: int = 0
    packets_out: int = 0
    bad_packets: int = 0
    late: int = 0
    ticks: int = 0
    wall_s: float = 0.0  # from the controller's first datagram to its last
    connected: bool = False
    errors: list[str] = field(default_factory=list)


class SimServer:
    """One course side of the stand-in: a Simulator behind the UDP protocol."""

    def __init__(self, course: str, robot: RobotProfile, *, side: str = "left",
                 host: str = "127.0.0.1", seed: int = 0, realtime: bool = False,
                 answer_timeout_s: float = 1.0, idle_exit_s: float | None = None,
                 trace: bool = False, start: str | None = None) -> None:
        if side not in p.PORTS:
            raise UsageError(f"course side must be left or right, not {side!r}")
        ports = robot.section("devices").get("simulator", {}).get("ports", {})
        missing = [r for r in ("left_motor", "right_motor") if not ports.get(r)]
        if missing:
            raise UsageError(f"robot profile {robot.name!r} has no devices.simulator ports for "
                             f"{', '.join(missing)}", hint="use --robot hackev, or add the ports")
        slots = p.motor_slots()
        self.wheels = []
        for role in ("left_motor", "right_motor"):
            port = str(ports[role])
            if port not in slots:
                raise UsageError(f"devices.simulator.{role} is {port!r}, not a motor port A-D")
            self.wheels.append(slots[port])
        self.course_name, self.seed, self.trace = course, seed, trace
        self.robot = robot
        self.start = start
        self.sim = self._new_world(start)
        self.side = side
        self.host = host
        self.realtime = realtime
        self.answer_timeout_s = answer_timeout_s
        self.idle_exit_s = idle_exit_s
        self.period_us = round(self.sim.period_s * 1_000_000)
        self.light_mid = (float(robot.section("light").get("black_raw", 0)) +
                          float(robot.section("light").get("white_raw", 100))) / 2.0
        self.stats = Stats()
        self.measurement = "READY"
        self.gyro_angle = 0.0
        self.offsets = [0.0] * p.SLOTS
        self.lock = threading.Lock()
        self._stop = threading.Event()
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        try:
            self.sock.bind((host, p.PORTS[side][0]))
        except OSError as exc:
            self.sock.close()
            raise UsageError(f"cannot listen on {host}:{p.PORTS[side][0]} ({exc.strerror}): "
                             "another simulator or sim-server runs on this course side",
                             hint="stop it, or use the other side with --side") from None
        self.peer = (host, p.PORTS[side][1])

    # ------------------------------------------------------------------ the world
    def _new_world(self, start: str | None) -> Any:
        """A simulator at the course's start, or at ``start`` (``s=14250mm`` or
        ``X,Y,HEADING``, as ``etrobo-dsl sim --start``)."""
        from etrobo_dsl.sim import Simulator
        from etrobo_dsl.sim.geometry import Pose
        from etrobo_dsl.startpoint import parse_start

        at = parse_start(start, "start") if start else None
        sim = Simulator(course=self.course_name, robot=self.robot, seed=self.seed,
                        start=Pose(*at) if isinstance(at, tuple) else at)
        if self.trace:
            sim.record()
        return sim

    def set_start(self, start: str) -> None:
        """The start pose preference: only before a controller has connected."""
        with self.lock:
            if self.stats.connected:
                raise UsageError("the run has begun: the start pose can be set only before "
                                 "the controller connects")
            self.sim = self._new_world(start)
            self.start = start

    def _state(self, clock_us: int, controller_us: int) -> bytearray:
        r = self.sim.read()
        buf = p.new_packet(p.MAGIC_RX, controller_us, clock_us)
        light = max(0, min(100, int(round(r.light_raw))))
        p.put(buf, p.RX, "reflect", light)
        p.put(buf, p.RX, "color", 1 if light < self.light_mid else 6)
        p.put(buf, p.RX, "rgb", *([round(light * 2.55)] * 3))
        p.put(buf, p.RX, "gyro_rate", int(round(r.gyro_dps)))
        p.put(buf, p.RX, "gyro_angle", int(round(self.gyro_angle)))
        p.put(buf, p.RX, "sonar", int(round(r.sonar_cm)))
        p.put(buf, p.RX, "touch", int(bool(r.touch)))
        for (slot, rev), enc in zip(self.wheels, (r.enc_left_deg, r.enc_right_deg)):
            p.put(buf, p.RX, "count", int(round((enc - self.offsets[slot]) * (-1 if rev else 1))),
                  slot=slot)
        return buf

    def _apply(self, data: bytes) -> None:
        powers = []
        for slot, rev in self.wheels:
            raw = p.get(data, p.TX, "power", slot=slot)[0]
            if p.get(data, p.TX, "reset_count", slot=slot)[0]:
                r = self.sim.read()
                self.offsets[slot] = r.enc_left_deg if (slot, rev) == self.wheels[0] else r.enc_right_deg
            powers.append(-raw if rev else raw)
        if p.get(data, p.TX, "gyro_reset")[0]:
            self.gyro_angle = 0.0
        self.sim.write(float(powers[0]), float(powers[1]), 0.0)

    def _step(self) -> None:
        with self.lock:
            if self.measurement == "END":
                return
            alive = self.sim.sync()
            self.gyro_angle += self.sim.read().gyro_dps * self.sim.period_s
            self.stats.ticks += 1
            if not alive or self.sim.t >= float(self.sim.course.time_limit_s):
                self.measurement = "END"

    # ------------------------------------------------------------------ serving
    def stop(self) -> None:
        self._stop.set()

    def serve(self) -> Stats:
        """Answer the controller until ``stop()``, or until it has been silent for
        ``idle_exit_s`` after it connected."""
        wall0 = None
        clock_us = 0
        last_in = time.monotonic()
        next_due = None
        self.sock.settimeout(0.05)
        try:
            while not self._stop.is_set():
                try:
                    data, addr = self.sock.recvfrom(p.SIZE + 1)
                except socket.timeout:
                    data = None
                now = time.monotonic()
                if data is not None:
                    try:
                        h = p.check(data, p.MAGIC_TX)
                    except p.ProtocolError as exc:
                        self.stats.bad_packets += 1
                        self.stats.errors.append(str(exc))
                        data = None
                if data is not None:
                    last_in = now
                    if wall0 is None:
                        wall0 = time.perf_counter()
                    self.stats.wall_s = time.perf_counter() - wall0
                    self.stats.packets_in += 1
                    self.peer = (addr[0], p.PORTS[self.side][1])
                    if not self.stats.connected:  # the handshake: the world at 0, twice
                        self.stats.connected = True
                        if self.measurement == "READY":
                            self.measurement = "GO"
                        clock_us = self.period_us
                        self._send(self._state(clock_us, h.controller_us))
                        self._send(self._state(clock_us, h.controller_us))
                        next_due = now + (self.sim.period_s if self.realtime else self.answer_timeout_s)
                        continue
                    with self.lock:
                        self._apply(data)
                    if not self.realtime:
                        clock_us = self._tick(clock_us, h.controller_us)
                        next_due = now + self.answer_timeout_s
                        continue
                if not self.stats.connected:
                    continue
                if next_due is not None and now >= next_due:
                    if self.realtime:
                        next_due += self.sim.period_s
                    else:
                        self.stats.late += 1  # the controller missed its answer: time goes on
                        next_due = now + self.answer_timeout_s
                    clock_us = self._tick(clock_us, clock_us)
                if self.idle_exit_s is not None and now - last_in > self.idle_exit_s:
                    break
        finally:
            self.sock.close()
        return self.stats

    def _tick(self, clock_us: int, controller_us: int) -> int:
        """One period on: step the world and send it; the new clock."""
        self._step()
        clock_us += self.period_us
        self._send(self._state(clock_us, controller_us))
        return clock_us

    def _send(self, buf: bytearray) -> None:
        try:
            self.sock.sendto(buf, self.peer)
            self.stats.packets_out += 1
        except OSError as exc:  # nobody listens yet: the controller will ask again
            self.stats.errors.append(f"send: {exc.strerror}")

    # ------------------------------------------------------------------ HTTP control
    def status(self) -> dict[str, Any]:
        with self.lock:
            score = self.sim.score()
            gates = {f"GATE{i + 1}": round(t, 3) for i, t in enumerate(
                self.sim.scorer.gate_t.values())} if hasattr(self.sim, "scorer") else {}
            side = {"RUN_TIME": round(self.sim.t, 3), **gates,
                    "GOAL": bool(score.get("completed")),
                    "RESULT": score.get("result_time_s")}
            side["START"] = self.start or "course start"
            return {"MEASUREMENT": self.measurement, self.side.upper(): side,
                    "ticks": self.stats.ticks, "late": self.stats.late}

    def measure(self, what: str) -> None:
        with self.lock:
            if what == "PREPARE":
                self.measurement = "READY"
            elif what == "GO":
                self.measurement = "GO"
            elif what == "END":
                self.measurement = "END"
            else:
                raise UsageError(f"MEASUREMENT must be PREPARE, GO or END, not {what!r}")


def http_server(servers: list[SimServer], host: str, port: int) -> ThreadingHTTPServer:
    """The control endpoint: ``GET /`` the state; ``GET /?MEASUREMENT=PREPARE|GO|END``."""

    class Handler(BaseHTTPRequestHandler):
        def do_GET(self) -> None:  # noqa: N802 - http.server's name
            query = parse_qs(urlparse(self.path).query)
            try:
                for what in query.get("MEASUREMENT", []):
                    for s in servers:
                        s.measure(what.upper())
                body: dict[str, Any] = {}
                for s in servers:
                    body.update(s.status())
                self._reply(200, body)
            except UsageError as exc:
                self._reply(400, {"error": str(exc)})

        def do_POST(self) -> None:  # noqa: N802 - http.server's name
            """Preferences: ``{"start": "s=14250mm"}`` or ``{"start": "1200mm,800mm,90deg"}``."""
            try:
                size = int(self.headers.get("Content-Length") or 0)
                if size > 4096:
                    raise UsageError("preferences larger than 4 KB")
                prefs = json.loads(self.rfile.read(size) or b"{}")
                if not isinstance(prefs, dict) or set(prefs) - {"start"}:
                    raise UsageError('preferences must be a JSON object with "start"')
                if "start" in prefs:
                    for s in servers:
                        s.set_start(str(prefs["start"]))
                body: dict[str, Any] = {}
                for s in servers:
                    body.update(s.status())
                self._reply(200, body)
            except (UsageError, ValueError) as exc:
                self._reply(400, {"error": str(exc)})

        def _reply(self, code: int, body: dict[str, Any]) -> None:
            data = json.dumps(body).encode()
            self.send_response(code)
            self.send_header("Content-Type", "application/json")
            self.send_header("Content-Length", str(len(data)))
            self.end_headers()
            self.wfile.write(data)

        def log_message(self, format: str, *args: Any) -> None:  # noqa: A002 - quiet
            pass

    httpd = ThreadingHTTPServer((host, port), Handler)
    threading.Thread(target=httpd.serve_forever, name="sim-server-http", daemon=True).start()
    return httpd
