"""Strategy execution (the seed's top layer): binder, state-machine engine, course runner.

``bind(strategy) -> Program``; ``Program.run(device) -> RunResult``. The runtime sees a
robot only through the device port (:mod:`etrobo_dsl.devices.port`).
"""

from etrobo_dsl.runtime.binder import Implementations, bind, default_implementations
from etrobo_dsl.runtime.course import COURSE_TIME_LIMIT_S, ItemResult, Program, RunResult, Stuck
from etrobo_dsl.runtime.events import Event, EventLog

__all__ = ["COURSE_TIME_LIMIT_S", "Event", "EventLog", "Implementations", "ItemResult", "Program",
           "RunResult", "Stuck", "bind", "default_implementations"]
