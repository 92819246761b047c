"""A kinematic stand-in for the robot, for unit tests of the running mechanisms.

Wheel speed = power x 7.3 mm/s per % (docs/facts.md: about 0.73 m/s at PWM 100, 9 V), no
lag, no slip; the front angle is ignored (the rear wheels alone set the motion, as
on the real tricycle when the ratio agrees with the angle). Encoders in deg.
"""

from __future__ import annotations

import math
from typing import Callable

from etrobo_dsl.mechanisms.base import Action, Tick
from etrobo_dsl.mechanisms.control.odometry import OdometryEstimator
from etrobo_dsl.mechanisms.sensing import DEFAULTS

ROBOT = dict(DEFAULTS)
MM_PER_PCT_S = 7.3


class Plant:
    def __init__(self, light: Callable[[float, float], float] | None = None) -> None:
        self.tick = Tick(robot=ROBOT)
        self.est = OdometryEstimator(ROBOT["wheel_diameter_mm"], ROBOT["tread_mm"])
        self.enc_l = self.enc_r = 0.0
        self.light = light
        self.est.update(self.tick.odo, 0.0, 0.0, 0.004)

    def advance(self, dt: float = 0.004) -> Tick:
        t = self.tick
        mm_deg = ROBOT["wheel_diameter_mm"] * math.pi / 360.0
        self.enc_l += t.left_pct * MM_PER_PCT_S * dt / mm_deg
        self.enc_r += t.right_pct * MM_PER_PCT_S * dt / mm_deg
        t.t_s += dt
        t.dt_s = dt
        t.enc_left_deg, t.enc_right_deg = float(int(self.enc_l)), float(int(self.enc_r))
        self.est.update(t.odo, t.enc_left_deg, t.enc_right_deg, dt)
        if self.light is not None:
            t.light = self.light(t.odo.x_mm, t.odo.y_mm)
        return t

    def run(self, action: Action, limit_s: float = 20.0) -> int:
        """Run ``action`` until done; the number of ticks it took."""
        action.start(self.tick)
        n = 0
        while not action.done and n * 0.004 < limit_s:
            action.step(self.tick)
            if action.done:
                break
            self.advance()
            n += 1
        return n
