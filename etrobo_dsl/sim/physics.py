"""One physics step of the simulated robot (the hot loop; see ``Simulator`` for the model).

A control period is one step when it is at most 5 ms (NXTrike: 4 ms), else it is split
into equal sub-steps of at most 5 ms (EV3 class: 10 ms → 2 × 5 ms).

Written with plain floats and locals: this runs 250 times per simulated second. The
expensive parts (boards, pymunk contact queries, gates, parking) run only when the zone
grid says something is near.
"""

from __future__ import annotations

import math
# by name, not ``math.cos``: one global per call here, a C call in the compiled build
from math import cos as _cos, sin as _sin
from typing import TYPE_CHECKING, Any

from etrobo_dsl.sim.terrain import Z_BOARD, Z_GATE, Z_OBSTACLE, Z_SPACE, Z_TRACK

if TYPE_CHECKING:  # pragma: no cover
    from etrobo_dsl.sim.simulator import Simulator

DEG = math.pi / 180.0
NOISE_N = 65536  # length of the simulator's Gaussian noise table (a power of two)
NOISE_MASK = NOISE_N - 1


def constants(s: "Simulator") -> tuple[float, ...]:
    """The per-run constants of :func:`step`, folded once (battery and gains are fixed)."""
    c = s.conditions
    vb = c.battery_v / s.v_nom
    pmin, pmax = s.steer_pwm
    dt = s.dt_s
    return (dt, s.v0 * 0.01 * vb * c.gain_left, s.v0 * 0.01 * vb * c.gain_right,
            s.steer_counts, s.steer_p * s.steer_counts, pmin, pmax, s.steer_rate / pmax * vb * dt,
            2.0 * s.tau, 0.5 * s.tread, 0.5 * s.accel_max, s.yaw_radius * s.yaw_radius, s.wheelbase,
            s.front_grip * dt, s.climb["surge_from_pct"])


def constants2(s: "Simulator") -> tuple[Any, ...]:
    """Encoder scale, mat size, the wheels' reach (a wheelbase), time limit, zone grid."""
    w, h = s.course.mat_mm
    z = s.zones
    return (s.dt_s / (s.r_wheel * DEG), w, h, abs(s.wheelbase) + 1.0, s.course.time_limit_s - 1e-9,
            z.cells, z.nx, len(z.cells))


def step(s: "Simulator") -> None:
    (dt, kl, kr, counts, pgain, pmin, pmax, rate_dt, tau2, half, amax, rho2, wheelbase, jmax,
     surge_from) = s._k
    n = s.n + 1
    t = n * dt
    cmd_l, cmd_r = s.cmd_l, s.cmd_r
    wl = kl * cmd_l
    wr = kr * cmd_r
    # steering motor: the organisers' P control on the 8-counts-per-degree encoder
    delta = s.delta
    err = s.cmd_steer - delta
    aerr = err if err > 0 else -err
    if aerr * counts >= 1.0:
        pwm = pgain * aerr
        pwm = pmin if pwm < pmin else (pmax if pwm > pmax else pwm)
        d = rate_dt * pwm
        delta = s.cmd_steer if d >= aerr else (delta + d if err > 0 else delta - d)
        s.delta = delta
    # rear wheels: each motor pushes towards its target surface speed (first order, time
    # constant tau for the body), bounded by traction; the body has speed v and yaw om
    v, om = s.v, s.om
    fl = (wl - v + om * half) / tau2
    fr = (wr - v - om * half) / tau2
    slip_l = fl > amax or fl < -amax
    slip_r = fr > amax or fr < -amax
    if slip_l:
        fl = amax if fl > 0 else -amax
    if slip_r:
        fr = amax if fr > 0 else -amax
    v += (fl + fr) * dt
    om += (fr - fl) * half / rho2 * dt
    # front wheel: rolls freely along its direction, side grip up to front_grip (implicit)
    rad = delta * DEG
    sd, cd = _sin(rad), _cos(rad)
    lcd = wheelbase * cd
    j = -(v * sd + om * lcd) / (sd * sd + lcd * lcd / rho2)
    j = -jmax if j < -jmax else (jmax if j > jmax else j)
    v += j * sd
    om += j * lcd / rho2
    x, y, th = s.x, s.y, s.th
    thm = th + 0.5 * om * dt
    nx = x + v * _cos(thm) * dt
    ny = y + v * _sin(thm) * dt
    nth = th + om * dt
    if (cmd_l + cmd_r) * 0.5 < surge_from:
        s.t_low = t
    s.n = n
    s.t = t
    f_enc, mat_w, mat_h, reach, t_end, zcells, znx, zsize = s._k2
    zi = (int(ny * 0.004) + 1) * znx + int(nx * 0.004) + 1  # Zones: 250 mm cells, one border
    zone = zcells[zi] if 0 <= zi < zsize else 0
    blocked = 0  # a bit mask of blocked wheels (see _boards), or 1 for an obstacle
    lv = s.levels
    phi = 0.0
    if zone & Z_BOARD or lv[0] >= 0 or lv[1] >= 0 or lv[2] >= 0:
        blocked = _boards(s, t, x, y, th, nx, ny, nth)
        if s.ended:
            s.x, s.y, s.th, s.v, s.om = nx, ny, nth, 0.0, 0.0
            return
        if blocked == 2 or blocked == 4:  # one rear wheel against a step, the other free
            piv = _pivot(s, t, x, y, th, nx, ny, nth, blocked)
            if s.ended:
                s.v = s.om = 0.0
                return
            if piv is not None:
                nx, ny, nth, phi = piv
                blocked = 0
    near = bool(zone & Z_TRACK) and s.world.train_near(t, nx, ny)  # a car could touch the robot
    if near or zone & Z_OBSTACLE:
        if near:
            s.world.place_train(t)
        names, train = s.world.contacts(nx, ny, nth, near)
        if names or train:
            new = [m for m in names + (["train"] if train else []) if m not in s.contacts]
            for m in new:
                s.contacts.append(m)
                s.mark(t, "contact", m, "sim")
            s.scorer.contact(t, names, train)
        if names:
            blocked = 1  # an obstacle stops the robot (and counts as moved)
    if blocked:
        s.v = s.om = 0.0  # wheels stall against the step or block: encoders stop
        if t - s.stall_last > 0.05:  # a new blocked episode (bookkeeping for stall events)
            s.stall_begin(t, blocked)
        s.stall_last = t
    else:
        # encoders: the wheel's ground speed, or the spinning speed when traction is exceeded
        el = (wl - fl * tau2) if slip_l else (v - om * half)
        er = (wr - fr * tau2) if slip_r else (v + om * half)
        if phi:  # pivoting: the wheel against the step stands, the other rolls round it
            om = phi / dt
            el, er = (0.0, 2.0 * half * om) if phi > 0.0 else (-2.0 * half * om, 0.0)
            v = 0.5 * (el + er)
        s.enc_l += el * f_enc
        s.enc_r += er * f_enc
        s.x, s.y, s.th, s.v, s.om = nx, ny, nth, v, om
        if zone & Z_GATE:
            for ev in s.scorer.moved(t, x, y, nx, ny):
                s.mark(t, "gate", ev, "sim")
        if not (reach < nx < mat_w - reach and reach < ny < mat_h - reach):
            for i, (ahead, left) in enumerate(((wheelbase, 0.0), (0.0, half), (0.0, -half))):
                px, py = _wheel(nx, ny, nth, ahead, left)
                if not (0.0 <= px <= mat_w and 0.0 <= py <= mat_h):
                    s._end("course_out", f"{s.wheel_names[i]} wheel left the mat", px, py)
                    return
    if zone & Z_SPACE:
        s._parking_check()
    if t >= s._next_sonar:
        s._next_sonar = t + s.sonar_period - 1e-9
        sa = s.sonar_ahead
        d = s.world.sonar_mm(s.x + sa * _cos(s.th), s.y + sa * _sin(s.th), s.th, s.sonar_cone,
                             s.sonar_max * 10.0, t)
        if d == math.inf:
            s.sonar = 255.0
        else:  # whole cm with a little jitter; 3 cm is the closest the sensor reports
            s._ni = ni = (s._ni + 1) & NOISE_MASK
            cm = int(round(d * 0.1 + s.sonar_noise * s._noise[ni]))
            s.sonar = float(3 if cm < 3 else (254 if cm > 254 else cm))
    if t >= t_end:
        s._end("time_limit", f"time limit {s.course.time_limit_s:g} s", s.x, s.y)


def _wheel(x: float, y: float, th: float, ahead: float, left: float) -> tuple[float, float]:
    c, sn = _cos(th), _sin(th)
    return x + c * ahead - sn * left, y + sn * ahead + c * left


def _pivot(s: "Simulator", t: float, x: float, y: float, th: float, nx: float, ny: float,
           nth: float, blocked: int) -> tuple[float, float, float, float] | None:
    """One rear wheel stands against a climb edge, the other is free: the free wheel rolls
    on round the standing one (a skewed robot squares itself on the edge, the seed's
    rear-wheel stop). The pivoted pose and the turn, or None when that is blocked too."""
    half = 0.5 * s.tread
    i = 1 if blocked == 2 else 2  # the standing wheel: 1 rear-left, 2 rear-right
    side = half if i == 1 else -half
    px, py = _wheel(x, y, th, 0.0, side)
    ax, ay = _wheel(x, y, th, 0.0, -side)
    bx, by = _wheel(nx, ny, nth, 0.0, -side)
    d = (bx - ax) * _cos(th) + (by - ay) * _sin(th)  # the free wheel's forward travel
    if d <= 0.0:
        return None
    phi = d / (2.0 * half) if i == 1 else -d / (2.0 * half)
    c, sn = _cos(phi), _sin(phi)
    qx, qy = px + c * (x - px) - sn * (y - py), py + sn * (x - px) + c * (y - py)
    keep = s.push_since[i]  # still pushed against the edge: its climb timer runs on
    again = _boards(s, t, x, y, th, qx, qy, th + phi)
    s.push_since[i] = keep
    if s.ended or again:
        return None
    return qx, qy, th + phi, phi


def _boards(s: "Simulator", t: float, x: float, y: float, th: float,
            nx: float, ny: float, nth: float) -> int:
    """Wheels against boards for the move: a bit mask of the wheels a step blocks (bit i
    for wheel i: 0 front, 1 rear-left, 2 rear-right), 0 when none; may end the run."""
    ter = s.terrain
    half = 0.5 * s.tread
    lv = s.levels
    if lv[0] < 0 and lv[1] < 0 and lv[2] < 0 and not ter.near_board(nx, ny, max(s.wheelbase, half) + 1.0):
        s.push_since[1] = s.push_since[2] = -1.0  # every wheel on the mat and staying there
        return 0
    offs = ((s.wheelbase, 0.0), (0.0, half), (0.0, -half))
    levels = list(lv)
    blocked = 0
    cl = s.climb
    c1, s1 = _cos(nth), _sin(nth)  # _wheel's arithmetic, its trigonometry once per pose
    for i, (ahead, left) in enumerate(offs):
        bx, by = nx + c1 * ahead - s1 * left, ny + s1 * ahead + c1 * left
        old = levels[i]
        new = ter.board_at(bx, by)
        if new == old:
            if i:
                s.push_since[i] = -1.0
            continue
        ax, ay = _wheel(x, y, th, ahead, left)
        if old < 0:  # meeting a board from the mat
            board = ter.boards[new]
            edge = ter.edge(new, ax, ay, bx, by)
            up = False
            if edge in board.climb:
                if i == 0:  # front wheel: only a power surge lifts it (seed's climbing manoeuvre)
                    up = (s.cmd_l + s.cmd_r) * 0.5 >= cl["surge_power_pct"] and t - s.t_low <= cl["surge_window_s"]
                else:  # rear wheel: pushed against the edge with enough power for long enough
                    own = s.cmd_l if i == 1 else s.cmd_r
                    if own >= cl["rear_climb_pct"]:
                        if s.push_since[i] < 0:
                            s.push_since[i] = t
                        up = t - s.push_since[i] >= cl["rear_push_s"]
                    else:
                        s.push_since[i] = -1.0
            if up:
                levels[i] = new
            else:
                blocked |= 1 << i
        elif new < 0:  # leaving a board
            board = ter.boards[old]
            edge = ter.edge(old, ax, ay, bx, by)
            if edge in board.descent:
                levels[i] = -1
            else:
                s._end("fall", f"{s.wheel_names[i]} wheel fell off {board.name} ({board.edge_name(edge)})", bx, by)
                return 1
        else:  # straight from one board onto a touching one
            levels[i] = new
    if not blocked:
        for i in range(3):
            if levels[i] != s.levels[i]:
                name = ter.names[levels[i]] if levels[i] >= 0 else "mat"
                s.mark(t, "wheel", f"{s.wheel_names[i]} wheel onto {name}", "sim")
                if i:
                    s.push_since[i] = -1.0
        s.levels = levels
        if levels[0] >= 0 or levels[1] >= 0 or levels[2] >= 0:
            s.scorer.wheels(ter.wheel_boards(levels))
    return blocked
