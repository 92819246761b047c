"""Line trace (REQ03-06, REQ03-07): follow one edge of the line with a controller.

``edge`` left/right, ``profile`` a controller (``pid`` or ``advanced_pid``; default a
built-in PID), ``speed`` overrides the profile's base power, ``threshold`` (% of the
span) overrides the calibrated one. The front angle follows the rear wheels' output
ratio so steering and rear wheels agree.
"""

from __future__ import annotations

from typing import Mapping, cast

from etrobo_dsl.mechanisms.args import opt_num, side_sign
from etrobo_dsl.mechanisms.base import Action, Controller, Tick
from etrobo_dsl.mechanisms.control.pid import PID
from etrobo_dsl.mechanisms.control.steering import steer_from_wheels
from etrobo_dsl.mechanisms.running.common import Geometry

#: the controller used when no profile is given (tuned on the simulator's circle and
#: S-curve test courses, tests/mechanisms/sim)
DEFAULT_PID: dict[str, object] = {"kp": 0.8, "ki": 0.0, "kd": 0.05, "speed": 50.0}


class LineTrace(Action):
    """``line_trace(edge, profile, speed, threshold)``; never completes by itself."""

    __slots__ = ("edge_sign", "controller", "speed", "threshold", "geo")

    def __init__(self, args: Mapping[str, object], robot: Mapping[str, float]) -> None:
        self.edge_sign = side_sign(args, "edge")
        profile = args.get("profile")
        self.controller = cast(Controller, profile) if profile is not None else PID(DEFAULT_PID)
        self.speed = opt_num(args, "speed")
        thr = opt_num(args, "threshold")
        self.threshold = None if thr is None else thr / 100.0
        self.geo = Geometry(robot)

    def start(self, tick: Tick) -> None:
        self.done = False
        self.controller.reset()

    def step(self, tick: Tick) -> None:
        thr = tick.threshold if self.threshold is None else self.threshold
        c = self.controller
        if isinstance(c, PID):  # the built-in controllers (advanced_pid derives from it):
            left, right = c.wheels(tick, self.edge_sign, thr, self.speed)  # a C call when compiled
        else:  # a user's controller
            left, right = c.wheels(tick, self.edge_sign, thr, self.speed)
        tick.left_pct = left
        tick.right_pct = right
        g = self.geo
        tick.steer_deg_cmd = steer_from_wheels(left, right, g.tread, g.wheelbase, g.steer_limit)
