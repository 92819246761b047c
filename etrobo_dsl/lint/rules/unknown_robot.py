"""The `robot` header names no shipped robot profile, or a profile file that is missing or malformed.

Robot profiles (`etrobo_dsl/data/robots/NAME.yaml`) give the limits that arguments are
checked against (steering ±80 deg and power ±100 % for the NXTrike) and the sensors
the robot has. `etrobo-dsl courses` lists the shipped profiles; your own profile is a
quoted path, relative to the strategy file (`robot "../mine/robot.yaml"`). A strategy
without `robot` uses `nxtrike`.

Failing example (etr):

    strategy demo
    robot nxtrik
    plan {
      section go { do line_trace(edge=left) until course_distance >= 1000 mm }
    }

Passing example (etr):

    strategy demo
    robot nxtrike
    plan {
      section go { do line_trace(edge=left) until course_distance >= 1000 mm }
    }

Failing example (yaml):

    strategy: demo
    robot: nxtrik
    plan:
      - section: go
        do: line_trace(edge=left)
        until: course_distance >= 1000 mm

Passing example (yaml):

    strategy: demo
    robot: nxtrike
    plan:
      - section: go
        do: line_trace(edge=left)
        until: course_distance >= 1000 mm
"""

from __future__ import annotations

from typing import Iterator

from etrobo_dsl.diagnostics import Diagnostic, Severity
from etrobo_dsl.lint.context import LintContext
from etrobo_dsl.lint.util import suggestion
from etrobo_dsl.locate import is_path
from etrobo_dsl.robot import shipped_robots

CODE = "E105"
NAME = "unknown-robot"
SEVERITY = Severity.ERROR


def check(ctx: LintContext) -> Iterator[Diagnostic]:
    if ctx.robot is not None:
        return
    strategy = ctx.strategy
    written = strategy.robot if ctx.robot_override is None else None
    span = ctx.word_span(strategy.span, written) if written else None
    if is_path(ctx.robot_name):
        error = ctx.robot_error
        yield Diagnostic(CODE, NAME, SEVERITY, error.message if error else "unreadable robot profile",
                         span or strategy.span, error.hint if error else None)
        return
    hint, fixes = suggestion(ctx.robot_name, shipped_robots(), span, "robots")
    yield Diagnostic(CODE, NAME, SEVERITY, f"unknown robot profile '{ctx.robot_name}'",
                     span or strategy.span, hint, fixes)
