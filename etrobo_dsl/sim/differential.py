"""The differential-drive robot model: two driven wheels on one axle and a free caster.

A ``drive: differential`` profile (``spike``, ``hackev``; docs/robots.md) runs on the same
physics step as the trike (:func:`etrobo_dsl.sim.physics.step`): the body has the axle
centre's speed ``v`` and the yaw rate ``ω``, each driven wheel pushes towards its target
surface speed ``v0 · PWM/100 · V/V_nom`` with the motor time constant, bounded by
traction. What makes it a differential drive is set here:

- **Caster.** The third wheel swivels freely: it carries weight (steps, boards, falls)
  but gives no side force (the trike's front-wheel side grip is zero), so the wheel
  speeds alone give the motion: ``v = (v_l + v_r)/2``, ``ω = (v_r − v_l)/tread``. Equal
  and opposite powers spin the robot on the spot. ``geometry.caster_mm`` places it
  ahead of (+) or behind (−) the wheel axle.
- **No steering motor.** The steering target is held at 0 and the port reports 0 deg.
- **Sensors** sit where the profile puts them (``light_ahead_mm``, ``sonar_ahead_mm``
  from the wheel axle centre); light, sonar, gyro and touch are modelled as for the
  trike (:mod:`etrobo_dsl.sim.simulator`), the sonar in whole cm up to ``sonar.max_cm``.

Boards, steps, falls, gates, the train and scoring are the trike's: a driven wheel gets
up a step when pushed hard enough for long enough, the caster only on a power surge
(the ``sim:`` keys of the profile), and any of the three leaving a board over an edge
that is not a descent is a fall.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:  # pragma: no cover
    from etrobo_dsl.sim.simulator import Simulator

#: the three wheels as the trace and failures name them (index 0 is the caster)
WHEEL_NAMES = ("caster", "left", "right")


def configure(s: "Simulator", geo: dict[str, Any]) -> None:
    """Turn the simulator's robot into a differential drive (before its constants fold).

    The profile loader has checked that ``caster_mm`` is a non-zero number and the wheel
    diameter and tread positive (:func:`etrobo_dsl.robot.load_robot`).
    """
    s.wheelbase = float(geo["caster_mm"])  # wheel 0 sits caster_mm ahead of the axle
    s.sensor_ahead = float(geo.get("light_ahead_mm", 60.0))
    s.sonar_ahead = float(geo.get("sonar_ahead_mm", s.sensor_ahead))
    s.front_grip = 0.0  # a free caster: no side force
    s.steer_limit = 0.0  # no steering motor: the target stays 0
    s.wheel_names = WHEEL_NAMES
