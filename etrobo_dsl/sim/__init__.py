"""The simulator: an NXTrike-like robot on course data files, scored like the contest.

Public API::

    from etrobo_dsl.sim import Simulator, load_course, shipped_courses, RANDOMIZE_KEYS
    sim = Simulator(course="R", robot="nxtrike", seed=0, randomize=("battery", "train"))
    while sim.sync():            # one control period per call (the device port)
        r = sim.read(); sim.write(50, 50, 0)
    sim.score()

Only this package imports pymunk.
"""

from etrobo_dsl.sim.course import Course, load_course, shipped_courses
from etrobo_dsl.sim.randomize import RANDOMIZE_KEYS, Conditions
from etrobo_dsl.sim.scoring import combine_scores
from etrobo_dsl.sim.simulator import Simulator
from etrobo_dsl.sim.truth import Truth

__all__ = ["Simulator", "Course", "Conditions", "Truth", "load_course", "shipped_courses",
           "RANDOMIZE_KEYS", "combine_scores"]
