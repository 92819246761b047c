"""Fit a robot profile's motor, steering and sensor values to recorded runs (``fit-robot``).

The models are the simulator's (``etrobo_dsl/sim/physics.py``), so a profile fitted here
makes the simulator reproduce the runs:

- **Drive.** Each recorded row is predicted from the one before by the simulator's drive
  step: each rear wheel pushes towards ``v0 · PWM/100 · V/V_nom`` with the time constant
  ``tau`` (bounded by traction), the trike's front wheel adds its side grip; the speed and
  the yaw rate before the step come from the row before (the yaw rate from the heading).
  ``v0`` and ``tau`` are fitted; ``v0`` gives ``motor.no_load_rpm`` through the wheel
  diameter. Rows that are not one control period apart, and stalls, are left out.
- **Steering slew** (steered trike): the steering P control saturates at ``pwm_max`` for
  errors above a few degrees, so the largest steady per-row steering change is the slew
  ``max_rate_deg_s · V/V_nom``; it is fitted from the rows at that plateau.
- **Light.** The ``calibration`` event's black and white samples, when the trace has them;
  the noise is the spread of the readings while the robot stands still before it moves.
- **Sonar noise.** The spread of the readings about straight lines through short windows
  while a target is in range, less the whole-cm rounding (:func:`fit_sonar`).

Each value comes with its standard error from the Jacobian at the solution,
``sqrt(diag(inv(J^T J)) · s²)`` with ``s²`` the residual variance, and the residual RMS.
SciPy is imported only here (the optional ``[fit]`` extra).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from typing import Any

import numpy as np

from etrobo_dsl.errors import UsageError
from etrobo_dsl.robot import RobotProfile
from etrobo_dsl.tracefile import Trace

@dataclass(frozen=True)
class Fitted:
    """One fitted profile value: ``section.key``, value, standard error, residual RMS."""

    section: str
    key: str
    value: float
    stderr: float
    residual: float
    unit: str
    rows: int
    old: float | None

    @property
    def name(self) -> str:
        return f"{self.section}.{self.key}"


def _scipy_optimize() -> Any:
    try:
        from scipy import optimize
    except ImportError:
        raise UsageError("fit-robot needs SciPy, which is not installed",
                         hint="pip install 'etrobo-dsl[fit]'") from None
    return optimize


def _stderr(jac: np.ndarray, resid: np.ndarray) -> np.ndarray:
    n, p = jac.shape
    s2 = float(resid @ resid) / max(1, n - p)
    try:
        cov = np.linalg.inv(jac.T @ jac) * s2
    except np.linalg.LinAlgError:
        return np.full(p, math.inf)
    return np.sqrt(np.abs(np.diag(cov)))


class _Setup:
    """What the models need from the profile and each trace."""

    def __init__(self, robot: RobotProfile) -> None:
        mot, geo, sim = robot.section("motor"), robot.section("geometry"), robot.section("sim")
        self.r_wheel = float(geo.get("wheel_diameter_mm", 81.6)) / 2
        self.v_nom = float(mot.get("nominal_v", 9.0))
        self.new_v = float(robot.section("battery").get("new_v", 9.0))
        self.amax = float(sim.get("traction_accel_mm_s2", 5500))
        self.rpm = float(mot.get("no_load_rpm", 170))
        self.tau = float(mot.get("time_constant_s", 0.06))
        self.trike = robot.data.get("drive") == "steered_trike"
        self.tread = float(geo.get("tread_mm", 150))
        self.wheelbase = float(geo.get("wheelbase_mm", 170)) if self.trike else 1.0
        self.yaw_radius = float(sim.get("yaw_radius_mm", 100))
        self.front_grip = float(sim.get("front_grip_mm_s2", 2350)) if self.trike else 0.0

    def vb(self, trace: Trace) -> float:
        v = trace.meta.get("battery_v")
        return (float(v) if isinstance(v, (int, float)) and v > 0 else self.new_v) / self.v_nom


def _drive_rows(setup: _Setup, traces: list[Trace]) -> dict[str, np.ndarray]:
    """Per usable row: the state before (speed, yaw rate from the heading), the commands
    (times V/V_nom), the steering angle, the physics step and steps, and the speed after.

    A simulated row holds the speed after the step its commands drove; a ``run --trace``
    row (its meta has ``timing``) holds the reading the tick's commands answered, so
    there the speed of row k follows the commands of row k-1. The rows' spacing (the
    control period of the run) is split into physics steps of at most 5 ms, as the
    simulator does; rows further than a quarter period from it are left out."""
    cols: dict[str, list[np.ndarray]] = {k: [] for k in ("v", "om", "ul", "ur", "delta", "now", "dt", "n")}
    for tr in traces:
        t, v = tr["t_s"], tr["speed_mm_s"]
        if len(t) < 4:
            continue
        lag = 1 if "timing" in tr.meta else 0
        vb = setup.vb(tr)
        h = np.diff(t)
        period = float(np.median(h))
        if not period > 0:
            continue
        n = max(1, math.ceil(period / 0.005 - 1e-9))
        th = np.unwrap(np.radians(tr["heading_deg"]))
        om = np.diff(th) / np.where(h > 0, h, np.inf)  # om[i]: the yaw rate after row i+1's step
        even = np.abs(h - period) < 0.25 * period
        # row k (k >= 2) starts from row k-1's speed and yaw rate (om[k-2])
        k = np.arange(2, len(t))
        ok = (even[k - 1] & even[k - 2] & ~((v[k] == 0.0) & (v[k - 1] != 0.0))
              & np.isfinite(v[k]) & np.isfinite(v[k - 1]) & np.isfinite(om[k - 2]))
        k = k[ok]
        c = k - lag
        for name, a in (("v", v[k - 1]), ("om", om[k - 2]), ("ul", tr["left_pct"][c] * vb),
                        ("ur", tr["right_pct"][c] * vb), ("delta", np.radians(tr["steer_deg"][k])),
                        ("now", v[k]), ("dt", h[k - 1] / n), ("n", np.full(len(k), n))):
            cols[name].append(a)
    return {n: np.concatenate(a) if a else np.zeros(0) for n, a in cols.items()}


def _predict(setup: _Setup, rows: dict[str, np.ndarray], v0: float, tau: float) -> np.ndarray:
    """The simulator's drive step (physics.step without boards and contacts), vectorised."""
    dt, nsteps = rows["dt"], rows["n"]
    half, rho2, amax = 0.5 * setup.tread, setup.yaw_radius ** 2, 0.5 * setup.amax
    wl, wr = v0 * 0.01 * rows["ul"], v0 * 0.01 * rows["ur"]
    v, om = rows["v"].copy(), rows["om"].copy()
    sd, lcd = np.sin(rows["delta"]), setup.wheelbase * np.cos(rows["delta"])
    den = sd * sd + lcd * lcd / rho2
    jmax = setup.front_grip * dt
    for i in range(int(nsteps.max()) if len(nsteps) else 0):
        live = nsteps > i
        fl = np.clip((wl - v + om * half) / (2 * tau), -amax, amax)
        fr = np.clip((wr - v - om * half) / (2 * tau), -amax, amax)
        v2 = v + (fl + fr) * dt
        om2 = om + (fr - fl) * half / rho2 * dt
        j = np.clip(-(v2 * sd + om2 * lcd) / den, -jmax, jmax)
        v = np.where(live, v2 + j * sd, v)
        om = np.where(live, om2 + j * lcd / rho2, om)
    return v


def fit_drive(setup: _Setup, traces: list[Trace], notes: list[str] | None = None) -> list[Fitted]:
    """``motor.no_load_rpm`` and ``motor.time_constant_s`` by nonlinear least squares:
    on the speed of the traces without encoder angles (simulated ones), on the counted
    angles of those with them (``run --trace``, :mod:`etrobo_dsl.fit_encoders`, each
    delay of :data:`~etrobo_dsl.fit_encoders.DELAYS` tried, the least residual kept).
    ``notes`` gets what the output should say about how the drive was fitted."""
    from etrobo_dsl.fit_encoders import DELAYS, EncoderFit, has_encoders

    counted = [tr for tr in traces if has_encoders(tr)]
    rows = _drive_rows(setup, [tr for tr in traces if not has_encoders(tr)])
    now = rows["now"]
    enc = EncoderFit(setup, counted) if counted else None
    enc_ok = enc is not None and enc.driven()
    speed_ok = len(now) >= 20 and np.count_nonzero(rows["ul"] + rows["ur"]) >= 10 and np.ptp(now) >= 50.0
    if not (speed_ok or enc_ok):
        raise UsageError(f"too few usable rows to fit the drive ({len(now)}): the traces need "
                         "rows one control period apart with the robot driving and its speed changing",
                         hint="record a run from standstill, e.g. 'etrobo-dsl sim S --trace run.trace'")
    if not speed_ok:
        rows = {k: v[:0] for k, v in rows.items()}
    optimize = _scipy_optimize()
    v0_start = setup.rpm / 60.0 * 2 * math.pi * setup.r_wheel
    tau_min = 2.0 * float(rows["dt"].max()) if len(rows["dt"]) else 0.01

    def resid(p: np.ndarray, delay: int | None) -> np.ndarray:
        speed = _predict(setup, rows, p[0], p[1]) - rows["now"]
        return speed if delay is None else np.concatenate([speed, enc.residual(p, delay)])  # type: ignore[union-attr]

    best, by_delay = None, {}
    for delay in (DELAYS if enc_ok else (None,)):
        res = optimize.least_squares(resid, [v0_start, setup.tau], args=(delay,), bounds=(
            [1.0, tau_min], [1e5, 10.0]), x_scale=[v0_start, setup.tau])
        by_delay[delay] = float(np.sqrt(np.mean(res.fun ** 2)))
        if best is None or res.cost < best[1].cost:
            best = (delay, res)
    assert best is not None
    delay, res = best
    if delay is not None and notes is not None:
        tried = ", ".join(f"{d}: {r:.3g}" for d, r in by_delay.items())
        notes.append(f"drive: from the encoder angles of {len(counted)} device trace(s); the commands "
                     f"drive the wheels {delay} period(s) after the reading they answer "
                     f"(the least residual, mm/s, of {tried})")
    stale = sum(1 for tr in traces if not has_encoders(tr) and "timing" in tr.meta)
    if stale and notes is not None:
        notes.append(f"drive: {stale} device trace(s) without encoder angles (written before "
                     "etrobo-dsl recorded them): fitted on the odometry's speed, whose 50 ms filter "
                     "reads as a slower motor (motor.time_constant_s comes out high); record the run again")
    jac = res.jac
    if delay is not None:
        # the counted angles step where a wheel starts or stops slipping (the encoder
        # counts its spin then): the standard errors from central differences over
        # 1 % of each value, not from the solver's Jacobian across one such step
        jac = np.stack([(resid(res.x + dx, delay) - resid(res.x - dx, delay)) / (2 * dx.sum())
                        for dx in np.diag(0.01 * res.x)], axis=1)
    se = _stderr(jac, res.fun)
    rms = float(np.sqrt(np.mean(res.fun ** 2)))
    k = 60.0 / (2 * math.pi * setup.r_wheel)
    n = len(res.fun)
    return [Fitted("motor", "no_load_rpm", float(res.x[0]) * k, float(se[0]) * k, rms, "rpm", n, setup.rpm),
            Fitted("motor", "time_constant_s", float(res.x[1]), float(se[1]), rms, "s", n, setup.tau)]


def fit_steer(setup: _Setup, robot: RobotProfile, traces: list[Trace]) -> list[Fitted]:
    """``steering.max_rate_deg_s`` from the rows where the steering slews at full PWM."""
    rates, old = [], robot.section("steering").get("max_rate_deg_s")
    for tr in traces:
        h = np.diff(tr["t_s"])
        d = np.abs(np.diff(tr["steer_deg"]))
        ok = h > 0
        rates.append(d[ok] / h[ok] / setup.vb(tr))
    r = np.concatenate(rates) if rates else np.zeros(0)
    if not len(r) or r.max() <= 0:
        return []
    top = r[r >= 0.98 * r.max()]
    if len(top) < 5:  # no plateau: the steering never slewed at full PWM for long
        return []
    value = float(np.mean(top))
    resid = top - value
    se = _stderr(np.ones((len(top), 1)), resid)[0]
    return [Fitted("steering", "max_rate_deg_s", value, float(se), float(np.sqrt(np.mean(resid ** 2))),
                   "deg/s", len(top), float(old) if isinstance(old, (int, float)) else None)]


def fit_light(robot: RobotProfile, traces: list[Trace]) -> list[Fitted]:
    """``light.black_raw``/``white_raw`` from calibration events, ``noise_raw`` at standstill."""
    lt = robot.section("light")
    out: list[Fitted] = []
    samples: dict[str, list[float]] = {"black": [], "white": []}
    for tr in traces:
        for e in tr.events:
            if e.kind == "calibration":
                for name in samples:
                    hit = re.search(rf"\b{name}\s*[=:]?\s*(-?\d+(?:\.\d+)?)", e.text)
                    if hit:
                        samples[name].append(float(hit.group(1)))
    for name, vals in samples.items():
        if vals:
            a = np.asarray(vals)
            value = float(a.mean())
            resid = a - value
            se = _stderr(np.ones((len(a), 1)), resid)[0] if len(a) > 1 else math.nan
            old = lt.get(f"{name}_raw")
            out.append(Fitted("light", f"{name}_raw", value, float(se), float(np.sqrt(np.mean(resid ** 2))),
                              "raw", len(a), float(old) if isinstance(old, (int, float)) else None))
    noise = _still_noise(traces, "light_raw", "light", "noise_raw", "raw", lt.get("noise_raw"))
    return out + ([noise] if noise else [])


def fit_gyro(robot: RobotProfile, traces: list[Trace]) -> list[Fitted]:
    """``sim.gyro_noise_dps``: the spread of the rate the gyro *read* at standstill
    (the ``gyro_read_dps`` column of an etrobo-python run log; a simulated trace's
    ``gyro_dps`` is the true rate, without the noise)."""
    read = [tr for tr in traces if "gyro_read_dps" in tr.columns]
    noise = _still_noise(read, "gyro_read_dps", "sim", "gyro_noise_dps", "deg/s",
                         robot.section("sim").get("gyro_noise_dps"))
    return [noise] if noise else []


def _still_noise(traces: list[Trace], column: str, section: str, key: str, unit: str,
                 old: Any) -> Fitted | None:
    """The spread of ``column`` while the robot stands still before it moves (at least
    10 rows a trace). Readings in whole units lose the rounding's 1/12 unit² (Sheppard's
    correction, as for the sonar: good for noise of about 0.5 units and up)."""
    still = [tr[column][: _still_rows(tr)] for tr in traces]
    still = [s for s in still if len(s) >= 10 and np.isfinite(s).all()]
    if not still:
        return None
    whole = all((s == np.round(s)).all() for s in still)
    r = np.concatenate([s - s.mean() for s in still])
    dof = max(1, len(r) - len(still))
    s2 = float(r @ r) / dof
    sd = math.sqrt(max(0.0, s2 - (1.0 / 12.0 if whole else 0.0)))
    se = s2 * math.sqrt(2.0 / dof) / (2.0 * sd) if sd > 0 else math.inf
    return Fitted(section, key, sd, se, math.sqrt(s2), unit, len(r),
                  float(old) if isinstance(old, (int, float)) else None)


def _still_rows(tr: Trace) -> int:
    """How many leading rows the robot stands still (no power, no speed)."""
    moving = (tr["left_pct"] != 0) | (tr["right_pct"] != 0) | (tr["speed_mm_s"] != 0)
    idx = np.flatnonzero(moving)
    return int(idx[0]) if len(idx) else len(moving)


def fit_sonar(robot: RobotProfile, traces: list[Trace], window: int = 8) -> list[Fitted]:
    """``sim.sonar_noise_cm``: the spread of the sonar readings (one per sonar period)
    about a straight line through each ``window`` consecutive readings in range, less
    the whole-cm rounding's 1/12 cm² (Sheppard's correction: good for a moving robot and
    noise of about 0.5 cm and up). None when fewer than five windows are in range."""
    period = max(0.015, float(robot.section("sonar").get("period_ms", 40)) / 1000.0)
    resid, dof, rows = [], 0, 0
    for tr in traces:
        t, cm = tr["t_s"], tr["sonar_cm"]
        slot = np.floor(t / period + 1e-9)
        first = np.flatnonzero(np.diff(slot, prepend=slot[0] - 1) > 0)
        y, x = cm[first], t[first]
        good = (y > 3) & (y < 254) & np.isfinite(y)
        for run in np.split(np.arange(len(y)), np.flatnonzero(np.diff(good.astype(int)) != 0) + 1):
            if not good[run[0]]:
                continue
            for i in range(0, len(run) - window + 1, window):
                k = run[i:i + window]
                if np.abs(np.diff(y[k])).max() > 15:  # a new target came into the beam
                    continue
                coef = np.polyfit(x[k], y[k], 1)
                resid.append(y[k] - np.polyval(coef, x[k]))
                dof += window - 2
                rows += window
    if len(resid) < 5:
        return []
    r = np.concatenate(resid)
    s2 = float(r @ r) / dof
    sd = math.sqrt(max(0.0, s2 - 1.0 / 12.0))
    se = s2 * math.sqrt(2.0 / dof) / (2.0 * sd) if sd > 0 else math.inf
    old = robot.section("sim").get("sonar_noise_cm")
    return [Fitted("sim", "sonar_noise_cm", sd, se, math.sqrt(s2), "cm", rows,
                   float(old) if isinstance(old, (int, float)) else None)]


def fit_profile(robot: RobotProfile, traces: list[Trace], notes: list[str] | None = None) -> list[Fitted]:
    """Every value the traces determine: the drive (and the trike's steering) from
    every trace that records its commands, the sensors' values when the runs show
    them. An etrobo-python run log records no command (:mod:`etrobo_dsl.runlog`).
    ``notes`` gets what the output should say about how the values were fitted."""
    setup = _Setup(robot)
    driven = [tr for tr in traces if tr.meta.get("commands", True)]
    fitted = fit_drive(setup, driven, notes) if driven else []
    if setup.trike and driven:
        fitted += fit_steer(setup, robot, driven)
    fitted += fit_light(robot, traces) + fit_gyro(robot, traces) + fit_sonar(robot, traces)
    if not fitted:
        raise UsageError("nothing to fit: the run logs record no commands (for the drive), no "
                         "standstill of 10 periods (for the light and gyro noise) and no sonar target",
                         hint="fit the drive from a trace: 'etrobo-dsl run ... --trace run.npz'")
    return fitted


#: what a run without commands cannot give, and why (printed by fit-robot)
NO_COMMANDS = {
    "motor.no_load_rpm, motor.time_constant_s":
        "need the powers the program set, which an etrobo-python run log does not record "
        "(it records what the devices read); fit them from a 'run --trace' trace",
    "light.black_raw, light.white_raw":
        "need calibration samples, which a run log does not mark; the levels a run reads "
        "depend on where the sensor was over the line",
}


def not_fitted(robot: RobotProfile, traces: list[Trace], fitted: list[Fitted]) -> list[tuple[str, str]]:
    """The values these runs could not give, each with why (empty when every run is a trace)."""
    done = {f.name for f in fitted}
    out = [(names, why) for names, why in NO_COMMANDS.items()
           if not all(n in done for n in names.split(", "))
           and any(not tr.meta.get("commands", True) for tr in traces)]
    if _Setup(robot).trike and "steering.max_rate_deg_s" not in done and not any(
            tr.meta.get("commands", True) for tr in traces):
        out.append(("steering.max_rate_deg_s", "needs the steering angle, which a run log does not record"))
    for name, why in (("light.noise_raw", "needs 10 periods or more standing still before the robot moves"),
                      ("sim.sonar_noise_cm", "needs a target in the sonar's range for 5 windows of readings")):
        if name not in done:
            out.append((name, why))
    if "sim.gyro_noise_dps" not in done and any("gyro_read_dps" in tr.columns for tr in traces):
        out.append(("sim.gyro_noise_dps", "needs 10 periods or more standing still before the robot moves"))
    return out


def _fmt(value: float) -> str:
    return f"{value:.4g}" if abs(value) < 1000 else f"{value:.0f}"  # read back within 1e-3


def rewrite_profile(text: str, fitted: list[Fitted]) -> str:
    """The profile text with each fitted ``section: key:`` value replaced in place
    (comments and layout kept); a key the section lacks is added under it."""
    lines = text.splitlines(keepends=True)
    for f in fitted:
        head = next((i for i, ln in enumerate(lines) if re.match(rf"{re.escape(f.section)}\s*:\s*(#.*)?$", ln)), None)
        if head is None:
            lines.append(f"{f.section}:\n")
            head = len(lines) - 1
        j, done = head + 1, False
        while j < len(lines) and (lines[j].startswith((" ", "\t")) or not lines[j].strip()):
            hit = re.match(rf"(\s+{re.escape(f.key)}\s*:\s*)([^#\n]*?)[ \t]*(#.*)?(\n?)$", lines[j])
            if hit:
                was = hit.group(2).strip()
                lines[j] = f"{hit.group(1)}{_fmt(f.value)}   # fitted by etrobo-dsl fit-robot (was {was}){hit.group(4)}"
                done = True
                break
            j += 1
        if not done:
            lines.insert(head + 1, f"  {f.key}: {_fmt(f.value)}   # fitted by etrobo-dsl fit-robot\n")
    return "".join(lines)
