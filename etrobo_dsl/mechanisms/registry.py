"""Implementations of the catalog's primitives, keyed exactly by the catalog names.

Every entry of ``etrobo_dsl.catalog.builtin`` has one here except ``done`` (the
runtime's: the active action's flag). Constructor contract for all of them::

    Cls(args: dict[str, object], robot: dict[str, float])

``args`` maps every catalog parameter name to its value in canonical units (mm, deg,
s, %), defaults filled in; an optional parameter left out is None; a ``profile``
argument is a controller instance, a ``value`` argument the produced Python object.
``robot`` holds the robot constants (:func:`etrobo_dsl.mechanisms.sensing.robot_constants`).
"""

from __future__ import annotations

from etrobo_dsl.mechanisms.base import Action, Detector
from etrobo_dsl.mechanisms.control.advanced_pid import AdvancedPID
from etrobo_dsl.mechanisms.control.pid import PID
from etrobo_dsl.mechanisms.detection.distance import (
    CourseDistance, Distance, Elapsed, Heading, LeftEncoder, RightEncoder, RunTime, Steering, Touched)
from etrobo_dsl.mechanisms.detection.grey_marker import GreyMarker
from etrobo_dsl.mechanisms.detection.line import Light, LineFound, LineLost
from etrobo_dsl.mechanisms.detection.sonar import Sonar, TrainPassed
from etrobo_dsl.mechanisms.detection.t_junction import TJunction
from etrobo_dsl.mechanisms.detection.wheel_stall import WheelStall
from etrobo_dsl.mechanisms.running.circle_turn import CircleTurn
from etrobo_dsl.mechanisms.running.climb_step import ClimbStep
from etrobo_dsl.mechanisms.running.drive import Drive
from etrobo_dsl.mechanisms.running.escape import Escape
from etrobo_dsl.mechanisms.running.follow_route import FollowRoute
from etrobo_dsl.mechanisms.running.line_trace import LineTrace
from etrobo_dsl.mechanisms.running.read_barcode import ReadBarcode
from etrobo_dsl.mechanisms.running.reanchor import Reanchor
from etrobo_dsl.mechanisms.running.route import PlanRoute
from etrobo_dsl.mechanisms.running.search_line import SearchLine
from etrobo_dsl.mechanisms.running.stop import Stop
from etrobo_dsl.mechanisms.running.straight import Straight
from etrobo_dsl.mechanisms.running.turn import Turn
from etrobo_dsl.mechanisms.running.wait import Wait

ACTIONS: dict[str, type[Action]] = {
    "line_trace": LineTrace,
    "drive": Drive,
    "straight": Straight,
    "turn": Turn,
    "circle_turn": CircleTurn,
    "climb_step": ClimbStep,
    "search_line": SearchLine,
    "read_barcode": ReadBarcode,
    "plan_route": PlanRoute,
    "follow_route": FollowRoute,
    "escape": Escape,
    "stop": Stop,
    "wait": Wait,
    "reanchor": Reanchor,
}

DETECTORS: dict[str, type[Detector]] = {
    "distance": Distance,
    "course_distance": CourseDistance,
    "elapsed": Elapsed,
    "run_time": RunTime,
    "heading": Heading,
    "left_encoder": LeftEncoder,
    "right_encoder": RightEncoder,
    "steering": Steering,
    "sonar": Sonar,
    "light": Light,
    "wheel_stall": WheelStall,
    "t_junction": TJunction,
    "line_lost": LineLost,
    "line_found": LineFound,
    "grey_marker": GreyMarker,
    "train_passed": TrainPassed,
    "touched": Touched,
}

CONTROLLERS: dict[str, type] = {
    "pid": PID,
    "advanced_pid": AdvancedPID,
}

#: conditions the runtime provides itself (not a detector class)
RUNTIME_CONDITIONS: frozenset[str] = frozenset({"done"})
