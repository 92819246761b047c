"""``etrobo-dsl run STRATEGY --device ev3dev|nxt``: run a strategy on a robot.

Order, so nothing moves before everything is known to be right:
1. lint the strategy (with ``--set`` overrides); refuse on any error;
2. check the sensors the strategy needs against the ones this robot has on this
   backend (the linter's own missing-sensor rule, E108, run against the device's
   sensor list); refuse with the same diagnostics;
3. connect to the device (a clear error naming the port or address if it is absent);
4. calibrate on the device (prompt / touch button), confirm the start (unless --yes);
5. run under :class:`~etrobo_dsl.devices.failsafe.FailSafe`: every way out stops
   the motors; the trace recorded so far is written in every case.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import os
import sys
import tempfile
from pathlib import Path
from typing import Any

import yaml

from etrobo_dsl.errors import DeviceError, StrategyError, UsageError
from etrobo_dsl.locate import strategy_course, strategy_robot
from etrobo_dsl.robot import RobotProfile, load_robot

#: the profile a backend uses when neither --robot nor the strategy names one
DEFAULT_ROBOT = {"ev3dev": "ev3", "nxt": "nxtrike", "etrobo-python": "hackev"}


def positive_float(unit: str) -> Any:
    """An argparse type: a finite number above 0 (a period or limit of 0 or less would
    spin the control loop or end the run at its first tick)."""
    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"invalid number: {text!r}") from None
        if not math.isfinite(value) or value <= 0:
            raise argparse.ArgumentTypeError(f"must be more than 0 {unit}, got {text}")
        return value

    parse.__name__ = f"number of {unit}"
    return parse


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("strategy", help="strategy file (.etr or .yaml)")
    parser.add_argument("--device", required=True, choices=("ev3dev", "nxt", "etrobo-python"),
                        help="device backend")
    parser.add_argument("--backend", choices=("simulator", "raspike_art", "raspike"), default="simulator",
                        help="etrobo-python: the official simulator (or etrobo-dsl sim-server), "
                             "RasPike-ART or RasPike (default simulator)")
    parser.add_argument("--side", choices=("left", "right"), default="left",
                        help="etrobo-python simulator: the course side (left: UDP 54001/54002, "
                             "right: 54003/54004; default left)")
    parser.add_argument("--host", metavar="HOST",
                        help="etrobo-python simulator: the simulator's address (default: the "
                             "library's, 127.0.0.1)")
    parser.add_argument("--peer-timeout", type=positive_float("s"), default=5.0, metavar="S",
                        help="etrobo-python: end the run when the peer is silent for S seconds "
                             "(the library's timeout; default 5)")
    parser.add_argument("--etrobo-log", metavar="FILE",
                        help="etrobo-python: write the library's binary run log to FILE")
    parser.add_argument("--address", metavar="ADDR",
                        help="nxt: usb, a Bluetooth address 00:16:53:..., HOST:PORT of nxt-server, or the "
                             "brick's name; ev3dev: the device tree (default /sys/class); "
                             "etrobo-python raspike_art/raspike: the hub's serial port "
                             "(default the library's, /dev/USB_SPIKE)")
    parser.add_argument("--robot", metavar="ROBOT", help="robot profile (default: the strategy's, "
                        "else ev3 for ev3dev and nxtrike for nxt)")
    parser.add_argument("--trace", metavar="FILE", help="write the run's trace (.npz) for 'etrobo-dsl plot'")
    parser.add_argument("--set", dest="overrides", action="append", default=[], metavar="NAME=VALUE",
                        help="override a param (repeatable), e.g. --set back_up=20mm")
    parser.add_argument("--period", type=positive_float("ms"), metavar="MS", help="control period in ms "
                        "(default: the profile's devices.BACKEND.period_ms)")
    parser.add_argument("--time-limit", type=positive_float("s"), default=120.0, metavar="S",
                        help="end the run after S seconds (default 120, the course limit)")
    parser.add_argument("--rehearse", metavar="COURSE",
                        help="ev3dev only: no robot; run the real ev3dev2 code on a fake device tree "
                             "driven by the simulator on COURSE")
    parser.add_argument("--yes", action="store_true", help="start without asking for confirmation")


def run(args: argparse.Namespace) -> int:
    path = os.fspath(args.strategy)
    if args.trace:  # a typo in the trace path is refused before anything moves
        from etrobo_dsl.fileio import check_output_path

        check_output_path(args.trace, "trace")  # the trace is written to exactly this name
    strategy, parsed = _checked(path, args.overrides)
    profile = load_robot(strategy_robot(strategy, path, args.robot, DEFAULT_ROBOT[args.device]))
    section = args.backend if args.device == "etrobo-python" else args.device
    if section not in profile.section("devices"):
        raise DeviceError(f"robot profile {profile.name!r} has no devices.{section} section "
                          f"(which ports the motors and sensors are on)",
                          hint=f"use --robot {DEFAULT_ROBOT[args.device]}, or add the section to the profile")
    _check_device_sensors(path, strategy, profile, section)
    from etrobo_dsl.devices.calibrate import StreamPrompt

    prompt = StreamPrompt()
    rehearsal = None
    if args.rehearse:
        if args.device != "ev3dev":
            raise UsageError("--rehearse works with --device ev3dev only")
        from etrobo_dsl.rehearsal import Rehearsal

        rehearsal = Rehearsal(args.rehearse, profile)
        device: Any = rehearsal.device()
        prompt_used = None
    else:
        if args.device == "etrobo-python":
            from etrobo_dsl.devices.etrobo import EtroboPythonDevice

            period_s = args.period / 1000.0 if args.period else None
            device = EtroboPythonDevice(profile, backend=args.backend, course=args.side, host=args.host,
                                        period_s=period_s, prompt=prompt, logfile=args.etrobo_log,
                                        timeout_s=args.peer_timeout, serial=args.address)
            prompt_used = None if args.backend == "simulator" else prompt
        else:
            device = open_device(args.device, profile, args.address, args.period, prompt)
            prompt_used = prompt
    meta = {"strategy": strategy.name, "path": path, "device": args.device, "robot": profile.name,
            "address": args.address or "", "overrides": list(args.overrides)}
    origin = (0.0, 0.0, 0.0)
    if rehearsal is not None:
        meta.update({"course": args.rehearse, "rehearsal": True})
        truth = rehearsal.sim.truth
        origin = (truth.x_mm, truth.y_mm, truth.heading_deg)
    elif strategy.course:
        origin = _course_start(str(strategy_course(strategy, path)), meta)
    code = execute(strategy, parsed, profile, device, meta=meta, trace_path=args.trace, origin=origin,
                   confirm=None if (args.yes or prompt_used is None) else prompt_used,
                   time_limit_s=args.time_limit, name=f"{args.device} robot")
    if rehearsal is not None:
        score = rehearsal.score()
        failure = rehearsal.sim.failure
        state = "completed" if score.get("completed") else "not completed"
        print(f"rehearsal on {args.rehearse}: {state}, run time {float(score.get('run_time_s', 0)):.2f} s"
              + (f"; {failure['kind']} at {failure['t_s']} s ({failure['where']})" if failure else ""))
    return code


def _course_start(course: str, meta: dict[str, Any]) -> tuple[float, float, float]:
    """The start pose of the strategy's course, so a real run's trace overlays the course plot."""
    try:
        from etrobo_dsl.sim import load_course

        start = load_course(course).start
    except Exception:  # noqa: BLE001 - an unknown course only costs the overlay
        return (0.0, 0.0, 0.0)
    meta["course"] = course
    return (start.x_mm, start.y_mm, start.heading_deg)


def open_device(backend: str, profile: RobotProfile, address: str | None, period_ms: float | None,
                prompt: Any) -> Any:
    """Connect to the robot (hardware library imported only now)."""
    period_s = period_ms / 1000.0 if period_ms else None
    if backend == "ev3dev":
        from etrobo_dsl.devices.ev3dev import EV3DevDevice

        return EV3DevDevice(profile, sysfs_root=address, prompt=prompt, period_s=period_s)
    from etrobo_dsl.devices.nxt import NXTDevice

    return NXTDevice(profile, address=address, prompt=prompt, period_s=period_s)


def execute(strategy: Any, overrides: dict[str, Any], profile: RobotProfile, device: Any, *,
            meta: dict[str, Any], trace_path: str | None, confirm: Any, time_limit_s: float,
            name: str, out: Any = None, origin: tuple[float, float, float] = (0.0, 0.0, 0.0)) -> int:
    """Bind and run ``strategy`` on ``device`` under the fail-safe; returns the exit code.

    The trace (when asked for) is written in ``finally``: after a fault, Ctrl-C or a
    SIGTERM it holds everything up to the tick that failed.
    """
    from etrobo_dsl.devices.failsafe import FailSafe, RunAborted
    from etrobo_dsl.devices.realtime import format_timing
    from etrobo_dsl.runtime import EventLog, bind

    out = out or sys.stdout
    log = EventLog()
    recorder = _recorder(meta) if trace_path else None
    if recorder is not None:
        log.listener = lambda e: recorder.mark(e.t_s, e.kind, f"{e.name} {e.detail}".strip(), e.where)
    safe = FailSafe(device, name=name)
    result, code = None, 0
    try:
        program = bind(strategy, overrides=overrides, robot=profile, check=False, log=log)
        with safe:
            factory = _frontend_factory(recorder, log, confirm, device, origin)
            result = program.run(safe, time_limit_s=time_limit_s, frontend=factory)
    except RunAborted as exc:
        code = exc.exit_code
    except KeyboardInterrupt:
        code = 130
    finally:
        try:
            timing = safe.timing()
            if recorder is not None:
                recorder.meta.update({"timing": timing, "fault": safe.fault or "",
                                      "end_reason": result.end_reason if result else "aborted"})
                try:
                    print(f"trace: {recorder.save(trace_path)}", file=out)
                except OSError as exc:
                    print(f"etrobo-dsl run: could not write the trace {trace_path}: {exc}", file=sys.stderr)
            print(format_timing(timing), file=out)
            if safe.stop_error:
                print(f"etrobo-dsl run: WARNING: {safe.stop_error}", file=sys.stderr)
        finally:
            device.close()
    if result is not None:
        print(f"{result.strategy}: {result.end_reason} after {result.t_end_s:.2f} s ({result.ticks} ticks)",
              file=out)
        for item in result.items:
            t = item.time_s
            print(f"  {item.name}: {'-' if t is None else f'{t:.2f} s'}", file=out)
    if code:
        print(f"etrobo-dsl run: {safe.fault or 'interrupted'}; motors stopped", file=sys.stderr)
    return code


def _recorder(meta: dict[str, Any]) -> Any:
    from etrobo_dsl.tracefile import TraceRecorder

    return TraceRecorder(meta=dict(meta))


def _frontend_factory(recorder: Any, log: Any, confirm: Any, device: Any,
                      origin: tuple[float, float, float]) -> Any:
    """The runtime's front end, plus a trace row per tick and the start confirmation.

    The runtime builds the front end right after calibration and before the first
    motor command: the one moment to ask "ready?".
    """
    from etrobo_dsl.mechanisms.sensing import FrontEnd

    def factory(robot: Any, black: float, white: float, threshold: float) -> Any:
        if confirm is not None:
            from etrobo_dsl.devices.calibrate import wait_for_user

            timer = getattr(device, "timer", None)
            wait_for_user("ready: the motors will move. Press Enter to start (Ctrl-C stops at any time)",
                          confirm, None, timer.sleep if timer else (lambda s: None), 0.01)
        inner = FrontEnd(robot, black, white, threshold)
        return inner if recorder is None else _RecordingFrontEnd(inner, recorder, log, origin)

    return factory


class _RecordingFrontEnd:
    """Records one trace row per tick from what the runtime computed (odometry pose),
    with the tick's reading and the powers that answer it, and the wheels' encoder
    angles as read (extra columns ``enc_left_deg``/``enc_right_deg``).

    The odometry starts at (0, 0) heading along +x, turning + = right with y to the
    right; the trace is in the course frame (y up, heading counter-clockwise), placed
    at ``origin`` (x, y, heading) = the course's start pose when there is one.
    """

    def __init__(self, inner: Any, recorder: Any, log: Any,
                 origin: tuple[float, float, float] = (0.0, 0.0, 0.0)) -> None:
        import math

        self.inner, self.recorder, self.log = inner, recorder, log
        self._label = None
        self._x0, self._y0, self._h0 = origin
        self._cos, self._sin = math.cos(math.radians(self._h0)), math.sin(math.radians(self._h0))

    def update(self, reading: Any, tick: Any) -> None:
        self.inner.update(reading, tick)

    def output(self, tick: Any) -> tuple[float, float, float]:
        left, right, steer = self.inner.output(tick)
        if self.log.label != self._label:
            self._label = self.log.label
            self.recorder.set_label(self._label)
        odo = tick.odo
        ahead, leftward = odo.x_mm, -odo.y_mm
        x = self._x0 + ahead * self._cos - leftward * self._sin
        y = self._y0 + ahead * self._sin + leftward * self._cos
        rec = self.recorder
        rec.row(tick.t_s, x, y, self._h0 - odo.heading_deg, tick.light_raw, tick.sonar_cm,
                left, right, tick.steer_deg, odo.speed_mm_s)
        # the wheels' angles as read (speed_mm_s is the odometry's filtered speed):
        # what fit-robot fits the motor to
        rec.extra("enc_left_deg", tick.enc_left_deg)
        rec.extra("enc_right_deg", tick.enc_right_deg)
        return left, right, steer


def _checked(path: str, overrides: list[str]) -> tuple[Any, dict[str, Any]]:
    from etrobo_dsl.cli.cmd_sim import print_refusal
    from etrobo_dsl.lang import parse_overrides
    from etrobo_dsl.simulate import load_checked

    try:
        report = load_checked(path, overrides)
    except StrategyError as err:
        print_refusal(path, err)
        raise StrategyError(f"{path}: not run (fix the errors above)") from None
    parsed, _diags = parse_overrides(list(overrides))
    return report.strategy, parsed


def _check_device_sensors(path: str, strategy: Any, profile: RobotProfile, backend: str) -> None:
    """E108 (missing-sensor) against the sensors this robot really has on ``backend``."""
    from etrobo_dsl.cli.cmd_sim import print_refusal
    from etrobo_dsl.devices.config import device_config
    from etrobo_dsl.lint import check_strategy

    if backend == "ev3dev":
        from etrobo_dsl.devices.ev3dev import DEFAULT_PORTS
    elif backend == "nxt":
        from etrobo_dsl.devices.nxt import DEFAULT_PORTS
    else:  # an etrobo-python backend
        from etrobo_dsl.devices.etrobo import DEFAULT_PORTS
    have = set(device_config(profile, backend, DEFAULT_PORTS).sensors) & set(profile.sensors)
    data = {**profile.data, "name": f"{profile.name} on {backend}", "sensors": sorted(have)}
    with tempfile.TemporaryDirectory() as tmp:
        fake_profile = Path(tmp) / f"{profile.name}-{backend}.yaml"
        fake_profile.write_text(yaml.safe_dump(data), encoding="utf-8")
        diags = check_strategy(dataclasses.replace(strategy, robot=str(fake_profile)))
    missing = tuple(d for d in diags if d.code == "E108")
    if missing:
        print_refusal(path, StrategyError("", diagnostics=missing))
        raise StrategyError(f"{path}: needs sensors robot {profile.name!r} does not have on {backend}; not run")
