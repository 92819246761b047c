"""A run whose action and detector are a user's classes deriving from ``mechanisms.base``.

Run as a script by ``tests/sim/test_compiled_build.py`` in each copy of the package
(pure and compiled): the tutorial's ``creep`` action (``examples/04_custom_primitive``),
and a user's ``course_distance`` detector in place of the built-in one, both interpreted
classes deriving from ``Action`` and ``Detector`` and reading and writing the ``Tick``.
Prints one JSON line: which module ``Tick`` came from, the run's outcome, the user
classes' own counts and the simulated pose at the end.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any, Mapping

EXAMPLE = Path(sys.argv[1])  # examples/04_custom_primitive
sys.path.insert(0, str(EXAMPLE))

from etrobo_creep import CREEP, Creep  # noqa: E402  (the tutorial's user package)

from etrobo_dsl.catalog import USER_IMPLEMENTATIONS, Catalog, default_catalog  # noqa: E402
from etrobo_dsl.lang import load_file  # noqa: E402
from etrobo_dsl.mechanisms import base  # noqa: E402
from etrobo_dsl.mechanisms.base import Detector, Tick  # noqa: E402
from etrobo_dsl.robot import load_robot  # noqa: E402
from etrobo_dsl.runtime import bind, default_implementations  # noqa: E402
from etrobo_dsl.sim import Simulator  # noqa: E402


class CountedCreep(Creep):
    """The tutorial's action, one level further down: counts its steps, keeps an
    attribute the base does not declare, and writes an int into a float field."""

    def start(self, tick: Tick) -> None:
        super().start(tick)
        self.steps = 0

    def step(self, tick: Tick) -> None:
        super().step(tick)
        self.steps += 1
        tick.steer_deg_cmd = 0  # an int where the Tick declares a float
        COUNTS["creep_steps"] = self.steps
        COUNTS["creep_done"] = self.done


class UserCourseDistance(Detector):
    """``course_distance`` as a user would write it: the odometry's distance."""

    def __init__(self, args: Mapping[str, Any] | None = None, robot: Mapping[str, float] | None = None) -> None:
        self.resets = 0

    def reset(self, tick: Tick) -> None:
        self.resets += 1
        COUNTS["resets"] = COUNTS.get("resets", 0) + 1

    def update(self, tick: Tick) -> float:
        COUNTS["updates"] = COUNTS.get("updates", 0) + 1
        return tick.odo.distance_mm


COUNTS: dict[str, Any] = {}
catalog = Catalog(list(default_catalog(plugins=False)) + [CREEP])
USER_IMPLEMENTATIONS["creep"] = CountedCreep
impls = default_implementations(catalog)
impls.detectors["course_distance"] = UserCourseDistance
strategy = load_file(EXAMPLE / "creep_demo.etr").strategy
robot = load_robot(strategy.robot or "nxtrike")
sim = Simulator(course=strategy.course or "straight", robot=robot, seed=0)
result = bind(strategy, robot=robot, catalog=catalog, implementations=impls, check=False).run(
    sim, time_limit_s=20.0)
pose = sim.truth
print(json.dumps({"tick_module": Tick.__module__, "tick_file": sys.modules[Tick.__module__].__file__,
                  "base_file": base.__file__, "end_reason": result.end_reason, "ticks": result.ticks,
                  "t_end_s": result.t_end_s, "items": [[i.name, i.start_s, i.end_s] for i in result.items],
                  "counts": COUNTS, "pose": [pose.x_mm, pose.y_mm, pose.heading_deg]}))
