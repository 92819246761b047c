"""The drive fitted to a device trace's encoder angles (``fit-robot``, :mod:`etrobo_dsl.fit_robot`).

A ``run --trace`` row holds the tick's reading and the powers the runtime wrote in
answer (``left_pct``/``right_pct``, after battery compensation), and the wheels'
encoder angles as read (``enc_left_deg``/``enc_right_deg``). Its ``speed_mm_s`` is the
odometry's speed after a 50 ms low-pass filter: fitted on that, the filter's lag reads
as a slower motor. So the drive is fitted on the angles themselves:

- **The model is run open loop.** From the first row the robot is driven, the
  simulator's drive step (:func:`etrobo_dsl.fit_robot._predict`'s, sequentially) is
  run on the recorded commands alone; its state is never taken from the readings, so
  the readings' noise (whole-degree counts) does not enter the model's input, which
  would bias the time constant. The predicted angle change per wheel over each
  window of :data:`WINDOW_S` is compared with the counted one, as a mean speed
  (mm/s): a whole-degree count is off by less than a degree at each window's ends,
  and the windows do not overlap (neighbours share only the count between them), so
  the counting error does not add up along the run, and the model's state is never
  reset to a reading.
- **The delay.** ``delay`` periods between a row's commands and the angle change they
  drive: the change from row ``k`` to ``k + 1`` follows the commands of row
  ``k + 1 - delay``. On the etrobo-python simulator backend it is 1 (the handler hands
  the period's reading over, the runtime answers, the library sends the powers; the
  simulator steps one period with them and the next reading shows it: docs/robots.md).
  A robot's link may add periods, so the fit tries :data:`DELAYS` and keeps the one
  with the least residual, and says which.
- **Blocked wheels.** A stretch of 0.1 s or more in which neither encoder moved while
  the commands asked for power is a blocked robot (as the simulator's stall): the
  model's speed is 0 from the stretch's start, and its rows count nothing.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from etrobo_dsl.tracefile import Trace

if TYPE_CHECKING:  # pragma: no cover
    from etrobo_dsl.fit_robot import _Setup

#: the delays (control periods) tried between a row's commands and the motion they drive
DELAYS = (0, 1, 2, 3)
#: the residual's window: the counted angle changes over this long (whole degrees
#: every period are too coarse a speed to compare row by row)
WINDOW_S = 0.05
#: the encoder columns a ``run --trace`` trace has (written since this fit exists)
ENCODERS = ("enc_left_deg", "enc_right_deg")
_DEG = math.pi / 180.0


def has_encoders(trace: Trace) -> bool:
    return all(c in trace.columns for c in ENCODERS)


@dataclass
class _Run:
    """One trace's rows from where the robot is first driven."""

    h: np.ndarray  # row spacing (s), h[k] from row k to k + 1
    ul: np.ndarray  # commands (percent times V/V_nom), per row
    ur: np.ndarray
    delta: np.ndarray  # steering angle (rad), per row
    dl: np.ndarray  # counted angle change (deg), dl[k] from row k to k + 1
    dr: np.ndarray
    wl0: float  # the wheels' surface speeds (mm/s) at the first row
    wr0: float


def _runs(setup: "_Setup", traces: list[Trace]) -> list[_Run]:
    out = []
    for tr in traces:
        t = tr["t_s"]
        el, er = tr["enc_left_deg"], tr["enc_right_deg"]
        if len(t) < 4 or not all(np.isfinite(tr[c]).all() for c in (*ENCODERS, "t_s", "left_pct",
                                                                    "right_pct", "steer_deg")):
            continue  # a damaged trace gives no drive (too few usable rows, if none does)
        vb = setup.vb(tr)
        active = np.flatnonzero((tr["left_pct"] != 0) | (tr["right_pct"] != 0)
                                | (np.diff(el, prepend=el[0]) != 0) | (np.diff(er, prepend=er[0]) != 0))
        if not len(active):
            continue
        k0 = max(0, int(active[0]) - 1)
        h = np.diff(t[k0:])
        if len(h) < 3 or not (h > 0).all():
            continue
        mm = math.pi * 2 * setup.r_wheel / 360.0
        w0 = [float(e[k0] - e[k0 - 1]) * mm / float(t[k0] - t[k0 - 1]) if k0 > 0 and t[k0] > t[k0 - 1] else 0.0
              for e in (el, er)]
        out.append(_Run(h, np.round(tr["left_pct"][k0:]) * vb, np.round(tr["right_pct"][k0:]) * vb,
                        np.radians(tr["steer_deg"][k0:]), np.diff(el[k0:]), np.diff(er[k0:]), w0[0], w0[1]))
    return out


def _blocked(run: _Run, delay: int, period: float) -> np.ndarray:
    """Rows (k -> k + 1) of a stretch of 0.1 s or more in which neither wheel moved
    under power (the whole stretch: the model's speed is 0 from its start)."""
    n = len(run.h)
    c = np.clip(np.arange(n) + 1 - delay, 0, len(run.ul) - 1)
    still = (run.dl == 0) & (run.dr == 0) & ((np.abs(run.ul[c]) + np.abs(run.ur[c])) > 0)
    m = max(3, math.ceil(0.1 / period - 1e-9))
    out = np.zeros(n, dtype=bool)
    edges = np.flatnonzero(np.diff(np.concatenate([[0], still.astype(int), [0]])))
    for a, b in zip(edges[::2], edges[1::2]):  # each stretch still under power: rows a..b-1
        if b - a >= m:
            out[a:b] = True
    return out


def _simulate(setup: "_Setup", run: _Run, v0: float, tau: float, delay: int,
              blocked: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The predicted angle change (deg) per row and wheel, the model run open loop."""
    half, rho2, amax = 0.5 * setup.tread, setup.yaw_radius ** 2, 0.5 * setup.amax
    tau2, grip, lb = 2.0 * tau, setup.front_grip, setup.wheelbase
    k_enc = 1.0 / (setup.r_wheel * _DEG)
    v = 0.5 * (run.wl0 + run.wr0)
    om = (run.wr0 - run.wl0) / (2.0 * half)
    n = len(run.h)
    pl, pr = np.zeros(n), np.zeros(n)
    last = len(run.ul) - 1
    sin, cos = math.sin, math.cos
    for k in range(n):
        c = k + 1 - delay
        ul, ur = (float(run.ul[c]), float(run.ur[c])) if 0 <= c <= last else (0.0, 0.0)
        wl, wr = v0 * 0.01 * ul, v0 * 0.01 * ur
        h = float(run.h[k])
        steps = max(1, math.ceil(h / 0.005 - 1e-9))
        dt = h / steps
        sd, lcd = sin(float(run.delta[k])), lb * cos(float(run.delta[k]))
        den = sd * sd + lcd * lcd / rho2
        jmax = grip * dt
        al = ar = 0.0
        for _ in range(steps):
            fl = (wl - v + om * half) / tau2
            fr = (wr - v - om * half) / tau2
            sl, sr = not -amax <= fl <= amax, not -amax <= fr <= amax
            fl = min(amax, max(-amax, fl))
            fr = min(amax, max(-amax, fr))
            v += (fl + fr) * dt
            om += (fr - fl) * half / rho2 * dt
            j = min(jmax, max(-jmax, -(v * sd + om * lcd) / den))
            v += j * sd
            om += j * lcd / rho2
            al += ((wl - fl * tau2) if sl else (v - om * half)) * dt
            ar += ((wr - fr * tau2) if sr else (v + om * half)) * dt
        if blocked[k]:
            v = om = 0.0
            al = ar = 0.0
        pl[k], pr[k] = al * k_enc, ar * k_enc
    return pl, pr


class EncoderFit:
    """The residual of the drive model against every run's counted angles, per delay."""

    def __init__(self, setup: "_Setup", traces: list[Trace]) -> None:
        self.setup = setup
        self.runs = _runs(setup, traces)
        h = np.concatenate([r.h for r in self.runs]) if self.runs else np.zeros(0)
        self.period = float(np.median(h)) if len(h) else 0.0
        self.mm = math.pi * 2 * setup.r_wheel / 360.0
        self._blocked = {d: [_blocked(r, d, self.period) for r in self.runs] for d in DELAYS}

    def window(self) -> int:
        """Rows per window: 50 ms of rows, at least 2."""
        return max(2, round(WINDOW_S / self.period)) if self.period > 0 else 2

    def driven(self) -> bool:
        """Enough motion to fit from: 20 rows or more in which a wheel turned."""
        moving = sum(int(np.count_nonzero(r.dl) + np.count_nonzero(r.dr)) for r in self.runs)
        return moving >= 20

    def residual(self, p: Any, delay: int) -> np.ndarray:
        """Predicted less counted wheel speed (mm/s), averaged over each window of rows,
        per window and wheel (a blocked row is 0 in both)."""
        out = []
        w = self.window()
        for run, blocked in zip(self.runs, self._blocked[delay]):
            pl, pr = _simulate(self.setup, run, float(p[0]), float(p[1]), delay, blocked)
            edges = np.arange(0, len(run.h) + 1, w)
            if len(edges) < 2:
                continue
            span = np.diff(np.concatenate([[0.0], np.cumsum(run.h)])[edges])
            for pred, counted in ((pl, run.dl), (pr, run.dr)):
                err = np.concatenate([[0.0], np.cumsum(pred - counted)])[edges]
                out.append(np.diff(err) * self.mm / span)
        return np.concatenate(out) if out else np.zeros(0)
