"""Helpers the running mechanisms share: finishing, robot geometry, heading hold, and
the fixed-command turn."""

from __future__ import annotations

from typing import Final, Mapping

from etrobo_dsl.mechanisms.args import robot_value
from etrobo_dsl.mechanisms.base import Action, Tick
from etrobo_dsl.mechanisms.control.steering import wheels_for_steer
from etrobo_dsl.mechanisms.detection.distance import travel_mm

__all__ = ["Geometry", "HeadingTurn", "finish", "hold_heading", "travel_mm"]

#: heading hold: front angle (deg) per degree of heading error, and its clamp
HOLD_GAIN: Final = 4.0
HOLD_MAX_DEG: Final = 30.0


class Geometry:
    """The robot constants a running mechanism needs, read once at construction.

    Both drives turn by the speeds of two driven wheels ``tread`` apart; a steered trike
    also angles its front wheel ``wheelbase`` ahead to agree. A differential robot has no
    steering (``steer_limit`` 0): the mechanisms' steering angles are then only a way to
    name a wheel-speed ratio (``wheelbase`` a fixed gain that cancels out of the ratio of
    a curvature), and ``turn``/``search_line`` spin on the spot. ``third_wheel`` is the
    front wheel's / caster's position ahead of the axle, ``light_ahead`` the light
    sensor's.
    """

    __slots__ = ("tread", "wheelbase", "steer_limit", "wheel_diameter", "differential",
                 "third_wheel", "light_ahead")

    def __init__(self, robot: Mapping[str, float]) -> None:
        self.tread = robot_value(robot, "tread_mm", 150.0)
        self.wheelbase = robot_value(robot, "wheelbase_mm", 170.0)
        self.steer_limit = robot_value(robot, "steer_limit_deg", 80.0)
        self.wheel_diameter = robot_value(robot, "wheel_diameter_mm", 81.6)
        self.differential = robot_value(robot, "differential", 0.0) > 0.0
        if self.differential:
            self.third_wheel = robot_value(robot, "caster_mm", -self.wheelbase)
            self.light_ahead = robot_value(robot, "light_ahead_mm", 60.0)
        else:
            self.third_wheel = self.wheelbase
            self.light_ahead = self.wheelbase + robot_value(robot, "sensor_offset_mm", 60.0)


def finish(action: Action, tick: Tick) -> None:
    """Mark ``action`` done and stop the rear motors until the engine moves on."""
    action.done = True
    tick.left_pct = tick.right_pct = 0.0


def hold_heading(tick: Tick, base_pct: float, target_deg: float, geo: Geometry) -> None:
    """Drive at ``base_pct`` (signed) steering back to ``target_deg``.

    The front angle corrects the heading error; backwards the same angle turns the
    body the other way, so the sign flips with the direction of travel. The rear
    wheels get the ratio that agrees with the angle (REQ03-07); a differential robot
    gets the same ratio and no angle.
    """
    err = tick.odo.heading_deg - target_deg
    steer = -HOLD_GAIN * err if base_pct >= 0.0 else HOLD_GAIN * err
    if steer > HOLD_MAX_DEG:
        steer = HOLD_MAX_DEG
    elif steer < -HOLD_MAX_DEG:
        steer = -HOLD_MAX_DEG
    tick.steer_deg_cmd = 0.0 if geo.differential else steer
    tick.left_pct, tick.right_pct = wheels_for_steer(base_pct, steer, geo.tread, geo.wheelbase)


class HeadingTurn(Action):
    """Hold one command (front angle, rear powers) until the heading has changed by
    ``angle`` in either direction (deg, + = right); ``turn`` and ``circle_turn``.

    Subclasses work out ``steer``, ``left`` and ``right`` once in their constructor and
    then call ``__init__`` here.
    """

    __slots__ = ("angle", "left", "right", "steer", "_h0")

    def __init__(self, angle: float, left: float, right: float, steer: float) -> None:
        self.angle = angle
        self.left = left
        self.right = right
        self.steer = steer
        self._h0 = 0.0

    def start(self, tick: Tick) -> None:
        self.done = False
        self._h0 = tick.odo.heading_deg

    def step(self, tick: Tick) -> None:
        if self.done:
            return
        if abs(tick.odo.heading_deg - self._h0) >= abs(self.angle):
            finish(self, tick)
            return
        tick.steer_deg_cmd = self.steer
        tick.left_pct = self.left
        tick.right_pct = self.right
